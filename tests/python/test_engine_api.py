"""The engine's Python API: defaults, bad input, labels and docs, the verbosity rule."""
import builtins
import math
import os
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
from yade import wrapper

import simplifiedfluid as sf

from scenes import cloudEngine, forcesOf, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))
REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def test_defaults_are_those_of_the_model():
    e = sf.SimplifiedFluidEngine()
    assert (e.fluidDensity, e.fluidViscosity, e.cellSizeRelative, e.direction, e.resistanceRatio) == (0, 0, 5, 'z', 10)
    assert (e.volumeFractionThreshold, e.attenuate, e.voidfractionCorrection, e.fieldUpdateInterval, e.verbosity) == (1, 1, True, 1, 2)
    assert (e.dragLaw, e.buoyancy, e.bridge, e.mask, e.ids, e.region, e.Cd) == ('SchillerNaumann', 'none', 'auto', 0, None, None, None)
    assert {'SchillerNaumann', 'DiFelice', 'Zastawny', 'constCd', 'BVK', 'Gidaspow'} <= set(sf.dragLawNames())


BAD_INPUT = [
    (dict(dragLaw='Stokes'), f"dragLaw: unknown 'Stokes'; valid: {', '.join(sf.dragLawNames())}"),
    (dict(fluidViscosity=-1e-6), 'fluidViscosity: must be >= 0'),
    (dict(fluidDensity=-1), 'fluidDensity: must be >= 0'),
    (dict(fluidDensity=float('nan')), 'fluidDensity: expected a finite number'),
    (dict(region=((0, 0, 0), (1, 0, 1))), 'region: empty or inverted box'),
    (dict(region=((0, 0, 0), (-1, 1, 1))), 'region: empty or inverted box'),
    (dict(region='water'), 'region: expected a box'),
    (dict(direction='w'), "direction: unknown 'w'; valid: x, y, z"),
    (dict(dragLaw='constCd'), "Cd: required when dragLaw='constCd'"),
    (dict(Cd=-0.4), 'Cd: must be > 0'),
    (dict(cellSizeRelative=0), 'cellSizeRelative: must be > 0'),
    (dict(verbosity=3), 'verbosity: accepted values are 0, 1, 2'),
    (dict(fieldUpdateInterval=0), 'fieldUpdateInterval: accepted values are >= 1'),
    (dict(fieldUpdateInterval=1.5), 'fieldUpdateInterval: expected an integer'),
    (dict(buoyancy='archimedes'), "buoyancy: unknown 'archimedes'; valid: none, hydrostatic"),
    (dict(bridge='fast'), "bridge: unknown 'fast'; valid: auto, native, python"),
    (dict(ids=[1, -2]), 'ids: body ids must be integers from 0 to 2147483647'),
    (dict(ids=[1], mask=2), 'ids, mask: give one of them'),
    (dict(volumeFractionMax=1.2), 'volumeFractionMax: must be below 1'),
    (dict(volumeFractionThreshold=0.95), 'volumeFractionThreshold: 0.95 can never be reached'),
    (dict(zastawnyCoefficients=(1, 2)), 'zastawnyCoefficients: expected one of ellipsoid5:4, ellipsoid5:2 or 9 finite numbers'),
    (dict(symmetryAxis=(0, 0, 0)), 'symmetryAxis: expected None or a non-zero vector'),
    (dict(flowModel='3d'), f"flowModel: unknown '3d'; valid: {', '.join(sf.flowModelNames())}"),
    (dict(inflowMask=0.5), 'inflowMask: expected None or a callable'),
    (dict(inflowMask=lambda p: 1.0), "inflowMask: only flowModel='pressure' reads it, and flowModel is 'level'"),
]


