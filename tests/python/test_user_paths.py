"""What YADE users do off the guide's path: the engine placed after NewtonIntegrator, settings
refused when they are set (never at a later step), misspelled names, PyRunner habits, the
viscosity forgotten, polydisperse groups, and how a step's error reads."""
import os
import subprocess
import textwrap
import threading
import warnings

import pytest

from yade import utils, wrapper

import simplifiedfluid as sf

from scenes import cloudEngine, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))
RHO_P, D = 2500.0, 1e-3


def glassSphere(O):
    """One glass bead of 1 mm in water, at rest; returns its id and its terminal velocity (SchillerNaumann)."""
    mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
    i = O.bodies.append(utils.sphere((0.05, 0.05, 0.5), D / 2, material=mat))
    O.dt = 1e-4
    return i


def waterEngine(**kw):
    return sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 1.0)), fluidDensity=1000.0, fluidViscosity=1e-6,
                                    buoyancy='hydrostatic', dragIntegration='implicit', cellSizeRelative=20, **kw)


# ---- where the engine stands in O.engines -------------------------------------------------------
def test_an_engine_after_the_integrator_is_refused_where_o_engines_is_set_naming_the_fix(O):
    """Placed after NewtonIntegrator the drag is added after the integration: the bead free-fell
    (-4.905 m/s after 0.5 s). The assignment to O.engines refuses it, and O.engines stays as it was."""
    i = glassSphere(O)
    fluid = waterEngine(label='water')
    newton = wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)
    with pytest.raises(sf.SimplifiedFluidError) as error:
        O.engines = [wrapper.ForceResetter(), newton, fluid]
    text = str(error.value)
    assert text.startswith("SimplifiedFluidEngine 'water' stands at O.engines[2], after the NewtonIntegrator at O.engines[1]")
    assert 'Put it after the ForceResetter and before the NewtonIntegrator' in text and 'PyRunner' not in text
    assert len(O.engines) == 0 and O.iter == 0
    O.engines = [wrapper.ForceResetter(), fluid, newton]  # the fix the message names
    O.run(5000, True)
    vz = O.bodies[i].state.vel[2]
    assert -0.2 < vz < -0.1  # settling near its terminal velocity (0.146 m/s), not free fall (-4.9 m/s)


def test_a_force_resetter_between_the_engine_and_the_integrator_is_refused(O):
    glassSphere(O)
    with pytest.raises(sf.SimplifiedFluidError, match=r"^SimplifiedFluidEngine stands at O.engines\[0\], and the "
                                                      r"ForceResetter at O.engines\[1\] clears its forces before the "
                                                      r"NewtonIntegrator at O.engines\[2\] reads them"):
        O.engines = [waterEngine(), wrapper.ForceResetter(), wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]


def test_no_integrator_at_all_is_warned_of_once_and_implicit_drag_says_it_takes_no_gravity(O):
    randomCloud(O, 10, BOX)
    O.engines = [wrapper.ForceResetter(), cloudEngine(dragIntegration='implicit', verbosity=1)]
    O.dt = 1e-5
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(3, True)
        O.step()
    said = [str(w.message) for w in caught if 'no NewtonIntegrator' in str(w.message)]
    assert len(said) == 1 and "dragIntegration='implicit' takes g = 0" in said[0]


def test_buoyancy_without_an_integrator_is_an_error(O):
    glassSphere(O)
    O.engines = [wrapper.ForceResetter(), waterEngine()]
    with pytest.raises(RuntimeError, match=r"^SimplifiedFluidError: buoyancy: 'hydrostatic' needs the gravity of a "
                                           r"NewtonIntegrator in O.engines"):
        O.step()


