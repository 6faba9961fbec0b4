"""Gravity as the native steps read it (gravityRead, pkg/python/host/GravityWatch.hpp): a change of
NewtonIntegrator's gravity, of its dead flag or of the integrators in O.engines sends the very next
step to Python, which applies it, so that the forces from then on are those of a run that had that
gravity all along. The bodies' degrees of freedom are blocked, so that gravity does not move them and
two runs with other gravities see the same states."""
import warnings

import numpy as np
import pytest
from yade import wrapper

import simplifiedfluid.scene as sceneModule
import simplifiedfluid.stepper as stepperModule

from scenes import cloudEngine, randomCloud

BOX = ((0.02, 0.02, 0.05), (0.18, 0.18, 0.35))
G1, G2 = (0.0, 0.0, -9.81), (0.3, -0.2, -4.5)
READERS = [{'buoyancy': 'hydrostatic'}, {'buoyancy': 'pressureGradient'}, {'dragIntegration': 'implicit', 'buoyancy': 'hydrostatic'},
           {'dragIntegration': 'implicit'}]


def nonZero(reasons):
    return {k: v for k, v in reasons.items() if v}


def scene(O, gravity, settings, extra=()):
    """A cloud whose bodies move at constant velocities, the engine and a NewtonIntegrator labelled newton."""
    ids = randomCloud(O, 60, BOX)
    for i in ids:
        O.bodies[i].state.blockedDOFs = 'xyzXYZ'
    fluid = cloudEngine(**settings)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=gravity, damping=0, label='newton'), *extra]
    O.dt = 1e-5
    return ids, fluid


def forces(fluid, ids):
    return np.array([tuple(fluid.fluidForce(i)) for i in ids])


def reference(O, gravity, settings, steps):
    """The forces after `steps` steps of a run that had `gravity` from the start."""
    O.reset()
    ids, fluid = scene(O, gravity, settings)
    O.run(steps, True)
    result = forces(fluid, ids)
    O.reset()
    return result


def close(a, b):
    return np.allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(b).max())


def nextStepHas(O, settings, change, gravity, setUp=lambda O: None, reason='gravity'):
    """Ten steps under G1, change(O), one more step: that step's forces are those of a run that had
    `gravity` from the start, and it is the one step after the first that entered Python, for
    `reason` ('engines' where the change set O.engines or a dead flag from Python). Returns the
    engine and the bodies' ids."""
    after = reference(O, gravity, settings, 11)
    ids, fluid = scene(O, G1, settings)
    setUp(O)
    O.run(10, True)
    change(O)
    O.run(1, True)
    assert close(forces(fluid, ids), after)
    assert nonZero(fluid.stepReasons) == {'first': 1, reason: 1, 'native': 9}
    return fluid, ids


@pytest.mark.parametrize('settings', READERS)
def test_gravity_changed_between_runs_takes_effect_at_the_next_step(O, settings):
    unchanged = reference(O, G1, settings, 11)
    fluid, ids = nextStepHas(O, settings, lambda O: setattr(O.engines[2], 'gravity', G2), G2)
    assert not close(forces(fluid, ids), unchanged) and fluid.gravityRead == 'native'


def test_gravity_changed_by_a_pyrunner_during_a_run_takes_effect_at_the_next_step(O):
    settings = {'buoyancy': 'hydrostatic'}
    before, after = reference(O, G1, settings, 11), reference(O, G2, settings, 12)
    change = wrapper.PyRunner(command=f'if O.iter == 10: newton.gravity = {G2}', iterPeriod=1)
    ids, fluid = scene(O, G1, settings, extra=[change])
    O.run(11, True)  # the PyRunner changes gravity at iteration 10, after the engine's step
    assert close(forces(fluid, ids), before) and tuple(O.engines[2].gravity) == G2
    O.run(1, True)
    assert close(forces(fluid, ids), after)
    assert nonZero(fluid.stepReasons) == {'first': 1, 'gravity': 1, 'native': 10}