@pytest.mark.parametrize('kw, message', BAD_INPUT, ids=[m.split(':')[0] for _, m in BAD_INPUT])
def test_bad_input_raises_a_clear_error(O, kw, message):
    with pytest.raises(ValueError) as error:
        sf.SimplifiedFluidEngine(**kw)
    assert message in str(error.value)
    # the same value set later on a valid engine is refused too, and leaves the engine as it was
    e = cloudEngine()
    before = {k: getattr(e, k) for k in kw}
    if len(kw) == 1 and 'Cd' not in message and 'can never' not in message and 'only flowModel' not in message:
        with pytest.raises(ValueError, match=message.split(':')[0]):
            setattr(e, *next(iter(kw.items())))
        assert {k: getattr(e, k) for k in kw} == before


def test_unknown_attribute_is_refused():
    valid = re.escape(', '.join(a.name for a in sf.ATTRIBUTES))
    with pytest.raises(TypeError, match=r"unknown attribute 'fluidDensty' \(did you mean 'fluidDensity'\?\); valid: " + valid):
        sf.SimplifiedFluidEngine(fluidDensty=1000)


def test_errors_at_the_first_step_leave_yade_usable(O):
    randomCloud(O, 20, BOX)
    fluid = cloudEngine(region=None)
    O.engines = standardEngines(fluid)
    with pytest.raises(RuntimeError, match='region: required'):
        O.step()
    with pytest.raises(ValueError, match='exceeds the limit of 8000000'):  # the scene holds bodies: refused when set
        fluid.set(cellSizeRelative=1e-4, region=((0, 0, 0), (10, 10, 10)))
    fluid = cloudEngine(region=None)  # set up before the bodies: the first step finds it
    O.bodies.clear()
    fluid.set(cellSizeRelative=1e-4, region=((0, 0, 0), (10, 10, 10)))
    randomCloud(O, 20, BOX)
    O.engines = standardEngines(fluid)
    with pytest.raises(RuntimeError, match='exceeds the limit of 8000000'):
        O.step()
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    O.run(3, True)
    assert fluid.dragForce(0).norm() > 0 and np.all(np.isfinite(fluid.fluidVelocity))


def test_grid_limit_message_names_the_counts_and_the_fix(O):
    randomCloud(O, 5, BOX, radius=(0.001, 0.001))
    with pytest.raises(ValueError, match=r'^grid: 500 x 500 x 500 = 125000000 cells exceeds the limit of 8000000; raise cellSizeRelative'):
        cloudEngine(cellSizeRelative=1, region=((0, 0, 0), (1, 1, 1)))


def test_the_pressure_models_inflow_mask_and_grid_are_checked_at_the_grid(O):
    """A mask value outside [0, 1] is refused, naming the point of the lower face; a pressure-model grid
    of more than 1e6 cells is warned of (its solve takes seconds per update), the level model's not."""
    randomCloud(O, 20, BOX)
    with pytest.raises(ValueError, match=r'inflowMask: expected a number in \[0, 1\] at every point of the lower face; at \(0\.1\d*, '
                                         r'[\d.]+, 0\.0\) it gave 2\.0'):
        cloudEngine(flowModel='pressure', inflowMask=lambda p: 2.0 if p[0] > 0.1 else 0.0)
    big = dict(region=((0, 0, 0), (1, 1, 1.2)), referenceDiameter=0.01, cellSizeRelative=1,  # 100 x 100 x 120 cells
               volumeFractionMethod='overlap')  # cells below the largest sphere: centroid binning would be warned of
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"flowModel='pressure' on 1200000 cells: every field update solves"):
        cloudEngine(flowModel='pressure', **big).checkScene()
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        cloudEngine(**big).checkScene()


