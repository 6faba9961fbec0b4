"""Which steps enter Python, and why (engine.stepReasons, pkg/core/step/StepPlan.hpp): for each kind of
scene the tests use, the exact counts of a short run, so that a change that sends more steps to
Python than the scene needs fails here."""
import pytest
from yade import geom, pack, utils
from yade.minieigenHP import Matrix3

import simplifiedfluid as sf

from scenes import cloudEngine, randomCloud, standardEngines

BOX = ((0.02, 0.02, 0.05), (0.18, 0.18, 0.35))


def nonZero(reasons):
    return {k: v for k, v in reasons.items() if v}


def run(O, steps, withMesh=False, **settings):
    randomCloud(O, 60, BOX)
    if withMesh:  # a facet box among the spheres, its field updates every 5 steps
        settings.update(sourceMesh=O.bodies.append(geom.facetBox((0.1, 0.1, 0.2), (0.03, 0.03, 0.03), wallMask=63)), fieldUpdateInterval=5)
    fluid = cloudEngine(**settings)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.run(steps, True)
    return fluid


def test_a_region_moved_in_native_steps_gives_the_forces_of_the_python_steps(O):
    """The native steps move a region of constant velocity as the full step does: the same offset
    (O.time times the velocity), hence the same forces, as a callable giving that offset."""
    forces = []
    for motion in [(0.0, 0.0, 0.4), lambda t: (0.0 * t, 0.0 * t, t * 0.4)]:
        O.reset()
        ids = randomCloud(O, 60, BOX)
        fluid = cloudEngine(regionMotion=motion, fieldUpdateInterval=3)
        O.engines = standardEngines(fluid)
        O.dt = 1e-4
        O.run(40, True)
        forces.append([tuple(fluid.fluidForce(i)) for i in ids] + [tuple(fluid.gridOrigin)])
    assert forces[0] == forces[1] and forces[0][-1][2] > 0


def test_every_reason_is_a_key_and_native_comes_first():
    names = list(sf.stepReasonNames())
    assert names[:2] == ['native', 'first'] and len(names) == len(set(names)) == 21
    assert {'settings', 'engines', 'gravity', 'periodicCell', 'fieldUpdate', 'report'} <= set(names)


@pytest.mark.parametrize('settings, expected', [
    ({}, {'first': 1, 'native': 249}),
    # the native steps read gravity themselves (test_gravity_read.py)
    ({'buoyancy': 'hydrostatic'}, {'first': 1, 'native': 249}),
    ({'dragIntegration': 'implicit'}, {'first': 1, 'native': 249}),
    # a constant velocity moves the region in the native steps; a callable is called in Python
    ({'regionMotion': (0.0, 0.0, 0.01)}, {'first': 1, 'native': 249}),
    ({'regionMotion': lambda t: (0.0, 0.0, 0.01 * t)}, {'first': 1, 'regionMotion': 249}),
    ({'bridge': 'python'}, {'first': 1, 'pythonBridge': 249}),
])
def test_the_steps_of_a_box_region_run_natively_unless_the_scene_needs_python(O, settings, expected):
    assert nonZero(run(O, 250, **settings).stepReasons) == expected


def test_a_periodic_cell_is_read_again_every_100_steps(O):
    O.periodic = True
    O.cell.hSize = Matrix3(0.2, 0, 0, 0, 0.2, 0, 0, 0, 0.4)
    fluid = run(O, 250, region='cell')
    assert nonZero(fluid.stepReasons) == {'first': 1, 'periodicCell': 2, 'native': 247}


def test_before_the_first_step_the_engine_says_how_it_will_step(O):
    fluid = cloudEngine()
    assert (fluid.stepMode, fluid.bridgeInUse, fluid.stateRead) == ('native', 'native', 'function')
    assert cloudEngine(bridge='python').stateRead == 'python'


def test_a_predicate_region_tests_its_particles_in_python_at_every_step(O):
    predicate = pack.inCylinder((0.1, 0.1, 0.0), (0.1, 0.1, 0.4), 0.09)
    assert nonZero(run(O, 20, region=predicate).stepReasons) == {'first': 1, 'predicateRegion': 19}


def test_a_vtk_series_is_written_from_python(O, tmp_path):
    fluid = run(O, 10, vtkPeriod=5, vtkPrefix=str(tmp_path / 'f'))
    assert nonZero(fluid.stepReasons) == {'first': 1, 'vtkSeries': 9}


def test_a_source_mesh_is_read_natively_at_each_field_update(O):
    fluid = run(O, 20, withMesh=True)
    assert nonZero(fluid.stepReasons) == {'first': 1, 'native': 19} and fluid.meshRead == 'native'


def test_changes_the_native_step_cannot_follow_are_counted_once_each(O):
    fluid = run(O, 10)
    fluid.fluidDensity = 1200.0
    O.run(10, True)
    O.bodies.append(utils.sphere((0.1, 0.1, 0.2), 0.005))
    O.run(10, True)
    fluid.dead = True  # five steps without the engine: a gap in its iterations
    O.run(5, True)
    fluid.dead = False
    O.run(10, True)
    assert nonZero(fluid.stepReasons) == {'first': 1, 'settings': 1, 'bodyCount': 1, 'gap': 1, 'native': 36}


def test_the_share_of_steps_in_python_by_scene_kind_is_printed(O, capsys):
    """The figures the notes quote: the share of steps that entered Python in 1000 steps."""
    shares = {}
    for kind, settings in [('box', {}), ('gravity', {'buoyancy': 'hydrostatic'}), ('moving', {'regionMotion': (0, 0, 0.01)}),
                           ('mesh', {'withMesh': True}), ('callable motion', {'regionMotion': lambda t: (0, 0, 0.01 * t)})]:
        O.reset()
        reasons = run(O, 1000, **settings).stepReasons
        shares[kind] = 1 - reasons['native'] / sum(v for k, v in reasons.items() if k != 'report')
    with capsys.disabled():
        print('\nshare of steps in Python: ' + ', '.join(f'{k} {v:.3f}' for k, v in shares.items()))
    assert shares['box'] == shares['moving'] == shares['gravity'] == shares['mesh'] == pytest.approx(0.001)
    assert shares['callable motion'] == 1.0