# ---- how a step's error reads -----------------------------------------------------------------
@pytest.mark.parametrize('bridge', ['auto', 'python'])
def test_an_error_of_a_step_reads_as_the_engines_own_under_step_and_run(O, bridge):
    """No 'PyRunner error. COMMAND: ...' frame: the message starts with the engine's error type."""
    glassSphere(O)
    O.engines = [wrapper.ForceResetter(), waterEngine(bridge=bridge)]
    for drive in (O.step, lambda: O.run(1, True)):
        with pytest.raises(RuntimeError) as error:
            drive()
        text = str(error.value)
        assert text.startswith("SimplifiedFluidError: buoyancy: 'hydrostatic' needs the gravity") and 'COMMAND' not in text


def test_an_error_of_a_step_is_printed_once_under_yade_x(tmp_path):
    script = tmp_path / 'no_gravity.py'
    script.write_text(textwrap.dedent("""
        from yade import utils, wrapper
        import simplifiedfluid as sf
        O = wrapper.Omega()
        O.bodies.append(utils.sphere((0.05, 0.05, 0.05), 0.001))
        O.engines = [wrapper.ForceResetter(), sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.1)), fluidDensity=1000,
                                                                       fluidViscosity=1e-6, buoyancy='hydrostatic')]
        O.dt = 1e-5
        O.step()
        """))
    out = subprocess.run(['yade', '-n', '-x', str(script)], capture_output=True, text=True, timeout=120,
                         env={**os.environ, 'PYTHONPATH': os.environ['SFE_PYTHONPATH']})
    printed = out.stdout + out.stderr
    assert printed.count("buoyancy: 'hydrostatic' needs the gravity of a NewtonIntegrator") == 1, printed
    assert 'PyRunner error' not in printed and 'COMMAND' not in printed


# ---- settings refused when they are set ---------------------------------------------------------
REFUSED_WHEN_SET = [
    (dict(dragLaw='DiFelice'), dict(Cd=0.5), r"Cd: only dragLaw='constCd' reads it, and dragLaw is 'DiFelice'"),
    (dict(), dict(symmetryAxis=(0, 0, 1)), r"symmetryAxis: only dragLaw='Zastawny' reads it"),
    (dict(), dict(zastawnyCoefficients='ellipsoid5:2'), r"zastawnyCoefficients: only dragLaw='Zastawny' reads it"),
    (dict(), dict(dragLaw='constCd'), r"Cd: required when dragLaw='constCd'"),
    (dict(), dict(fieldUpdateInterval=10**12), r"fieldUpdateInterval: accepted values are >= 1 and <= 2147483647"),
    (dict(), dict(meshSamples=2**40), r"meshSamples: accepted values are >= 1 and <= 2147483647"),
    (dict(), dict(ids=[2**33]), r"ids: body ids must be integers from 0 to 2147483647"),
    (dict(), dict(volumeFractionThreshold=0.95), r"volumeFractionThreshold: 0.95 can never be reached"),
    (dict(volumeFractionThreshold=0.8), dict(volumeFractionMax=0.7), r"volumeFractionMax: 0.7 clips every volume fraction below"),
    (dict(), dict(inflowMask=lambda p: 1.0), r"inflowMask: only flowModel='pressure' reads it"),
    (dict(mask=1), dict(ids=[0, 1]), r"ids, mask: give one of them"),
    (dict(), dict(dragLaw='Difelice'), r"dragLaw: unknown 'Difelice' \(did you mean 'DiFelice'\?\)"),
    (dict(), dict(dragLaw='Schiller_Naumann'), r"dragLaw: unknown 'Schiller_Naumann' \(did you mean 'SchillerNaumann'\?\)"),
    (dict(), dict(buoyancy='pressure_gradient'), r"buoyancy: unknown 'pressure_gradient' \(did you mean 'pressureGradient'\?\)"),
]


