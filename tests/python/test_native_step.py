"""The native step inside YADE's loop: patching and its refusal, several engines, removal, reset and
load, exceptions, plain PyRunners beside it, and settings set from another thread while it runs."""
import gc
import itertools
import sys
import threading
import time
import warnings

import numpy as np
import pytest
from yade import wrapper

import simplifiedfluid as sf
import simplifiedfluid.stepper as stepperModule

from scenes import cloudEngine, forcesOf, randomCloud, standardEngines, stillEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


def test_the_engine_patches_itself_when_it_is_made(O):
    randomCloud(O, 50, BOX)
    fluid = cloudEngine(label='water')
    O.engines = standardEngines(fluid)
    assert fluid.stepMode == 'native'  # patched before its first step, which runs in Python through the patch
    O.run(4, True)
    assert fluid.stepMode == 'native' and fluid.stepReasons['native'] == 3
    # label, identity and class are YADE's as before
    assert O.engines[1] is fluid and isinstance(fluid, wrapper.PyRunner) and type(fluid) is sf.SimplifiedFluidEngine
    import builtins
    assert builtins.water is fluid  # YADE maps labelled engines to names, as before


def test_python_bridge_never_patches(O):
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine(bridge='python')
    O.engines = stillEngines(fluid)
    O.run(3, True)
    assert fluid.stepMode == 'python' and fluid.stepReasons['native'] == 0
    assert forcesOf(O, ids).any()


def test_a_refused_patch_warns_once_and_keeps_the_python_step(O, monkeypatch):
    """A PyRunner whose C++ object another stepper already patched is not exactly a PyRunner any
    more: the engine names the failed check once and steps through Python, with the same forces."""
    ids = randomCloud(O, 80, BOX)
    reference = cloudEngine(verbosity=1)
    O.engines = stillEngines(reference)
    O.step()
    expected = forcesOf(O, ids)

    foreigners = []
    Stepper = stepperModule.NativeStepper

    def patchedFirst(engine, stepper):  # another stepper patches the engine's object before the engine does
        if foreigners:  # a trial of the settings against the scene (scenecheck.py) makes a stepper too
            return Stepper(engine, stepper)
        foreign = Stepper(engine, stepper)
        assert foreign.patchEngine(sf.bridges.NativeBridge().impl) == ''
        foreigners.append(foreign)
        return Stepper(engine, stepper)
    monkeypatch.setattr(stepperModule, 'NativeStepper', patchedFirst)
    fluid = cloudEngine(verbosity=1)
    monkeypatch.undo()
    foreign = foreigners[0]
    O.engines = stillEngines(fluid)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(4, True)
    refusals = [w for w in caught if "cannot call the native step" in str(w.message)]
    assert len(refusals) == 1 and 'not exactly a PyRunner' in str(refusals[0].message)
    assert "stepMode = 'python'" in str(refusals[0].message)
    assert fluid.stepMode == 'python' and fluid.stepReasons['native'] == 0
    assert np.array_equal(forcesOf(O, ids), expected)
    del foreign


def test_two_engines_in_one_scene_each_drag_their_own_group(O):
    first = randomCloud(O, 60, BOX, seed=1, groupMask=1)
    second = randomCloud(O, 60, BOX, seed=2, groupMask=2)
    alone = {}
    for mask, ids in ((1, first), (2, second)):
        fluid = cloudEngine(mask=mask)
        O.engines = stillEngines(fluid)
        O.step()
        alone[mask] = forcesOf(O, ids)
    a, b = cloudEngine(mask=1), cloudEngine(mask=2, fluidDensity=1200.0)
    O.engines = stillEngines(a, b)
    O.run(5, True)
    assert (a.stepMode, b.stepMode) == ('native', 'native')
    assert (a.stepReasons['native'], b.stepReasons['native']) == (4, 4)
    assert np.array_equal(forcesOf(O, first), alone[1])
    assert np.allclose(forcesOf(O, second), 1.2 * alone[2], rtol=1e-12, atol=0)  # drag goes with rho_f


