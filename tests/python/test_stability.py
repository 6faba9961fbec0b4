"""Stability and robustness inside YADE: implicit drag for any dt/tau_p, the explicit-step
warning, saving and loading, scenes that change mid-run, and error paths that leave YADE usable."""
import math
import os
import resource
import warnings

import numpy as np
import pytest
from yade import utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic

from scenes import cloudEngine, randomCloud, standardEngines

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81


def _timeStepWarnings(caught):
    """The explicit-time-step warnings among caught warnings."""
    return [w for w in caught if 'exceeds the smallest particle response time' in str(w.message)]


def singleSphere(O, integration, dtOverTau, steps, d=1e-4):
    """One sphere dropped from rest in a region tall enough for `steps`; returns (engine, analytic slip, tau_p)."""
    slip = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G, buoyancy=False)
    tau = slip / G  # m / beta at the terminal velocity: beta slip = m g
    h = 5 * d
    # room for the first step, which has no history and falls freely, then for `steps` at the slip
    width, height = 20 * h, 2 * G * (dtOverTau * tau) ** 2 + 1.5 * steps * dtOverTau * tau * slip + 10 * h
    mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
    O.bodies.append(utils.sphere((width / 2, width / 2, height - 2 * h), d / 2, material=mat))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), fluidDensity=RHO_F, fluidViscosity=NU,
                                     dragIntegration=integration)
    O.engines = standardEngines(fluid, gravity=(0, 0, -G))
    O.dt = dtOverTau * tau
    return fluid, slip, tau


@pytest.mark.parametrize('dtOverTau', [0.01, 1.0, 10.0, 100.0])
def test_implicit_drag_reaches_the_terminal_velocity_for_any_time_step(O, dtOverTau):
    steps = max(20, int(12 / dtOverTau))
    fluid, slip, tau = singleSphere(O, 'implicit', dtOverTau, steps)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(steps, True)
    v = -O.bodies[0].state.vel[2]
    assert abs(v - slip) < 1e-3 * slip, (dtOverTau, v, slip)
    assert not _timeStepWarnings(caught)


@pytest.mark.parametrize('dtOverTau', [0.1, 0.5])
def test_explicit_drag_below_one_response_time_gives_the_same_velocity(O, dtOverTau):
    fluid, slip, tau = singleSphere(O, 'explicit', dtOverTau, int(40 / dtOverTau))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(int(40 / dtOverTau), True)
    assert abs(-O.bodies[0].state.vel[2] - slip) < 1e-3 * slip
    assert not _timeStepWarnings(caught)


def test_explicit_drag_above_two_response_times_warns_and_diverges(O):
    """The blow-up the warning is for: at dt = 3 tau_p (Stokes regime) the slip error doubles each step."""
    fluid, slip, tau = singleSphere(O, 'explicit', 3.0, 15, d=3e-5)
    with pytest.warns(sf.SimplifiedFluidWarning, match="explicit drag oscillates.*dragIntegration='implicit'"):
        O.run(1, True)
    errors = []
    for _ in range(6):
        O.run(1, True)
        errors.append(abs(-O.bodies[0].state.vel[2] - slip))
    assert all(b > 1.8 * a for a, b in zip(errors, errors[1:])), errors
    assert all(math.isfinite(f) for f in fluid.dragForce(0))


def _saveLoadScene(O, interval, integration):
    ids = randomCloud(O, 150, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), seed=3)
    fluid = cloudEngine(label='fluidToSave', fieldUpdateInterval=interval, inflowVelocity=0.01, buoyancy='pressureGradient',
                        dragLaw='DiFelice', region=((0, 0, 0), (0.2, 0.2, 0.4)), resistanceRatio=3.5, dragIntegration=integration)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    return ids


def _forces(ids):
    O = wrapper.Omega()
    fluid = next(sf.engineOf(e) for e in O.engines if sf.engineOf(e))
    return np.array([tuple(fluid.fluidForce(i)) for i in ids])


@pytest.mark.parametrize('how', ['tmp', 'file'])
@pytest.mark.parametrize('interval, integration', [(1, 'explicit'), (5, 'explicit'), (1, 'implicit'), (5, 'implicit')])
def test_save_and_load_keep_the_engine_and_its_forces(O, tmp_path, how, interval, integration):
    ids = _saveLoadScene(O, interval, integration)
    O.run(10, True)
    if how == 'tmp':
        O.saveTmp('sfe')
    else:
        O.save(str(tmp_path / 'scene.yade.bz2'))
    reference = []
    for _ in range(12):
        O.run(1, True)
        reference.append(_forces(ids))
    if how == 'tmp':
        O.loadTmp('sfe')
    else:
        O.load(str(tmp_path / 'scene.yade.bz2'))
    assert O.iter == 10
    reloaded = []
    for _ in range(12):
        O.run(1, True)
        reloaded.append(_forces(ids))
    runner = next(e for e in O.engines if e.label == 'fluidToSave')
    engine = sf.engineOf(runner)  # the PyRunner the scene was loaded with, patched in place
    assert isinstance(engine, sf.SimplifiedFluidEngine) and engine.stepMode == 'native' and engine.label == 'fluidToSave'
    assert all(O.forces.f(i, True) == engine.fluidForce(i) for i in ids)  # the forces reach the loaded scene
    assert (engine.dragLaw, engine.fieldUpdateInterval, engine.resistanceRatio, engine.buoyancy, engine.dragIntegration) == \
        ('DiFelice', interval, 3.5, 'pressureGradient', integration)
    reference, reloaded = np.array(reference), np.array(reloaded)
    assert np.abs(reference).max() > 0
    assert np.abs(reloaded - reference).max() <= 1e-12 * np.abs(reference).max()


