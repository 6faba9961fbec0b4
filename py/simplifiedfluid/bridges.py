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
    name = 'native'

    def __init__(self):
        self._impl = _simplifiedfluid.YadeNativeBridge(wrapper.__file__, libyadePath())
        self._subdomain = wrapper.Subdomain()  # only its exported member function is used
        # The step of a steady group (None when the scene or its body count changed), called
        # without a Python frame of its own: inside the DEM step the interpreter's data is out of
        # cache, so every Python call there is slow.
        self.steadyStep = self._impl.steadyStep

    def _bind(self, O):
        if not self._impl.boundToCurrentScene():  # a new scene (O.reset, O.load): fetch its handles again
            self._impl.bind(O.bodies, O.forces, self._subdomain, O._sceneObj)

    def gather(self, model, O):
        """Reads the group's state; returns the number of bodies that are gone."""
        self._bind(O)
        return self._impl.gather(model)

    def apply(self, model, O):
        self._impl.apply(model)

    def step(self, model, updateField, timeStep, O):
        """The whole native step: gather and locate, the field when due, the forces and force_add."""
        self._bind(O)
        return self._impl.step(model, updateField, timeStep)

    def floorStep(self, model, O):
        self._bind(O)
        self._impl.floorStep(model)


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
