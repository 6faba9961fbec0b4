"""The two paths between the engine and the running YADE. Both fill the same core arrays and add
the same forces, so they give identical drag; the native one skips Python per particle."""
import numpy as np

from yade import wrapper
from yade.minieigenHP import Vector3

from . import _simplifiedfluid

__all__ = ['NativeBridge', 'PythonBridge', 'nativeMissingSymbols', 'libyadePath']


def libyadePath():
    """Path of the libyade.so loaded in this process (empty if none)."""
    with open('/proc/self/maps') as maps:
        for line in maps:
            path = line.split()[-1]
            if path.endswith('/libyade.so'):
                return path
    return ''


def _checkSymbols():
    return list(_simplifiedfluid.missingYadeSymbols(wrapper.__file__, libyadePath()))


# Checked once at import: the exported YADE functions the native bridge calls.
nativeMissingSymbols = _checkSymbols()


class NativeBridge:
    """O.bodies and O.forces go with every call, never kept: held, they would keep a discarded scene
    (which holds the engine) alive."""
    name = 'native'

    def __init__(self):
        # The Subdomain is only for its exported member function.
        self._impl = _simplifiedfluid.YadeNativeBridge(wrapper.__file__, libyadePath(), wrapper.Subdomain())

    def gather(self, model, O):
        """Reads the group's state; returns the number of bodies that are gone."""
        return self._impl.gather(model, O.bodies, O.forces)

    def apply(self, model, O):
        self._impl.apply(model, O.forces)

    def step(self, model, updateField, timeStep, O):
        """The whole native step: gather and locate, the field when due, the forces and force_add."""
        return self._impl.step(model, updateField, timeStep, O.bodies, O.forces)

    def steadyStep(self, model, updateField, timeStep, bodyCount, O):
        """step for a steady group; None when the scene is not the last step's or its body count changed."""
        return self._impl.steadyStep(model, updateField, timeStep, bodyCount, O.bodies, O.forces)

    def floorStep(self, model, O):
        self._impl.floorStep(model, O.bodies, O.forces)


class PythonBridge:
    name = 'python'

    def gather(self, model, O):
        ids = model.ids()
        n = len(ids)
        pos, vel = np.zeros((n, 3)), np.zeros((n, 3))
        ori = np.zeros((n, 4))
        ori[:, 3] = 1.0
        present = np.zeros(n, dtype=np.uint8)
        implicit = model.implicitDrag()
        other = np.zeros((n, 3)) if implicit else None
        bodies, container = O.bodies, O.forces
        count = len(bodies)
        for k, i in enumerate(ids.tolist()):
            b = bodies[i] if 0 <= i < count else None
            if b is None:
                continue
            s = b.state
            pos[k], vel[k] = s.pos, s.vel
            q = s.ori
            ori[k] = (q[0], q[1], q[2], q[3])
            present[k] = 1
            if implicit:
                other[k] = container.f(i, False)  # the contact forces of this step, as the native bridge reads them
        model.setState(pos, vel, ori, present)
        if implicit:
            model.setOtherForces(other)
        return int(n - present.sum())

    def apply(self, model, O):
        forces, inside, ids = model.forces(), model.inRegion(), model.ids()
        container = O.forces
        for k in np.flatnonzero(inside).tolist():
            container.addF(int(ids[k]), Vector3(*forces[k]))

    def floorStep(self, model, O):
        self.gather(model, O)
        container, zero = O.forces, Vector3(0, 0, 0)
        for i in model.ids().tolist():
            container.addF(i, zero)