@pytest.mark.parametrize('options, result, gamg', [
    ('-sfe_pressure_pc_mg_levels 2', "RESULT refused RuntimeError: ValueError: pressureSolver='GMG': PETSC_OPTIONS cannot set its "
     "levels (-sfe_pressure_pc_mg_levels 2): the grid gives 3", 'RESULT gamg GAMG gamg'),
    ('-sfe_pressure_pc_type nonsense', "RESULT refused RuntimeError: RuntimeError: pressureSolver: PETSc's KSPSetFromOptions failed "
     "(PETSc error 86: Unable to find requested PC type nonsense; check PETSC_OPTIONS, whose options here take the prefix -sfe_pressure_)",
     'RESULT gamg refused RuntimeError'),
    ('-sfe_pressure_pc_type gamg', 'RESULT ran GMG gamg', 'RESULT gamg GAMG gamg'),
    ('-sfe_pressure_pc_tipe gamg', "RESULT refused RuntimeError: ValueError: pressureSolver: PETSC_OPTIONS holds -sfe_pressure_pc_tipe, "
     "which the pressure solve did not read: a name misspelt, or an option of another solver or preconditioner than this one; "
     "-sfe_pressure_ksp_view in PETSC_OPTIONS prints what the solve used", 'RESULT gamg refused RuntimeError'),
    ('-ksp_monitor', "RESULT refused RuntimeError: ValueError: pressureSolver: PETSC_OPTIONS holds -ksp_monitor, which the pressure solve "
     "did not read: its options take the prefix -sfe_pressure_ (-sfe_pressure_ksp_monitor, not -ksp_monitor); -sfe_pressure_ksp_view in "
     "PETSC_OPTIONS prints what the solve used", 'RESULT gamg refused RuntimeError'),
    ('-sfe_pressure_ksp_rtol 1e-3', "RESULT refused RuntimeError: ValueError: pressureSolver: PETSC_OPTIONS cannot set -sfe_pressure_ksp_rtol: "
     "the engine sets the solve's relative tolerance (1e-10) and its iteration limit at every solve",
     'RESULT gamg refused RuntimeError'),
    ('', 'RESULT ran GMG mg', 'RESULT gamg GAMG gamg')])
def test_petsc_options_reach_the_solve_but_not_the_geometric_levels(options, result, gamg):
    """PETSC_OPTIONS may change PETSc's options, and solveReport names the preconditioner they chose;
    not GMG's levels, which the grid gives: PCMG would coarsen a grid it does not have and stop the
    process. A refused or unknown option stops the step with PETSc's words and the prefix, and so does
    an option for the solve that it did not read (misspelt, or without the prefix), which PETSc
    ignores; the scene goes on with another solver; GAMG then starts on a KSP of its own, not the one
    the failure left."""
    script = os.path.join(os.path.dirname(os.path.abspath(__file__)), 'yade_scripts', 'petsc_options.py')
    run = subprocess.run(['yade', '-n', '-x', script], capture_output=True, text=True, timeout=300,
                         env=dict(os.environ, PETSC_OPTIONS=options, PYTHONPATH=os.environ['SFE_PYTHONPATH']))
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert result in run.stdout.splitlines(), run.stdout[-2000:]
    assert 'RESULT then IC True' in run.stdout
    assert gamg in run.stdout.splitlines(), run.stdout[-2000:]


def test_an_output_is_read_not_set(O):
    fluid = cloudEngine()
    with pytest.raises(AttributeError, match=r"^solveReport: an output, which the engine writes: it can be read \(engine.solveReport\), not set$"):
        fluid.solveReport = {}
    with pytest.raises(AttributeError, match=r"^fluidForce: a method of the engine, to call \(engine.fluidForce\(...\)\), not to set$"):
        fluid.set(fluidForce=1)