@pytest.mark.parametrize('start, change, message', REFUSED_WHEN_SET, ids=[next(iter(c)) + '-' + m[:12] for _, c, m in REFUSED_WHEN_SET])
def test_a_setting_that_a_step_would_refuse_is_refused_when_it_is_set(O, start, change, message):
    """Each of these was accepted when set and refused at the next step (a FATAL ERROR in a
    background O.run()). Now the assignment raises, the engine keeps its values, and it steps."""
    randomCloud(O, 20, BOX)
    fluid = cloudEngine(**start)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.step()
    before = {name: getattr(fluid, name) for name in change}
    name, value = next(iter(change.items()))
    with pytest.raises(ValueError, match='^' + message):
        setattr(fluid, name, value)
    with pytest.raises(ValueError, match='^' + message):
        fluid.set(**change)
    assert {n: getattr(fluid, n) for n in change} == before
    O.run(2, True)
    assert O.iter == 3


def test_set_takes_several_values_in_any_order_and_keeps_none_when_one_is_refused(O):
    randomCloud(O, 20, BOX)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    O.step()
    fluid.set(Cd=0.5, dragLaw='constCd')
    assert (fluid.dragLaw, fluid.Cd) == ('constCd', 0.5)
    with pytest.raises(ValueError, match=r'^fluidDensity: must be >= 0'):
        fluid.set(fluidViscosity=1e-3, fluidDensity=-1.0)
    assert fluid.fluidViscosity == 1e-6
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"dragLaw='Zastawny' does not read Cd=0.5; cleared to the default"):
        fluid.set(dragLaw='Zastawny', symmetryAxis=(0, 0, 1))
    assert (fluid.Cd, fluid.symmetryAxis) == (None, (0.0, 0.0, 1.0))
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"dragLaw='DiFelice' does not read symmetryAxis=\(0.0, 0.0, 1.0\)"):
        fluid.dragLaw = 'DiFelice'
    O.run(2, True)
    assert 'Cd' not in fluid.command and 'symmetryAxis' not in fluid.command  # cleared values are not saved either


def test_a_flow_model_change_clears_what_only_the_old_model_reads(O):
    fluid = cloudEngine(flowModel='pressure', inflowMask=lambda p: 1.0, verbosity=1)
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"flowModel='level' does not read inflowMask="):
        fluid.flowModel = 'level'
    assert fluid.inflowMask is None


def test_a_refused_setting_during_a_background_run_leaves_the_run_going(O):
    randomCloud(O, 20, BOX)
    fluid = cloudEngine(dragLaw='DiFelice')
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.run(400)
    try:
        with pytest.raises(ValueError, match=r"^Cd: only dragLaw='constCd' reads it"):
            fluid.Cd = 0.5
        fluid.fluidDensity = 1100.0  # a valid change during the run
    finally:
        O.wait()
    assert O.iter == 400 and fluid.fluidDensity == 1100.0


def test_misspelled_names_and_pyrunner_knobs_are_refused_with_the_name_meant(O):
    fluid = cloudEngine()
    with pytest.raises(AttributeError, match=r"^SimplifiedFluidEngine has no attribute 'fluidDensty' \(did you mean "
                                             r"'fluidDensity'\?\)"):
        fluid.fluidDensty = 5
    with pytest.raises(AttributeError, match=r"did you mean 'cellSizeRelative'\?"):
        fluid.cellsizerelative
    for knob in ('iterPeriod', 'virtPeriod', 'nDo', 'command', 'initRun'):
        with pytest.raises(AttributeError, match=rf"^{knob}: a PyRunner's {knob} does not apply to SimplifiedFluidEngine.*"
                                                 "fieldUpdateInterval"):
            setattr(fluid, knob, 10)
    with pytest.raises(AttributeError, match=r"did you mean 'fieldUpdateInterval'\?"):
        fluid.set(fieldUpdateIntervall=3)
    fluid.label, fluid.dead = 'renamed', False  # YADE's own attributes stay settable
    with pytest.raises(ValueError, match=r"^label: '2x' is not a Python name"):
        fluid.label = '2x'
    assert fluid.label == 'renamed'