def test_a_removed_engine_stops_and_can_come_back(O):
    """Out of O.engines the engine adds nothing; put back, its next step is a full one (the
    iterations did not follow on) and it steps natively again. YADE itself keeps a reference to every
    engine once put in O.engines, so the engine's object outlives its removal."""
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine()
    O.engines = stillEngines(fluid)
    O.run(3, True)
    expected = forcesOf(O, ids)
    assert fluid.stepReasons['native'] == 2 and expected.any()
    O.engines = stillEngines()
    O.run(3, True)
    assert not forcesOf(O, ids).any() and fluid.stepReasons['native'] == 2
    O.engines = stillEngines(fluid)
    O.run(3, True)
    assert fluid.stepReasons['native'] == 4
    assert np.array_equal(forcesOf(O, ids), expected)


def test_reset_and_load_while_patched(O, tmp_path):
    """O.reset() and O.load() replace the scene under a patched engine: its next step is a full one
    on the new scene; a loaded scene's engine is patched in turn and steps natively."""
    ids = randomCloud(O, 50, BOX)
    fluid = cloudEngine()
    O.engines = stillEngines(fluid)
    O.run(3, True)
    expected = forcesOf(O, ids)
    path = str(tmp_path / 'scene.yade.gz')
    O.save(path)
    O.reset()
    randomCloud(O, 30, BOX, seed=9)
    O.engines = stillEngines(fluid)
    steps = fluid.stepReasons['native']
    O.step()
    assert fluid.stepReasons['native'] == steps and fluid.groupSize == 30
    O.load(path)
    O.run(4, True)
    loaded = sf.engineOf(O.engines[1])
    assert isinstance(loaded, sf.SimplifiedFluidEngine) and loaded is not fluid
    assert loaded.stepMode == 'native' and loaded.stepReasons['native'] > 0
    assert np.array_equal(forcesOf(O, ids), expected)


def zastawnyScene(O):
    ids = randomCloud(O, 20, BOX, speed=0.001)  # Re well inside the validity range
    for i in ids:
        O.bodies[i].shape.radius = 0.001
    fluid = cloudEngine(dragLaw='Zastawny', verbosity=2)
    O.engines = [wrapper.ForceResetter(), fluid]
    return ids, fluid


@pytest.mark.parametrize('drive', ['step', 'run'])
def test_an_error_in_a_native_step_reaches_the_caller_and_the_scene_goes_on(O, drive):
    ids, fluid = zastawnyScene(O)
    O.run(3, True)
    assert fluid.stepReasons['native'] == 2
    O.bodies[ids[0]].state.vel = (30.0, 0, 0)  # Re above 300: an assertion at verbosity 2
    with pytest.raises(RuntimeError, match=r'SimplifiedFluidError: Zastawny: 1 particles outside the law'):
        O.step() if drive == 'step' else O.run(5, True)
    O.bodies[ids[0]].state.vel = (0, 0, 0)
    O.run(3, True)
    assert fluid.assertionCounts['zastawnyRange'] == 1
    assert np.isfinite(forcesOf(O, ids)).all() and forcesOf(O, ids).any()


def test_plain_pyrunners_beside_it_keep_running(O):
    """Only the engine's own object gets the patched table; YADE's PyRunners keep their command and
    their period."""
    randomCloud(O, 30, BOX)
    sys.sfeRuns = []
    command = 'import sys, yade.wrapper; sys.sfeRuns.append(({!r}, yade.wrapper.Omega().iter))'
    every = wrapper.PyRunner(command=command.format('every'), iterPeriod=1, initRun=True)
    second = wrapper.PyRunner(command=command.format('second'), iterPeriod=2)  # initRun False: not at iteration 0
    fluid = cloudEngine()
    O.engines = [wrapper.ForceResetter(), every, fluid, second]
    O.run(6, True)
    assert fluid.stepReasons['native'] == 5
    runs = sys.sfeRuns
    assert [it for name, it in runs if name == 'every'] == list(range(6))
    assert [it for name, it in runs if name == 'second'] == [2, 4]
    del sys.sfeRuns


DENSITIES = (1000.0, 1300.0)
LAWS = ('SchillerNaumann', 'DiFelice')
REGIONS = (((0, 0, 0), (0.2, 0.2, 0.4)), ((0, 0, 0.1), (0.2, 0.2, 0.3)))