def test_the_pressure_solvers_give_the_same_forces(O):
    """The four linear solvers reach one tolerance: the same forces to 1e-8 of the largest; the report names
    the one used ('auto' takes IC on a small grid), and none in the level model; a misspelled name is
    refused when set."""
    ids = randomCloud(O, 300, BOX)
    O.saveTmp('cloud')
    forces = {}
    for solver in ('IC', 'GAMG', 'BoomerAMG', 'GMG', 'auto'):
        O.loadTmp('cloud')
        fluid = cloudEngine(flowModel='pressure', inflowVelocity=0.02, pressureSolver=solver)
        O.engines = standardEngines(fluid, integrate=False)
        O.step()
        assert fluid.solveReport['converged']
        assert fluid.solveReport['solver'] == ('IC' if solver == 'auto' else solver)
        assert fluid.solveReport['preconditioner'] == {'GAMG': 'gamg', 'BoomerAMG': 'hypre', 'GMG': 'mg'}.get(solver, 'IC')
        forces[solver] = forcesOf(O, ids)
    scale = np.abs(forces['IC']).max()
    assert scale > 0
    for solver in ('GAMG', 'BoomerAMG', 'GMG', 'auto'):
        assert np.abs(forces[solver] - forces['IC']).max() < 1e-8 * scale, solver
    with pytest.raises(ValueError, match=r"pressureSolver: unknown 'amg' \(did you mean 'GAMG'\?\); valid: auto, IC, GAMG, BoomerAMG, GMG"):
        fluid.pressureSolver = 'amg'
    O.loadTmp('cloud')  # the level model solves no system: its report is zeros and no solver
    level = cloudEngine(pressureSolver='GAMG')
    O.engines = standardEngines(level, integrate=False)
    O.step()
    assert level.solveReport['solver'] is None and level.solveReport['preconditioner'] is None and level.solveReport['iterations'] == 0


def test_label_and_help(O):
    fluid = cloudEngine(label='water')
    O.engines = standardEngines(fluid)
    assert builtins.water is fluid
    assert O.engines[1] is fluid and isinstance(fluid, wrapper.PyRunner)
    doc = sf.SimplifiedFluidEngine.__doc__
    for a in sf.ATTRIBUTES:
        assert f'{a.name} (default {a.default!r}; {a.accepts}; a change redoes: ' in doc
    assert 'Kinematic fluid viscosity nu = mu / rho_f [m^2/s]' in sf.SimplifiedFluidEngine.fluidViscosity.__doc__
    assert str(fluid) == repr(fluid) == "<SimplifiedFluidEngine label='water' dragLaw='SchillerNaumann' region=" + repr(fluid.region) + ">"


def test_zero_density_warns_once(O):
    randomCloud(O, 20, BOX)
    fluid = cloudEngine(fluidDensity=0)
    O.engines = standardEngines(fluid)
    with pytest.warns(sf.SimplifiedFluidWarning, match='fluidDensity is 0'):
        O.step()
    with warnings.catch_warnings():
        warnings.simplefilter('error')
        O.step()
    assert fluid.dragForce(0).norm() == 0


@pytest.mark.parametrize('verbosity', [0, 1, 2])
def test_zastawny_outside_its_range_follows_the_verbosity_rule(O, verbosity):
    randomCloud(O, 20, BOX, speed=1.0)  # Re up to ~1e4, above the validity range 300
    fluid = cloudEngine(dragLaw='Zastawny', verbosity=verbosity)
    O.engines = standardEngines(fluid)
    if verbosity == 2:
        with pytest.raises(RuntimeError, match=r'Zastawny: \d+ particles outside the law'):
            O.step()
        return
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.step()
    assert len([w for w in caught if 'Zastawny' in str(w.message)]) == (1 if verbosity == 1 else 0)
    assert fluid.assertionCounts['zastawnyRange'] > 0
    assert all(np.isfinite(fluid.dragForce(i)).all() for i in range(20))