def test_settings_set_from_another_thread_are_checked_there(O):
    fluid = cloudEngine()
    errors = []

    def setBad():
        try:
            fluid.Cd = 0.4
        except ValueError as e:
            errors.append(str(e))
    thread = threading.Thread(target=setBad)
    thread.start()
    thread.join()
    assert len(errors) == 1 and errors[0].startswith("Cd: only dragLaw='constCd' reads it")


# ---- viscosity and density ----------------------------------------------------------------------
def test_a_forgotten_viscosity_is_warned_of_once_with_the_viscosity_hydroforceengine_takes(O):
    randomCloud(O, 10, BOX)
    fluid = cloudEngine(fluidViscosity=0.0, verbosity=1)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(3, True)
        fluid.fluidDensity = 1100.0  # configures again: still said once
        O.step()
    said = [str(w.message) for w in caught if 'fluidViscosity is 0' in str(w.message)]
    assert len(said) == 1
    assert "dragLaw='SchillerNaumann' takes its inviscid limit" in said[0] and "viscoDyn is the dynamic one, mu" in said[0]
    quiet = cloudEngine(fluidViscosity=0.0, dragLaw='constCd', Cd=0.44, verbosity=1)  # constCd reads no viscosity
    O.engines = standardEngines(quiet)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.step()
    assert not [w for w in caught if 'fluidViscosity is 0' in str(w.message)]


# ---- polydisperse groups ------------------------------------------------------------------------
def bidisperse(O, large, n=60, small=0.001):
    """n small spheres and 2 of diameter large in a 20 mm box."""
    randomCloud(O, n, ((0.002, 0.002, 0.002), (0.018, 0.018, 0.078)), radius=(small / 2, small / 2))
    mat = O.materials[0]
    O.bodies.append([utils.sphere((0.01, 0.01, 0.02 + 0.03 * k), large / 2, material=mat) for k in range(2)])


def test_cells_sized_by_a_few_large_spheres_are_warned_of_with_the_grid_they_gave(O):
    bidisperse(O, large=0.01)  # a radius ratio of 10
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.02, 0.02, 0.08)), fluidDensity=1000.0, fluidViscosity=1e-6, verbosity=1)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"the cells are sized by the group's largest diameter, 0.01 m, 10.0 "
                                                       r"times its median diameter 0.001 m: cellSizeRelative=5 gives cells of "
                                                       r"0.02 m, a grid of 1 x 1 x 1; for finer cells set referenceDiameter"):
        O.step()
    assert fluid.gridShape == (1, 1, 1)


def test_cells_below_the_largest_sphere_are_warned_of_with_centroid_binning_only(O):
    bidisperse(O, large=0.004)
    for method, warned in (('centroid', True), ('overlap', False)):
        fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.02, 0.02, 0.08)), fluidDensity=1000.0, fluidViscosity=1e-6,
                                         referenceDiameter=0.001, cellSizeRelative=2, volumeFractionMethod=method, verbosity=1)
        O.engines = standardEngines(fluid)
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            O.step()
        said = [str(w.message) for w in caught if 'smaller than the largest sphere' in str(w.message)]
        assert len(said) == int(warned)
        if warned:
            assert said[0].startswith("the cells (0.002 m) are smaller than the largest sphere (0.004 m)")
        assert not [w for w in caught if 'sized by the group' in str(w.message)]  # referenceDiameter chose the cells


