"""The native and Python bridges give the same forces; scene changes never crash or misplace a force."""
import gc
import math
import os
import warnings

import numpy as np
import pytest
from yade import pack, utils, wrapper

import simplifiedfluid as sf
import simplifiedfluid.benchmarking as benchmarking
import simplifiedfluid.stepper as stepperModule
from simplifiedfluid import analytic

from scenes import cloudEngine, forcesOf, randomCloud, standardEngines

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
        history.append({i: tuple(fluid.fluidForce(i)) for i in ids})
    return history, fluid


@pytest.mark.parametrize('law,integration,flowModel', [('SchillerNaumann', 'explicit', 'level'), ('DiFelice', 'explicit', 'level'),
                                                       ('constCd', 'explicit', 'level'), ('SchillerNaumann', 'implicit', 'level'),
                                                       ('DiFelice', 'explicit', 'pressure'), ('SchillerNaumann', 'implicit', 'pressure'),
                                                       ('BVK', 'explicit', 'level'), ('Gidaspow', 'implicit', 'pressure')])
def test_native_and_python_paths_give_identical_forces(O, law, integration, flowModel):
    # the pressure model with each cell's pressure gradient, the level model with hydrostatic buoyancy
    settings = dict(dragLaw=law, Cd=0.5 if law == 'constCd' else None, dragIntegration=integration, flowModel=flowModel,
                    buoyancy='pressureGradient' if flowModel == 'pressure' else 'hydrostatic')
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
                          forcesOf(O, ids)))
        runs[bridge] = steps
    for (fn, vn, on), (fp, vp, op) in zip(runs['native'], runs['python']):
        assert np.count_nonzero(np.linalg.norm(fn, axis=1)) > 2900
        assert np.allclose(fn, fp, rtol=1e-12, atol=0)
        assert np.allclose(vn, vp, rtol=1e-12, atol=0)
        assert np.array_equal(on, fn) and np.array_equal(op, fp)


def test_auto_falls_back_to_python_with_one_warning(O, monkeypatch):
    monkeypatch.setattr(stepperModule, 'nativeMissingSymbols', ['_ZN4yade16pyForceContainer9force_addE_fake'])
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


def test_the_module_binds_its_own_eigen():
    """YADE's libpkg_pfv exports Eigen's sparse templates, built with other flags; in YADE's process they
    would stand in for the module's own (the pressure solve crashed in free()). The module binds every
    call to its own definitions, and exports none of the core's."""
    import subprocess
    module = os.path.join(os.path.dirname(sf.__file__), '_simplifiedfluid.so')
    dynamic = subprocess.run(['readelf', '-d', module], capture_output=True, text=True, check=True).stdout
    assert 'SYMBOLIC' in dynamic
    exported = subprocess.run(['nm', '-D', '-C', '--defined-only', module], capture_output=True, text=True, check=True).stdout
    assert 'Eigen::SparseMatrix' not in exported and 'sfe::PressureFlowSolver' not in exported
    pfv = subprocess.run(['nm', '-D', '-C', '--defined-only', '/usr/lib/x86_64-linux-gnu/yade-double/libpkg_pfv.so'],
                         capture_output=True, text=True).stdout
    assert 'Eigen::SparseMatrix<double, 0, int>::resize' in pfv  # what the module must not bind to


def cellOf(fluid, O, i):
    origin, h = np.array(fluid.gridOrigin), np.array(fluid.cellSize)
    return tuple(np.minimum(((np.array(O.bodies[i].state.pos) - origin) / h).astype(int), np.array(fluid.gridShape) - 1))


def trilinear(fluid, values, x):
    """values (one per cell of the grid) interpolated at x between the cell centres, the nearest
    centre's value held beyond the outermost ones (a grid that is not periodic)."""
    s = (np.array(x) - np.array(fluid.gridOrigin)) / np.array(fluid.cellSize) - 0.5
    shape = np.array(fluid.gridShape)
    lo = np.clip(np.floor(s).astype(int), 0, np.maximum(shape - 2, 0))
    t = np.where(shape > 1, np.clip(s - lo, 0, 1), 0)
    total = 0.0
    for corner in np.ndindex(2, 2, 2):
        c = np.array(corner)
        weight = np.prod(np.where(c == 1, t, 1 - t))
        if weight:
            total += weight * values[tuple(np.minimum(lo + c, shape - 1))]
    return total