def test_zastawny_orientation_changes_the_drag(O):
    ids = randomCloud(O, 1, BOX, speed=0.0)
    O.bodies[ids[0]].state.vel = (0, 0, -0.01)
    O.bodies[ids[0]].shape.radius = 0.001  # Re = 20, inside the validity range
    forces = {}
    for axis in [None, (0, 0, 1), (1, 0, 0)]:
        fluid = cloudEngine(dragLaw='Zastawny', symmetryAxis=axis)
        O.engines = standardEngines(fluid, integrate=False)
        O.step()
        forces[axis] = fluid.dragForce(ids[0])[2]
    assert forces[None] == forces[(0, 0, 1)]  # phi = 0 either way
    assert forces[(1, 0, 0)] > 1.05 * forces[(0, 0, 1)]  # broadside drag is larger


def test_import_inside_a_yade_script(tmp_path):
    script = tmp_path / 'check.py'
    script.write_text("import simplifiedfluid as sf\n"
                      "O.bodies.append(sphere((0.5, 0.5, 0.5), 0.01))\n"
                      "fluid = sf.SimplifiedFluidEngine(region=((0,0,0),(1,1,1)), fluidDensity=1000, fluidViscosity=1e-6)\n"
                      "O.engines = [ForceResetter(), fluid, NewtonIntegrator(gravity=(0,0,-9.81))]\n"
                      "O.dt = 1e-3; O.run(5, True)\n"
                      "print('DRAG', fluid.bridgeInUse, fluid.dragForce(0)[2] > 0)\n")
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'])
    out = subprocess.run(['yade', '-n', '-x', str(script)], capture_output=True, text=True, env=env, timeout=120)
    assert 'DRAG native True' in out.stdout, out.stdout + out.stderr


def test_settings_changed_mid_run_apply_at_the_next_step(O):
    ids = randomCloud(O, 20, BOX, speed=0.0)
    for i in ids:
        O.bodies[i].dynamic = False  # at rest under gravity: the force is the buoyancy alone
    fluid = cloudEngine(fieldUpdateInterval=10, regionMotion=(0.0, 0.0, 0.01))
    O.engines = standardEngines(fluid)
    O.dt = 0.1
    O.run(3, True)
    assert fluid.dragForce(ids[0]).norm() == 0 and fluid.gridOrigin[2] == pytest.approx(0.002, abs=1e-15)
    fluid.buoyancy = 'hydrostatic'
    fluid.regionMotion = None
    O.step()  # within the 10-step field interval
    volume = 4 / 3 * math.pi * O.bodies[ids[0]].shape.radius ** 3
    assert fluid.fluidForce(ids[0])[2] == pytest.approx(1000 * 9.81 * volume, rel=1e-12)
    assert tuple(fluid.gridOrigin) == (0, 0, 0)  # back to the region's own position


@pytest.mark.parametrize('bridge,integration', [('native', 'explicit'), ('native', 'implicit'), ('python', 'explicit')])
def test_fluid_force_is_the_drag_plus_the_buoyancy_and_what_reaches_o_forces(O, bridge, integration):
    ids = randomCloud(O, 40, BOX, seed=5)
    fluid = cloudEngine(buoyancy='hydrostatic', bridge=bridge, dragIntegration=integration)
    O.engines = standardEngines(fluid)  # the only engine that adds force; NewtonIntegrator's gravity is not in O.forces
    O.dt = 1e-4
    O.run(3, True)
    g = np.array([0, 0, -9.81])
    for i in ids:
        drag, total = np.array(fluid.dragForce(i)), np.array(fluid.fluidForce(i))
        buoyancy = -1000.0 * 4 / 3 * math.pi * O.bodies[i].shape.radius ** 3 * g
        assert np.linalg.norm(drag) > 0 and not np.allclose(drag, total)
        assert np.allclose(total - drag, buoyancy, rtol=0, atol=1e-12 * np.linalg.norm(buoyancy))
        assert fluid.fluidForce(i) == O.forces.f(i, True)


def test_without_buoyancy_the_drag_is_the_whole_fluid_force(O):
    ids = randomCloud(O, 20, BOX, seed=6)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(2, True)
    assert all(fluid.dragForce(i) == fluid.fluidForce(i) == O.forces.f(i, True) for i in ids)
