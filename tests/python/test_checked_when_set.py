"""What the scene decides is refused where it is set, never at a later step: the engine's place in
O.engines, whenever O.engines is set (also after native steps, which do not read O.engines), and the
settings whose checks need the scene (a thin region, region='cell' in a scene that is not
periodic, a grid over the cell limit, a sourceMesh that selects no facet, ids that name no
sphere). A refused change leaves the engine and its run as they were."""
import numpy as np
import pytest

from yade import utils, wrapper

import simplifiedfluid as sf

from scenes import cloudEngine, randomCloud, standardEngines, warningsSaid

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


def stepped(O, fluid, n=20):
    randomCloud(O, 30, BOX)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.run(n, True)


@pytest.mark.parametrize('bridge', ['native', 'python'])
def test_moving_the_engine_after_the_integrator_mid_run_is_refused_at_the_assignment(O, bridge):
    fluid = cloudEngine(bridge=bridge, label='water')
    stepped(O, fluid)
    assert fluid.stepReasons['native'] == (19 if bridge == 'native' else 0)
    resetter, engine, newton = O.engines
    with pytest.raises(sf.SimplifiedFluidError, match=r"^SimplifiedFluidEngine 'water' stands at O.engines\[2\], after the "
                                                      r"NewtonIntegrator at O.engines\[1\]: its forces are added after the "
                                                      r"integration"):
        O.engines = [resetter, newton, engine]
    assert [type(e).__name__ for e in O.engines] == ['ForceResetter', 'SimplifiedFluidEngine', 'NewtonIntegrator']
    with pytest.raises(sf.SimplifiedFluidError, match=r"and the ForceResetter at O.engines\[1\] clears its forces"):
        O.engines = [engine, resetter, newton]
    O.run(5, True)  # the run goes on with the engine where it was, its drag on every sphere
    assert O.iter == 25 and all(np.linalg.norm(fluid.fluidForce(int(i))) > 0 for i in fluid.groupIds)


def test_setting_o_engines_sends_the_next_step_through_python_once(O):
    fluid = cloudEngine()
    stepped(O, fluid)
    before = dict(fluid.stepReasons)
    O.engines = list(O.engines)  # the same engines, set again: checked, and read again by the next step
    O.run(10, True)
    after = fluid.stepReasons
    assert after['engines'] - before['engines'] == 1 and after['native'] - before['native'] == 9


def test_gravity_of_a_new_integrator_is_taken_at_the_next_step(O):
    """A NewtonIntegrator put in with another gravity: the buoyancy follows it at the next step."""
    fluid = cloudEngine(buoyancy='hydrostatic')
    randomCloud(O, 10, BOX, speed=0.0)
    O.engines = standardEngines(fluid, integrate=True)
    O.dt = 1e-5
    O.run(3, True)
    volumes = np.array([4 / 3 * np.pi * O.bodies[int(i)].shape.radius ** 3 for i in fluid.groupIds])
    up = np.array([fluid.fluidForce(int(i))[2] - fluid.dragForce(int(i))[2] for i in fluid.groupIds])
    np.testing.assert_allclose(up, 1000.0 * 9.81 * volumes, rtol=1e-12)
    resetter, engine, _ = O.engines
    O.engines = [resetter, engine, wrapper.NewtonIntegrator(gravity=(0, 0, -2.0), damping=0)]
    O.step()
    up = np.array([fluid.fluidForce(int(i))[2] - fluid.dragForce(int(i))[2] for i in fluid.groupIds])
    np.testing.assert_allclose(up, 1000.0 * 2.0 * volumes, rtol=1e-12)


def scene(O, radius=0.01, n=4):
    for k in range(n):
        O.bodies.append(utils.sphere((0.05, 0.05, 0.05 + 0.03 * k), radius))
    O.dt = 1e-5


REFUSED = [
    (dict(region=((0, 0, 0), (0.1, 0.005, 0.5))), r"^region: 0.005 m along y is less than the largest particle diameter, 0.02 m"),
    (dict(region='cell'), r"^region: 'cell' is the whole periodic cell, and the scene is not periodic"),
    (dict(region=((0, 0, 0), (1, 1, 1)), cellSizeRelative=1.0), r"cells"),
    (dict(sourceMesh=2), r"^sourceMesh: 2 selects no facet in the scene"),
    (dict(ids=[0, 1, 2, 999]), r"^ids: 999 name no sphere in O.bodies \(4 bodies\), so they would get no drag"),
]


@pytest.mark.parametrize('change, message', REFUSED, ids=['thin region', 'cell', 'cell limit', 'no facet', 'missing id'])
def test_a_setting_the_scene_refuses_is_refused_when_set_and_the_engine_goes_on(O, change, message):
    scene(O, radius=0.01 if 'cellSizeRelative' not in change else 0.0005)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.5)), fluidDensity=1000.0, fluidViscosity=1e-6)
    O.engines = standardEngines(fluid)
    O.run(3, True)
    force = np.array(fluid.fluidForce(0))
    with pytest.raises(ValueError, match=message):
        fluid.set(**change)
    with pytest.raises(ValueError, match=message):  # the constructor's keywords, as well
        sf.SimplifiedFluidEngine(**{'region': ((0, 0, 0), (0.1, 0.1, 0.5)), **change})
    assert (fluid.region.lower, fluid.region.upper) == ((0, 0, 0), (0.1, 0.1, 0.5)) and fluid.ids is None and fluid.sourceMesh is None
    O.run(1, True)
    assert fluid.stepReasons['native'] == 3 and np.linalg.norm(fluid.fluidForce(0)) > 0.5 * np.linalg.norm(force)


