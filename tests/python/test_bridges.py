"""The native and Python bridges give the same forces; scene changes never crash or misplace a force."""
import math
import sys
import warnings

import numpy as np
import pytest
from yade import utils, wrapper

import simplifiedfluid as sf
import simplifiedfluid.engine as engineModule
from simplifiedfluid import analytic

from scenes import cloudEngine, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


def runCloud(O, bridge, steps=5, **kw):
    """Drag on every body after each step: {step: {id: force}}."""
    O.reset()
    ids = randomCloud(O, 400, BOX, seed=7)
    fluid = cloudEngine(bridge=bridge, **kw)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    history = []
    for _ in range(steps):
        O.step()
        history.append({i: tuple(fluid.dragForce(i)) for i in ids})
    return history, fluid


@pytest.mark.parametrize('law,integration', [('SchillerNaumann', 'explicit'), ('DiFelice', 'explicit'), ('constCd', 'explicit'),
                                             ('SchillerNaumann', 'implicit')])
def test_native_and_python_paths_give_identical_forces(O, law, integration):
    settings = dict(dragLaw=law, Cd=0.5 if law == 'constCd' else None, buoyancy='hydrostatic', dragIntegration=integration)
    native, nf = runCloud(O, 'native', **settings)
    python, pf = runCloud(O, 'python', **settings)
    assert (nf.bridgeInUse, pf.bridgeInUse) == ('native', 'python')
    nonzero = 0
    for a, b in zip(native, python):
        for i in a:
            fa, fb = np.array(a[i]), np.array(b[i])
            assert np.allclose(fa, fb, rtol=1e-12, atol=0), (i, fa, fb)
            nonzero += np.any(fa != 0)
    assert nonzero > 0.9 * len(native) * len(native[0])


@pytest.mark.parametrize('interval', [1, 3])
def test_native_parts_give_each_body_its_force_once(O, interval):
    """3000 spheres are 8 parts of the native step on two threads, added by one thread while the others read and
    compute the next parts; between field updates (interval 3) each part is read, placed and given its
    force in one pass. Forces and the velocities they integrate to agree with the Python path, and
    every body's force in O.forces is its drag, added once."""
    runs = {}
    for bridge in ('native', 'python'):
        O.reset()
        ids = randomCloud(O, 3000, BOX, radius=(0.001, 0.002), seed=11)
        fluid = cloudEngine(bridge=bridge, fieldUpdateInterval=interval)
        O.engines = standardEngines(fluid)
        O.dt = 1e-4
        steps = []
        for _ in range(5):
            O.step()
            steps.append((np.array([fluid.dragForce(i) for i in ids]), np.array([O.bodies[i].state.vel for i in ids]),
                          np.array([O.forces.f(i, True) for i in ids])))
        runs[bridge] = steps
    for (fn, vn, on), (fp, vp, op) in zip(runs['native'], runs['python']):
        assert np.count_nonzero(np.linalg.norm(fn, axis=1)) > 2900
        assert np.allclose(fn, fp, rtol=1e-12, atol=0)
        assert np.allclose(vn, vp, rtol=1e-12, atol=0)
        assert np.array_equal(on, fn) and np.array_equal(op, fp)


def test_auto_falls_back_to_python_with_one_warning(O, monkeypatch):
    monkeypatch.setattr(engineModule, 'nativeMissingSymbols', ['_ZN4yade16pyForceContainer9force_addE_fake'])
    fluid = cloudEngine(bridge='auto')
    with pytest.warns(sf.SimplifiedFluidWarning, match='native bridge unavailable.*force_add'):
        assert fluid.bridgeInUse == 'python'
    with pytest.raises(sf.SimplifiedFluidError, match="bridge: 'native' requested.*force_add"):
        cloudEngine(bridge='native').bridgeInUse
    randomCloud(O, 20, BOX)
    O.engines = standardEngines(fluid)
    with warnings.catch_warnings():
        warnings.simplefilter('error')  # warned once only
        O.step()
    assert fluid.dragForce(0).norm() > 0


def test_native_symbols_are_all_exported():
    assert sf.nativeMissingSymbols == []


def expectedForce(fluid, O, i):
    """Schiller-Naumann drag recomputed from the body's own state and the engine's field."""
    b = O.bodies[i]
    origin, h = np.array(fluid.gridOrigin), np.array(fluid.cellSize)
    cell = tuple(np.minimum(((np.array(b.state.pos) - origin) / h).astype(int), np.array(fluid.gridShape) - 1))
    w = -np.array(b.state.vel)
    w[2] += fluid.fluidVelocity[cell]
    speed = np.linalg.norm(w)
    d = 2 * b.shape.radius
    return analytic.dragForce('SchillerNaumann', speed, d, fluid.fluidDensity, fluid.fluidViscosity) * w / speed


