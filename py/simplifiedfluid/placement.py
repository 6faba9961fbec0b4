"""Where the engine stands in O.engines. Its forces go into YADE's force container, and only a
NewtonIntegrator later in the same step turns them into motion: one that stands after the last
NewtonIntegrator adds them after the integration, and one with a ForceResetter between it and the
next integrator has them cleared before any integrator reads them: either way the particles move
as if there were no fluid.
"""
from typing import Dict, Optional

from yade import wrapper

__all__ = ['placementError', 'misplacedEngine', 'NO_INTEGRATOR']

NO_INTEGRATOR = ("O.engines has no NewtonIntegrator that is not dead: the drag goes into O.forces, but no integrator moves the "
                 "particles by it, and dragIntegration='implicit' takes g = 0 as the particles' other acceleration")


def _live(entry, kind):
    return isinstance(entry, kind) and not entry.dead


def placementError(engines, position, name):
    """The error text when the engine at O.engines[position] cannot reach a NewtonIntegrator in the
    same step; NO_INTEGRATOR when there is none at all; None when it stands well."""
    integrators = [k for k, e in enumerate(engines) if _live(e, wrapper.NewtonIntegrator)]
    if not integrators:
        return NO_INTEGRATOR
    later = [k for k in integrators if k > position]
    if not later:
        return (f"{name} stands at O.engines[{position}], after the NewtonIntegrator at O.engines[{integrators[-1]}]: its "
                f"forces are added after the integration, so no NewtonIntegrator moves the particles by them and they get "
                f"no drag. Put it after the ForceResetter and before the NewtonIntegrator, as in O.engines = [ForceResetter(), "
                "..., engine, NewtonIntegrator(...)]")
    resetters = [k for k in range(position + 1, later[0]) if _live(engines[k], wrapper.ForceResetter)]
    if resetters:
        return (f"{name} stands at O.engines[{position}], and the ForceResetter at O.engines[{resetters[0]}] clears its "
                f"forces before the NewtonIntegrator at O.engines[{later[0]}] reads them, so the particles get no drag. "
                "Put it after the ForceResetter and before the NewtonIntegrator")
    return None


def _nested(entry):
    """The engines a ParallelEngine runs (its slaves, flattened); none for any other engine."""
    found = []
    for slave in getattr(entry, 'slaves', []) if isinstance(entry, wrapper.ParallelEngine) else []:
        for engine in slave if isinstance(slave, list) else [slave]:
            found += [engine] + _nested(engine)
    return found


def misplacedEngine(engines, stepperOf) -> Optional[str]:
    """Why an engine of this package in the list `engines` would add forces that no NewtonIntegrator
    reads in the step (placement.py), or add them twice, or None. A list without a live integrator
    is left to the step, which warns of it once. stepperOf: an entry's Stepper, None for another engine."""
    engines = list(engines)
    seen: Dict[object, int] = {}  # a Stepper -> where it stands
    for position, entry in enumerate(engines):
        nested = next((e for e in _nested(entry) if stepperOf(e) is not None), None)
        if nested is not None:
            return (f"{stepperOf(nested).name()} stands in the ParallelEngine at O.engines[{position}], which runs it beside "
                    "other engines, where its step cannot run; put it in O.engines itself (its loops use the OpenMP threads)")
        stepper = stepperOf(entry)
        if stepper is None:
            continue
        if stepper in seen:
            return (f"{stepper.name()} stands twice in O.engines, at [{seen[stepper]}] and [{position}], so it would add its "
                    "forces twice in each step; list it once")
        seen[stepper] = position
        problem = placementError(engines, position, stepper.name())
        if problem is not None and problem is not NO_INTEGRATOR:
            return problem
    return None