def test_a_predicate_region_cannot_be_saved_and_says_so(O):
    from yade import pack
    randomCloud(O, 20, ((0.02, 0.02, 0.02), (0.08, 0.08, 0.08)))
    fluid = cloudEngine(region=pack.inSphere((0.05, 0.05, 0.05), 0.05))
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(2, True)
    O.saveTmp('predicate')
    O.loadTmp('predicate')
    with pytest.raises(RuntimeError, match=r'^SimplifiedFluidError: SimplifiedFluidEngine: region could not be saved with '
                                           r'the scene.*set it again on the loaded engine'):
        O.step()
    loaded = O.engines[1]
    loaded.region = pack.inSphere((0.05, 0.05, 0.05), 0.05)  # set again: the loaded engine goes on
    O.run(2, True)
    assert O.iter >= 3 and loaded.groupSize == 20


def test_clump_members_get_drag_that_reaches_the_clump(O):
    """A clump of two spheres settles at the velocity where the two members' drag carries its weight."""
    d = 2e-4
    mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
    width = 100 * d
    clumpId, memberIds = O.bodies.appendClumped([utils.sphere((width / 2, width / 2, 0.8), d / 2, material=mat),
                                                 utils.sphere((width / 2 + 3 * d, width / 2, 0.8), d / 2, material=mat)])
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (width, width, 1.0)), fluidDensity=RHO_F, fluidViscosity=NU,
                                     cellSizeRelative=10)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -G), damping=0)]
    slip = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G, buoyancy=False)
    O.dt = slip / G / 20
    O.run(400, True)
    assert fluid.groupSize == 2
    v = -O.bodies[clumpId].state.vel[2]
    assert abs(v - slip) < 2e-3 * slip  # each member carries its own weight, so the single-sphere slip
    drag = sum(fluid.dragForce(i)[2] for i in memberIds)
    assert abs(drag - O.bodies[clumpId].state.mass * G) < 2e-3 * O.bodies[clumpId].state.mass * G


def test_scene_changes_are_picked_up_at_the_next_step(O):
    ids = randomCloud(O, 60, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), groupMask=1)
    others = randomCloud(O, 20, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), groupMask=2, seed=9)
    fluid = cloudEngine(mask=1, dragIntegration='implicit')
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(3, True)
    assert fluid.groupSize == 60
    fluid.mask = 3
    O.run(1, True)
    assert fluid.groupSize == 80 and fluid.dragForce(others[0]).norm() > 0
    O.bodies.erase(ids[0])
    O.bodies.append(utils.sphere((0.1, 0.1, 0.2), 0.005))
    O.run(1, True)
    assert fluid.groupSize == 80  # one erased (len(O.bodies) unchanged), one added
    O.dt = 5e-5  # implicit drag uses the new step at once
    O.run(2, True)
    assert all(math.isfinite(c) for i in ids[1:] for c in fluid.dragForce(i))