@pytest.mark.parametrize('bridge,interval', [('native', 1), ('python', 1), ('native', 3)])
def test_erased_and_added_bodies_are_picked_up(O, bridge, interval):
    """interval 3: the bodies are erased and added between field updates."""
    ids = randomCloud(O, 200, BOX, seed=3)
    fluid = cloudEngine(bridge=bridge, fieldUpdateInterval=interval)
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    O.forces.f(0, sync=True)  # syncs, as NewtonIntegrator does: else YADE sums the next step's forces with these
    erased = ids[::7]
    for i in erased:
        O.bodies.erase(i)  # len(O.bodies) is unchanged: found by the existence check
    O.step()
    assert fluid.groupSize == len(ids) - len(erased)
    for i in erased:
        assert fluid.dragForce(i).norm() == 0
    alone = [i for i in set(ids) - set(erased) if not O.bodies[i].intrs()]
    assert len(alone) > 100
    for i in set(ids) - set(erased):
        assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)
    for i in alone:  # added once: the step that found the erased bodies added no force before it stopped
        assert np.allclose(O.forces.f(i, sync=True), fluid.dragForce(i), rtol=1e-12, atol=0)
    mat = O.materials[0]
    new = O.bodies.append(utils.sphere((0.1, 0.1, 0.2), 0.005, material=mat))
    O.bodies[new].state.vel = (0, 0, 0.3)
    O.step()
    assert fluid.groupSize == len(ids) - len(erased) + 1
    assert np.allclose(fluid.dragForce(new), expectedForce(fluid, O, new), rtol=1e-10, atol=0)
    assert fluid.dragForce(new)[2] < 0  # it rises through still fluid: drag points down


def test_engine_follows_the_scene_after_reset(O):
    fluid = cloudEngine()
    for seed in (1, 2):
        O.reset()
        ids = randomCloud(O, 50, BOX, seed=seed)
        O.engines = standardEngines(fluid, integrate=False)
        O.step()
        assert fluid.groupSize == 50
        for i in ids:
            assert O.forces.f(i, True) == fluid.dragForce(i)
            assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)



def countSteadySteps(fluid):
    """Wraps the engine's steady native step: the returned list grows by one at each step it ran."""
    bridge, ran = fluid._bridge, []
    native = bridge.steadyStep

    def counted(*args):
        step = native(*args)
        if step is not None and step.applied:
            ran.append(1)
        return step
    bridge.steadyStep = counted
    return ran


def stepHistory(O, steady, interval, steps=6):
    """Drag and velocities after each step of a 500-sphere cloud, with the steady native step on or
    off; also how many steps it ran."""
    O.reset()
    ids = randomCloud(O, 500, BOX, seed=5)
    fluid = cloudEngine(fieldUpdateInterval=interval)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    history, ran = [], None
    for _ in range(steps):
        if not steady:
            fluid._steady = False  # as a setting changed before every step
        O.step()
        ran = ran if ran is not None else countSteadySteps(fluid)
        history.append((np.array([fluid.dragForce(i) for i in ids]), np.array([O.bodies[i].state.vel for i in ids])))
    return history, len(ran)


@pytest.mark.parametrize('interval', [1, 3])
def test_steady_steps_give_the_forces_of_full_steps(O, interval):
    """Once group, grid and settings are unchanged the engine runs the native step with no Python per
    phase (_steadyStep). Its forces and velocities equal those of the full step to the last bit."""
    steady, ran = stepHistory(O, True, interval)
    full, ranFull = stepHistory(O, False, interval)
    assert (ran, ranFull) == (5, 0)  # every step after the first, and none
    for (fs, vs), (ff, vf) in zip(steady, full):
        assert np.count_nonzero(np.linalg.norm(fs, axis=1)) > 490
        assert np.array_equal(fs, ff) and np.array_equal(vs, vf)


def test_steady_step_refuses_another_scene_or_body_count(O):
    """The steady step checks in C++ that the current scene is the one of the last full step and has
    the body count the group was read from; otherwise it returns None and touches nothing."""
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid, integrate=False)
    O.run(2, True)
    bridge, model = fluid._bridge, fluid._model
    assert bridge.steadyStep(model, False, O.dt, len(ids), O).applied
    assert bridge.steadyStep(model, False, O.dt, len(ids) + 1, O) is None
    O.reset()
    randomCloud(O, 50, BOX)
    assert bridge.steadyStep(model, False, O.dt, len(ids), O) is None


def test_reports_of_steady_steps_still_warn(O):
    """A NaN velocity, and an explicit time step above the response time, that appear once the engine
    runs steady steps are reported as at a full step (the step's attention flag)."""
    ids = randomCloud(O, 100, BOX)
    fluid = cloudEngine(verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid]  # nothing integrates: the bad state stays
    O.dt = 1e-6
    O.run(1, True)
    ran = countSteadySteps(fluid)
    O.run(2, True)
    O.bodies[ids[3]].state.vel = (float('nan'), 0, 0)
    with pytest.warns(sf.SimplifiedFluidWarning, match='NaN or infinite'):
        O.run(1, True)
    assert len(ran) == 3 and fluid.dragForce(ids[3]).norm() == 0
    O.bodies[ids[3]].state.vel = (0, 0, 0)
    O.dt = 10.0
    with pytest.warns(sf.SimplifiedFluidWarning, match='explicit drag oscillates'):
        O.run(1, True)
    assert len(ran) == 4


def test_the_native_bridge_keeps_no_handle_of_the_scene(O):
    """O.bodies and O.forces go with each call and are released after it: the scene holds the
    engine, so a handle kept by the bridge would keep a discarded scene alive for good (it did: each
    O.loadTmp of a 30 000-sphere bed kept the old scene, 56 MB)."""
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    O.run(2, True)
    impl, model = fluid._bridge._impl, fluid._model
    bodies, forces = O.bodies, O.forces
    before = sys.getrefcount(bodies), sys.getrefcount(forces)
    impl.step(model, True, O.dt, bodies, forces)
    assert impl.steadyStep(model, False, O.dt, len(ids), bodies, forces).applied
    impl.gather(model, bodies, forces)
    impl.apply(model, forces)
    impl.floorStep(model, bodies, forces)
    assert (sys.getrefcount(bodies), sys.getrefcount(forces)) == before