def test_in_an_empty_scene_the_first_step_makes_the_check(O):
    """The fluid set up before the particles: nothing to check the region against until the first step."""
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.005, 0.5)), fluidDensity=1000.0, fluidViscosity=1e-6)
    scene(O)
    O.engines = standardEngines(fluid)
    with pytest.raises(RuntimeError, match=r"^ValueError: region: 0.005 m along y is less than the largest particle diameter"):
        O.step()


def test_ids_given_before_their_bodies_exist_are_warned_of_at_the_step(O):
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.5)), fluidDensity=1000.0, fluidViscosity=1e-6,
                                     ids=[0, 1, 7], verbosity=1)
    scene(O)
    O.engines = standardEngines(fluid)
    said = warningsSaid(lambda: O.run(2, True), 'name no sphere')
    assert said == ["SimplifiedFluidEngine: ids 7 name no sphere in O.bodies (erased, never added, or another shape), so they "
                    "get no drag"]
    assert list(fluid.groupIds) == [0, 1]


def test_only_a_change_of_what_the_scene_checks_read_is_tried_against_it(O):
    """A thin region set in an empty scene waits for the first step; a later change of fluidDensity,
    which no scene check reads, is not refused for it, and a change of the region is."""
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.005, 0.5)), fluidDensity=1000.0, fluidViscosity=1e-6)
    scene(O)
    fluid.fluidDensity = 998.0
    assert fluid.fluidDensity == 998.0
    with pytest.raises(ValueError, match='less than the largest particle diameter'):
        fluid.region = ((0, 0, 0), (0.1, 0.015, 0.5))


def test_switching_an_integrator_or_a_resetter_on_or_off_is_checked_like_o_engines(O):
    """engine.dead moves what the forces reach as O.engines does: refused at that line, and undone."""
    fluid = cloudEngine(label='water')
    randomCloud(O, 30, BOX)
    spare = wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0, dead=True)
    resetter = wrapper.ForceResetter(dead=True)
    newton = wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)
    O.engines = [wrapper.ForceResetter(), spare, fluid, resetter, newton]
    O.dt = 1e-5
    O.run(10, True)
    spare.dead = False  # a live integrator before the engine as well: the one after still reads its forces
    with pytest.raises(sf.SimplifiedFluidError, match=r"^NewtonIntegrator.dead = True is refused: SimplifiedFluidEngine 'water' "
                                                      r"stands at O.engines\[2\], after the NewtonIntegrator at O.engines\[1\]"):
        newton.dead = True
    assert not newton.dead
    with pytest.raises(sf.SimplifiedFluidError, match=r"^ForceResetter.dead = False is refused: .* the ForceResetter at "
                                                      r"O.engines\[3\] clears its forces"):
        resetter.dead = False
    assert resetter.dead
    spare.dead = True
    O.run(5, True)
    assert O.iter == 15 and fluid.stepReasons['engines'] == 1  # the changes taken before a step send it through Python once


def test_an_engine_listed_twice_or_in_a_parallel_engine_is_refused(O):
    fluid = cloudEngine(label='water')
    randomCloud(O, 10, BOX)
    with pytest.raises(sf.SimplifiedFluidError, match=r"^SimplifiedFluidEngine 'water' stands twice in O.engines, at \[1\] and \[2\]"):
        O.engines = [wrapper.ForceResetter(), fluid, fluid, wrapper.NewtonIntegrator()]
    with pytest.raises(sf.SimplifiedFluidError, match=r"^SimplifiedFluidEngine 'water' stands in the ParallelEngine at O.engines\[1\]"):
        O.engines = [wrapper.ForceResetter(), wrapper.ParallelEngine([[wrapper.PyRunner(command='pass'), fluid]]), wrapper.NewtonIntegrator()]
    assert len(O.engines) == 0


def test_a_mask_that_selects_no_sphere_is_warned_of(O):
    randomCloud(O, 10, BOX, groupMask=1)
    fluid = cloudEngine(mask=2, verbosity=1)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    said = warningsSaid(lambda: O.run(3, True), 'selects none of the spheres')
    assert said == ["SimplifiedFluidEngine: mask=2 selects none of the spheres in O.bodies, so none gets drag; give the ids or "
                    "the groupMask of the spheres to drag"]


def test_setting_a_value_the_engine_holds_already_changes_nothing(O):
    fluid = cloudEngine(direction='z')
    stepped(O, fluid)
    fluid.direction = 'z'
    fluid.set(fieldUpdateInterval=1, fluidDensity=1000.0)
    O.run(5, True)
    assert fluid.stepReasons['settings'] == 0 and fluid.stepReasons['native'] == 24