def test_facets_deleted_from_the_source_mesh_drop_out(O):
    from yade import geom
    facets = O.bodies.append(geom.facetBox((0.1, 0.1, 0.2), (0.04, 0.04, 0.04), wallMask=63))
    randomCloud(O, 30, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    fluid = cloudEngine(sourceMesh=facets, verbosity=1)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(2, True)
    closedVolume = fluid.meshReport['volume']
    assert closedVolume > 0
    for i in facets[:4]:
        O.bodies.erase(i)
    O.run(2, True)
    assert not fluid.meshReport['closed']
    assert np.isfinite(fluid.fluidVelocity).all()


def test_bad_attributes_after_construction_leave_the_engine_working(O):
    ids = randomCloud(O, 30, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(2, True)
    before = fluid.dragForce(ids[0])
    for name, value, message in [('dragIntegration', 'semi', "dragIntegration: unknown 'semi'; valid: explicit, implicit"),
                                 ('fluidDensity', float('nan'), 'fluidDensity: expected a finite number'),
                                 ('cellSizeRelative', -1, 'cellSizeRelative: must be > 0'),
                                 ('volumeFractionMax', 1.0, 'volumeFractionMax: must be below 1'),
                                 ('region', ((0, 0, 0), (-1, 1, 1)), 'region')]:
        with pytest.raises(ValueError, match=message.replace('(', r'\(')):
            setattr(fluid, name, value)
    O.run(1, True)
    assert fluid.dragForce(ids[0]).norm() > 0 and before.norm() > 0


def test_a_region_that_moves_off_the_particles_gives_no_drag(O):
    ids = randomCloud(O, 30, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    fluid = cloudEngine(regionMotion=lambda t: (0.0, 0.0, 0.0) if t < 2.5e-4 else (10.0, 0.0, 0.0))
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(2, True)
    assert fluid.dragForce(ids[0]).norm() > 0
    O.run(3, True)
    assert all(fluid.dragForce(i).norm() == 0 for i in ids)
    assert np.isfinite(fluid.fluidVelocity).all()


def test_non_finite_velocities_from_elsewhere_get_no_drag(O):
    ids = randomCloud(O, 30, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    fluid = cloudEngine(verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid]  # nothing integrates: the bad state stays
    O.dt = 1e-4
    O.bodies[ids[3]].state.vel = (float('nan'), 0, 0)
    O.bodies[ids[4]].state.vel = (0, 0, float('inf'))
    with pytest.warns(sf.SimplifiedFluidWarning, match='NaN or infinite'):
        O.run(2, True)
    assert fluid.dragForce(ids[3]).norm() == 0 and fluid.dragForce(ids[4]).norm() == 0
    assert all(math.isfinite(c) for i in ids for c in fluid.dragForce(i))
    assert np.isfinite(fluid.volumeFraction).all() and np.isfinite(fluid.fluidVelocity).all()


@pytest.mark.parametrize('law', ['SchillerNaumann', 'DiFelice', 'Zastawny'])
def test_zero_viscosity_gives_the_inviscid_limit(O, law):
    ids = randomCloud(O, 20, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.1)
    fluid = cloudEngine(fluidViscosity=0.0, dragLaw=law, verbosity=0)
    O.engines = standardEngines(fluid, integrate=False)
    O.dt = 1e-4
    O.run(1, True)
    forces = [fluid.dragForce(i) for i in ids]
    assert all(math.isfinite(c) for f in forces for c in f) and max(f.norm() for f in forces) > 0


@pytest.mark.parametrize('verbosity', [0, 1, 2])
def test_a_packed_bed_in_a_closed_box_follows_the_verbosity_rule(O, verbosity):
    """Volume fraction towards 1: closed cells everywhere, levels with no open cell."""
    from yade import pack
    O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (0.05, 0.05, 0.05)), 0.0025, 0))
    for b in O.bodies:
        b.state.vel = (0, 0, 0.01 * (b.state.pos[0] - 0.025))  # shearing: the level is not uniform
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.05, 0.05, 0.05)), fluidDensity=1000, fluidViscosity=1e-6,
                                     cellSizeRelative=2, volumeFractionThreshold=0.3, verbosity=verbosity)
    O.engines = standardEngines(fluid, integrate=False)
    O.dt = 1e-5
    if verbosity == 2:
        with pytest.raises(RuntimeError, match='no open cell carrying fluid'):
            O.step()
        return
    if verbosity == 1:
        with pytest.warns(sf.SimplifiedFluidWarning, match='no open cell carrying fluid'):
            O.run(2, True)
    else:
        O.run(2, True)
    assert fluid.assertionCounts['unbalancedLevel'] > 0
    assert all(math.isfinite(c) for b in O.bodies for c in fluid.dragForce(b.id))


def _rssKiB():
    with open('/proc/self/status') as status:
        return next(int(line.split()[1]) for line in status if line.startswith('VmRSS'))


def test_soak_of_a_settling_column(O):
    """Reduced from scripts/stress.py: 6000 steps; energy bounded, count unchanged, memory flat."""
    from yade import pack
    cloud = pack.SpherePack()
    cloud.makeCloud((0.01, 0.01, 0.05), (0.19, 0.19, 0.39), rMean=0.005, num=80, seed=1)  # no overlaps
    ids = cloud.toSimulation(material=O.materials.append(wrapper.FrictMat(density=2500)))
    O.bodies.append(utils.wall(0, axis=2))
    fluid = cloudEngine(buoyancy='pressureGradient', dragIntegration='implicit')
    O.engines = [wrapper.ForceResetter(), wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()]),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                         [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.1)]
    O.dt = 0.5 * utils.PWaveTimeStep()
    # Gravity can release at most sum m g z; drag and buoyancy only take energy away.
    released = sum(O.bodies[i].state.mass * 9.81 * O.bodies[i].state.pos[2] for i in ids)
    O.run(1000, True)
    rss = _rssKiB()
    energy = []
    for _ in range(5):
        O.run(1000, True)
        energy.append(sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ids))
    assert fluid.groupSize == len(ids)
    assert all(math.isfinite(e) for e in energy) and 0 < max(energy) < released
    assert _rssKiB() - rss < 2048  # KiB