def expectedForce(fluid, O, i, law='SchillerNaumann'):
    """The law's drag recomputed from the body's own state and the engine's field: eps of the cell
    that holds the centre (voidfractionCorrection off), u of that cell or interpolated."""
    b = O.bodies[i]
    cell = cellOf(fluid, O, i)
    w = -np.array(b.state.vel)
    w[2] += fluid.fluidVelocity[cell] if fluid.fieldsInUse['fieldInterpolation'] == 'cell' else trilinear(fluid, fluid.fluidVelocity, b.state.pos)
    speed = np.linalg.norm(w)
    d = 2 * b.shape.radius
    eps = 1 - min(fluid.volumeFraction[cell], fluid.volumeFractionMax)
    return analytic.dragForce(law, speed, d, fluid.fluidDensity, fluid.fluidViscosity, eps=eps) * w / speed


@pytest.mark.parametrize('law', ['DiFelice', 'BVK', 'Gidaspow'])
def test_the_engine_gives_the_analytic_drag_of_each_dense_law(O, law):
    """Cells of about one diameter hold volume fractions of 0.1 to 0.5, so Gidaspow is seen on both
    sides of its switch at eps = 0.8."""
    ids = randomCloud(O, 400, BOX, seed=5)
    fluid = cloudEngine(dragLaw=law, cellSizeRelative=1, voidfractionCorrection=False, inflowVelocity=0.01, fieldInterpolation='cell')
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    eps = [1 - fluid.volumeFraction[cellOf(fluid, O, i)] for i in ids]
    assert min(eps) < 0.7 and max(eps) > 0.85
    for i in ids:
        assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i, law), rtol=1e-10, atol=0)


@pytest.mark.parametrize('bridge', ['native', 'python'])
def test_the_fluid_velocity_is_interpolated_between_cell_centres(O, bridge):
    """fieldInterpolation='trilinear': a cloud whose levels hold different volume
    fractions in an inflow, so that u differs from cell to cell; each drag against the hand
    interpolation of the engine's own cell velocities, and against the cell's value with 'cell'."""
    ids = randomCloud(O, 300, BOX, seed=8)
    fluid = cloudEngine(bridge=bridge, inflowVelocity=0.05, fieldInterpolation='trilinear')
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    u = fluid.fluidVelocity
    assert u.max() - u.min() > 1e-3  # the cells differ
    moved = 0
    for i in ids:
        assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)
        moved += abs(trilinear(fluid, u, O.bodies[i].state.pos) - u[cellOf(fluid, O, i)]) > 1e-6
    assert moved > len(ids) / 2  # most beads see a velocity other than their cell's
    fluid.fieldInterpolation = 'cell'
    O.step()
    for i in ids:
        assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)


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
        assert np.allclose(O.forces.f(i, sync=True), fluid.fluidForce(i), rtol=1e-12, atol=0)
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
            assert O.forces.f(i, True) == fluid.fluidForce(i)
            assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)



def stepHistory(O, steady, interval, steps=6):
    """Drag and velocities after each step of a 500-sphere cloud, with the native step on or off
    (O.engines set again before each step, the same engines: the full step runs, on the field's
    schedule); also how many native steps ran."""
    O.reset()
    ids = randomCloud(O, 500, BOX, seed=5)
    fluid = cloudEngine(fieldUpdateInterval=interval)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    history = []
    for _ in range(steps):
        if not steady:
            O.engines = O.engines  # the same engines, set again: the next step is a full one
        O.step()
        history.append((np.array([fluid.dragForce(i) for i in ids]), np.array([O.bodies[i].state.vel for i in ids])))
    return history, fluid.stepReasons['native']


@pytest.mark.parametrize('interval', [1, 3])
def test_native_steps_give_the_forces_of_full_steps(O, interval):
    """Once group, grid and settings are unchanged YADE's loop runs the engine's C++ step, with no
    Python. Its forces and velocities equal those of the full step to the last bit."""
    steady, ran = stepHistory(O, True, interval)
    full, ranFull = stepHistory(O, False, interval)
    assert (ran, ranFull) == (5, 0)  # every step after the first, and none
    for (fs, vs), (ff, vf) in zip(steady, full):
        assert np.count_nonzero(np.linalg.norm(fs, axis=1)) > 490
        assert np.array_equal(fs, ff) and np.array_equal(vs, vf)