def test_settings_set_from_another_thread_take_effect_whole(O):
    """A thread sets fluidDensity, dragLaw and region in a loop while O.run(2000) steps. Bodies do
    not move, so each step's forces must be exactly those of one of the 8 combinations."""
    ids = randomCloud(O, 200, BOX, seed=3)
    sample = ids[::10]
    combos = list(itertools.product(DENSITIES, LAWS, range(len(REGIONS))))
    expected = {}
    for combo in combos:
        density, law, region = combo
        fluid = cloudEngine(fluidDensity=density, dragLaw=law, region=REGIONS[region])
        O.engines = stillEngines(fluid)
        O.step()
        expected[combo] = forcesOf(O, sample)
    assert len({e.tobytes() for e in expected.values()}) == len(combos)

    fluid = cloudEngine(fluidDensity=DENSITIES[0], dragLaw=LAWS[0], region=REGIONS[0])
    sys.sfeForces = []
    recorder = wrapper.PyRunner(command='import sys; sys.sfeForces.append(sys.sfeRead())', iterPeriod=1)
    sys.sfeRead = lambda: forcesOf(wrapper.Omega(), sample)
    O.engines = [wrapper.ForceResetter(), fluid, recorder]
    stop = threading.Event()

    def setter():
        rng = np.random.default_rng(1)
        while not stop.is_set():
            fluid.fluidDensity = DENSITIES[rng.integers(2)]
            fluid.dragLaw = LAWS[rng.integers(2)]
            fluid.region = REGIONS[rng.integers(2)]
            time.sleep(0.0002)
    thread = threading.Thread(target=setter)
    thread.start()
    try:
        O.run(2000, True)
    finally:
        stop.set()
        thread.join()
    recorded = sys.sfeForces
    del sys.sfeForces, sys.sfeRead
    assert len(recorded) == 2000
    seen = []
    for forces in recorded:
        match = [c for c in combos if np.array_equal(forces, expected[c])]
        assert len(match) == 1, 'a step ran with torn settings'
        seen.append(match[0])
    assert len(set(seen)) >= 4  # the settings did change during the run
    assert fluid.stepReasons['native'] > 0  # steps between changes ran natively


def test_law_parameters_belong_to_their_law(O):
    with pytest.raises(ValueError, match=r"Cd: only dragLaw='constCd' reads it, and dragLaw is 'SchillerNaumann'"):
        sf.SimplifiedFluidEngine(Cd=0.4)
    with pytest.raises(ValueError, match=r"symmetryAxis: only dragLaw='Zastawny' reads it"):
        sf.SimplifiedFluidEngine(dragLaw='DiFelice', symmetryAxis=(0, 0, 1))
    fluid = sf.SimplifiedFluidEngine(Cd=0.4, dragLaw='constCd', fluidDensity=1000.0)  # any order in the constructor
    randomCloud(O, 10, BOX)
    fluid.region = ((0, 0, 0), (0.2, 0.2, 0.4))
    O.engines = standardEngines(fluid)
    O.step()
    with pytest.raises(ValueError, match=r"Cd: only dragLaw='constCd' reads it, and dragLaw is 'DiFelice'; give both"):
        fluid.set(dragLaw='DiFelice', Cd=0.5)  # refused when set, and nothing of the change is kept
    assert (fluid.dragLaw, fluid.Cd) == ('constCd', 0.4)
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"dragLaw='DiFelice' does not read Cd=0.4; cleared to the default"):
        fluid.dragLaw = 'DiFelice'  # the old law's parameter goes with it, and the engine says so
    assert fluid.Cd is None
    O.step()  # the step has nothing left to refuse
    with pytest.raises(ValueError, match=r"Cd: required when dragLaw='constCd'.*engine.set\(dragLaw='constCd', Cd=0.44\)"):
        fluid.dragLaw = 'constCd'
    fluid.set(Cd=0.5, dragLaw='constCd')  # any order in one call
    O.step()
    assert fluid.stepMode == 'native' and fluid.dragLaw == 'constCd'


def test_bench_floor_engine_adds_nothing(O):
    """The benchmark's floor (simplifiedfluid.benchmarking) reads and adds zero forces natively."""
    from simplifiedfluid.benchmarking import floorEngine
    ids = randomCloud(O, 40, BOX)
    fluid = cloudEngine()
    O.engines = stillEngines(fluid)
    O.step()
    runner, floor = floorEngine(fluid)
    O.engines = stillEngines(runner)
    O.run(5, True)
    assert not forcesOf(O, ids).any()
    del floor
    gc.collect()
    with pytest.raises(RuntimeError, match='native state was released'):
        O.step()  # the runner outlived what it stepped: a clear error, never a call into freed memory
    O.engines = [wrapper.ForceResetter()]
    O.step()
