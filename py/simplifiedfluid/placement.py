"""Where the engine stands in O.engines. Its forces go into YADE's force container, and only a
NewtonIntegrator later in the same step turns them into motion: one that stands after the last
NewtonIntegrator, or with a ForceResetter between it and the next one, has its forces cleared
before any integrator reads them, and the particles move as if there were no fluid.
"""
from yade import wrapper

__all__ = ['placementError', 'NO_INTEGRATOR']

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
                f"forces are added after the integration and cleared by the next ForceResetter, so the particles get no "
                f"drag. Put it after the ForceResetter and before the NewtonIntegrator, as in O.engines = [ForceResetter(), "
                "..., engine, NewtonIntegrator(...)]")
    resetters = [k for k in range(position + 1, later[0]) if _live(engines[k], wrapper.ForceResetter)]
    if resetters:
        return (f"{name} stands at O.engines[{position}], and the ForceResetter at O.engines[{resetters[0]}] clears its "
                f"forces before the NewtonIntegrator at O.engines[{later[0]}] reads them, so the particles get no drag. "
                "Put it after the ForceResetter and before the NewtonIntegrator")
    return None