def test_an_integrator_replaced_in_o_engines_gives_its_gravity_at_the_next_step(O):
    def replace(O):
        O.engines = O.engines[:2] + [wrapper.NewtonIntegrator(gravity=G2, damping=0)]
    nextStepHas(O, {'buoyancy': 'hydrostatic'}, replace, G2, reason='engines')


def test_a_dead_integrator_before_the_live_one_coming_alive_gives_its_gravity(O):
    def insertDead(O):
        O.engines = O.engines[:2] + [wrapper.NewtonIntegrator(gravity=G2, damping=0, dead=True)] + O.engines[2:]

    def swap(O):
        O.engines[2].dead = False  # the first live integrator is now this one
        O.engines[3].dead = True
    nextStepHas(O, {'buoyancy': 'hydrostatic'}, swap, G2, setUp=insertDead, reason='engines')


def test_gravity_changed_between_the_full_steps_read_and_its_end_reaches_the_next_step(O, monkeypatch):
    """As another thread may: the native steps compare with what the model was configured with, not
    with what the scene holds when the full step ends."""
    read = sceneModule.Scene.setBuoyancy

    def readThenChange(scene, O):
        read(scene, O)
        if O.iter == 0:
            O.engines[2].gravity = G2
    monkeypatch.setattr(sceneModule.Scene, 'setBuoyancy', readThenChange)
    settings = {'buoyancy': 'hydrostatic'}
    fluid, ids = nextStepHas(O, settings, lambda O: None, G2)
    assert fluid.stepReasons['gravity'] == 1


def test_a_dead_integrator_leaves_buoyancy_without_gravity_an_error_at_the_next_step(O):
    ids, fluid = scene(O, G1, {'buoyancy': 'hydrostatic'})
    O.run(10, True)
    O.engines[2].dead = True
    with pytest.raises(RuntimeError, match=r"buoyancy: 'hydrostatic' needs the gravity of a NewtonIntegrator.*none is there alive"):
        O.run(1, True)
    assert fluid.stepReasons['engines'] == 1


@pytest.mark.parametrize('remove', ['dead', 'erased'])
def test_implicit_drag_without_a_live_integrator_warns_and_takes_no_gravity_at_the_next_step(O, remove):
    def without(O):
        if remove == 'dead':
            O.engines[2].dead = True
        else:
            O.engines = O.engines[:2]
    settings = {'dragIntegration': 'implicit', 'verbosity': 1}
    unchanged = reference(O, G1, settings, 11)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        fluid, ids = nextStepHas(O, settings, without, (0.0, 0.0, 0.0), reason='engines')
    said = [str(w.message) for w in caught if 'no NewtonIntegrator' in str(w.message)]
    assert len(said) == 1 and "takes g = 0" in said[0] and not close(forces(fluid, ids), unchanged)


def test_gravity_read_says_how_gravity_is_followed(O):
    ids, fluid = scene(O, G1, {'buoyancy': 'hydrostatic'})
    O.run(2, True)
    assert fluid.gravityRead == 'native'
    O.reset()
    ids, fluid = scene(O, G1, {})
    O.run(2, True)
    assert fluid.gravityRead == 'none'
    O.reset()
    ids, fluid = scene(O, G1, {'buoyancy': 'hydrostatic', 'bridge': 'python'})
    O.run(2, True)
    assert fluid.gravityRead == 'python'


def test_without_the_native_read_gravity_is_read_again_every_100_steps_and_said_once(O, monkeypatch):
    """Where the layout cannot be learned, the full step reads gravity again as before, and a warning
    says why once."""
    monkeypatch.setattr(stepperModule.NativeStepper, 'watchGravity', lambda self, *args: 'refused by the test')
    ids, fluid = scene(O, G1, {'buoyancy': 'hydrostatic', 'verbosity': 1})
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(250, True)
    said = [str(w.message) for w in caught if 'cannot read' in str(w.message)]
    assert len(said) == 1 and 'refused by the test' in said[0] and "gravityRead = 'python'" in said[0]
    assert fluid.gravityRead == 'python' and nonZero(fluid.stepReasons) == {'first': 1, 'gravity': 2, 'native': 247}
