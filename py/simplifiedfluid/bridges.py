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
        implicit = model.implicitDrag()
        bodies, container = O.bodies, O.forces
        count = len(bodies)
        # Python floats indexed out of each Vector3, into one flat list: numpy's conversion of a
        # Vector3 goes through the sequence protocol and took 4.5 us a body against 0.3.
        values, kept, other = [], [], []
        for k, i in enumerate(ids.tolist()):
            b = bodies[i] if 0 <= i < count else None
            if b is None:
                continue
            s = b.state
            x, v, q = s.pos, s.vel, s.ori
            values += (x[0], x[1], x[2], v[0], v[1], v[2], q[0], q[1], q[2], q[3])
            kept.append(k)
            if implicit:
                f = container.f(i, False)  # the contact forces of this step, as the native bridge reads them
                other += (f[0], f[1], f[2])
        state = np.array(values, dtype=float).reshape(-1, 10)
        pos, vel, ori = np.zeros((n, 3)), np.zeros((n, 3)), np.zeros((n, 4))
        ori[:, 3] = 1.0
        present = np.zeros(n, dtype=np.uint8)
        pos[kept], vel[kept], ori[kept], present[kept] = state[:, :3], state[:, 3:6], state[:, 6:], 1
        model.setState(pos, vel, ori, present)
        if implicit:
            forces = np.zeros((n, 3))
            forces[kept] = np.array(other, dtype=float).reshape(-1, 3)
            model.setOtherForces(forces)
        return n - len(kept)

    def apply(self, model, O):
        inside = np.flatnonzero(model.inRegion())
        container = O.forces
        for i, f in zip(model.ids()[inside].tolist(), model.forces()[inside].tolist()):
            container.addF(i, Vector3(*f))

    def floorStep(self, model, O):
        self.gather(model, O)
        container, zero = O.forces, Vector3(0, 0, 0)
        for i in model.ids().tolist():
            container.addF(i, zero)