def test_native_step_leaves_another_scene_or_body_count_to_python(O):
    """The native step checks in C++ that the current scene is the one of the last full step and has
    the body count the group was read from; otherwise the full step runs and reads the group again."""
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid, integrate=False)
    O.run(3, True)
    assert fluid.stepReasons['native'] == 2
    new = O.bodies.append(utils.sphere((0.1, 0.1, 0.2), 0.005))
    O.step()
    assert fluid.stepReasons['native'] == 2 and fluid.groupSize == 51 and fluid.dragForce(new).norm() > 0
    O.step()
    assert fluid.stepReasons['native'] == 3
    O.reset()
    randomCloud(O, 50, BOX, seed=4)
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    assert fluid.stepReasons['native'] == 3 and fluid.groupSize == 50
    for i in ids:
        assert np.allclose(fluid.dragForce(i), expectedForce(fluid, O, i), rtol=1e-10, atol=0)


def test_reports_of_native_steps_still_warn(O):
    """A NaN velocity, and an explicit time step above the response time, that appear once the engine
    runs native steps are reported as at a full step (the step's attention flag)."""
    ids = randomCloud(O, 100, BOX)
    fluid = cloudEngine(verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid]  # nothing integrates: the bad state stays
    O.dt = 1e-6
    O.run(3, True)
    assert fluid.stepReasons['native'] == 2
    O.bodies[ids[3]].state.vel = (float('nan'), 0, 0)
    with pytest.warns(sf.SimplifiedFluidWarning, match='NaN or infinite'):
        O.run(1, True)
    assert fluid.stepReasons['native'] == 3 and fluid.dragForce(ids[3]).norm() == 0
    O.bodies[ids[3]].state.vel = (0, 0, 0)
    O.dt = 10.0
    with pytest.warns(sf.SimplifiedFluidWarning, match='explicit drag oscillates'):
        O.run(1, True)
    assert fluid.stepReasons['native'] == 4


def residentMegabytes():
    with open('/proc/self/statm') as statm:
        return int(statm.read().split()[1]) * os.sysconf('SC_PAGE_SIZE') / 1e6


def test_the_native_step_keeps_no_scene_alive(O):
    """The engine holds no handle of a scene between steps: the scene holds the engine, so a handle
    would keep every discarded scene alive for good. The same engine, stepped natively in scene after
    scene of 20 000 spheres (each about 20 MB), leaves the memory where it was."""
    sp = pack.SpherePack()
    sp.makeCloud((0, 0, 0), (1, 1, 1), rMean=0.01, num=20000, seed=1)
    sp.toSimulation()
    O.dt = 1e-6
    O.saveTmp('manyScenes')
    fluid = cloudEngine(region=((0, 0, 0), (1, 1, 1)))

    def cycle():
        O.loadTmp('manyScenes')
        O.engines = standardEngines(fluid)
        O.run(4, True)
    cycle()
    gc.collect()
    before, steps = residentMegabytes(), fluid.stepReasons['native']
    for _ in range(6):
        cycle()
    gc.collect()
    assert fluid.stepReasons['native'] == steps + 6 * 3
    assert (residentMegabytes() - before) / 6 < 3.0


@pytest.mark.parametrize('integration', ['explicit', 'implicit'])
def test_the_state_read_through_the_layout_gives_the_python_bridges_forces(O, integration):
    """Once the bodies have moved, the native bridge reads pos and vel directly through the layout it
    learned on them (the reference position equals the position until then, so two layouts fit), and
    the forces stay those of the Python bridge, bit for bit, over 150 steps."""
    native, nf = runCloud(O, 'native', steps=150, dragIntegration=integration, buoyancy='hydrostatic')
    python, pf = runCloud(O, 'python', steps=150, dragIntegration=integration, buoyancy='hydrostatic')
    assert (nf.stateRead, pf.stateRead) == ('layout', 'python') and nf.stepMode == 'native'
    assert native == python
    assert all(any(f != (0, 0, 0) for f in step.values()) for step in native)


def test_a_layout_that_stops_matching_is_dropped_with_a_warning(O):
    """A layout found wrong at a field update's check is dropped before that read: a warning once,
    stateRead 'function', and the forces of the Python bridge from then on."""
    native, nf = runCloud(O, 'native', steps=150, verbosity=1)
    assert nf.stateRead == 'layout'
    benchmarking.shiftStateLayout(nf, 8)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(3, True)
    said = [str(w.message) for w in caught if 'state layout stopped matching' in str(w.message)]
    assert len(said) == 1 and "stateRead = 'function'" in said[0] and nf.stateRead == 'function'
    after = {i: tuple(nf.fluidForce(i)) for i in native[0]}
    O.reset()
    python, pf = runCloud(O, 'python', steps=153, verbosity=1)
    assert after == python[-1]