# ---- a saved scene ----------------------------------------------------------------------------
def test_a_scene_loaded_where_the_package_was_never_imported(O, tmp_path):
    """yade loads the scene and steps it before anything imports simplifiedfluid: the saved command
    imports it inside the step, where O.engines must not be swapped (YADE would apply the swap at the
    next step, over the script's own change). The PyRunner hosts the engine instead; a later O.load
    in that process puts the engine itself in O.engines."""
    randomCloud(O, 30, BOX)
    fluid = cloudEngine(label='water')
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.step()
    path = str(tmp_path / 'scene.xml')
    O.save(path)
    script = tmp_path / 'reload.py'
    script.write_text(textwrap.dedent(f"""
        import builtins, sys
        from yade import wrapper
        O = wrapper.Omega()
        O.load({path!r})
        print('BEFORE', type(O.engines[1]).__name__, 'simplifiedfluid' in sys.modules)
        water.fluidDensity = 2000.0  # set on the saved PyRunner: the engine takes it at its first step
        O.step()
        import simplifiedfluid as sf
        engine = sf.engineOf(O.engines[1])
        print('AFTER', type(O.engines[1]).__name__, type(engine).__name__, engine.stepMode, builtins.water is engine,
              engine.fluidDensity)
        O.engines = O.engines[:1] + O.engines[2:]  # the script takes the engine out
        O.run(2, True)
        print('ENGINES', len(O.engines))
        O.load({path!r})
        print('RELOADED', type(O.engines[1]).__name__, type(builtins.water).__name__)
        """))
    out = subprocess.run(['yade', '-n', '-x', str(script)], capture_output=True, text=True, timeout=120,
                         env={**os.environ, 'PYTHONPATH': os.environ['SFE_PYTHONPATH']})
    lines = [l for l in out.stdout.splitlines() if l.split(' ')[0] in ('BEFORE', 'AFTER', 'ENGINES', 'RELOADED')]
    assert lines == ['BEFORE PyRunner False', 'AFTER PyRunner SimplifiedFluidEngine native True 2000.0', 'ENGINES 2',
                     'RELOADED SimplifiedFluidEngine SimplifiedFluidEngine'], out.stdout + out.stderr


def test_the_saved_command_names_the_engine_not_a_memory_address(O, tmp_path):
    from simplifiedfluid.persistence import commandToken
    fluid = cloudEngine(label='water')
    token = commandToken(fluid.command)
    assert str(id(fluid)) not in fluid.command and len(token) == 16
    O.engines = standardEngines(fluid)
    O.saveTmp('token')
    O.loadTmp('token')
    loaded = O.engines[1]
    assert loaded is not fluid and commandToken(loaded.command) == token and loaded.command == fluid.command


def test_warnings_come_again_for_a_new_engine_after_a_reset(O):
    """Python shows a warning once per text and place; the engine says each kind once per engine."""
    for _ in range(2):
        O.reset()
        randomCloud(O, 5, BOX)
        O.engines = [wrapper.ForceResetter(), cloudEngine(fluidViscosity=0.0, verbosity=1, label='again')]
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('default')  # Python's own default: once per text and place
            O.step()
        said = [str(w.message) for w in caught]
        assert any('fluidViscosity is 0' in m for m in said) and any('no NewtonIntegrator' in m for m in said), said


def test_a_dead_integrator_gives_no_gravity(O):
    glassSphere(O)
    O.engines = [wrapper.ForceResetter(), waterEngine(), wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), dead=True)]
    with pytest.raises(RuntimeError, match=r"buoyancy: 'hydrostatic' needs the gravity of a NewtonIntegrator.*none is there alive"):
        O.step()


def test_yades_own_attribute_calls_see_the_engines_attributes(O):
    fluid = cloudEngine()
    fluid.updateAttrs({'fluidDensity': 998.0, 'label': 'viaUpdate'})
    assert (fluid.fluidDensity, fluid.label) == (998.0, 'viaUpdate')
    with pytest.raises(ValueError, match=r'^fluidDensity: must be >= 0'):
        fluid.updateAttrs({'fluidDensity': -1.0})
    d = fluid.dict()
    assert d['fluidDensity'] == 998.0 and d['label'] == 'viaUpdate' and 'iterPeriod' not in d and 'command' not in d
    with pytest.raises(TypeError, match=r"^iterPeriod: a PyRunner's iterPeriod does not apply"):
        sf.SimplifiedFluidEngine(iterPeriod=10)
