"""The two paths between the engine and the running YADE. Each supplies only the two ends of the
step, reading the group's state and adding forces; the step itself is the core's (stepModel), so
both give the same drag. The native one calls YADE's exported functions and needs no Python per
particle; the Python one uses YADE's public Python API and says so when it is in use."""
import os

import numpy as np

from yade import wrapper
from yade.minieigenHP import Vector3

from . import _simplifiedfluid

__all__ = ['NativeBridge', 'PythonBridge', 'nativeMissingSymbols', 'libraryFolder']


def libraryFolder():
    """The folder of the libyade.so loaded in this process (empty if none)."""
    with open('/proc/self/maps') as maps:
        for line in maps:
            path = line.split()[-1]
            if path.endswith('/libyade.so'):
                return os.path.dirname(path)
    return ''


# Checked once at import: the exported YADE functions the native bridge calls.
nativeMissingSymbols = list(_simplifiedfluid.missingYadeSymbols(wrapper.__file__, libraryFolder()))


class NativeBridge:
    """Keeps no handle of any scene: each step works on the current one."""
    name = 'native'

    def __init__(self):
        self.impl = _simplifiedfluid.YadeNativeBridge(wrapper.__file__, libraryFolder(), wrapper.Omega())

    def step(self, model, updateField, timeStep, reducer=None, regionTest=None):
        return self.impl.step(model, updateField, timeStep, reducer, regionTest)

    def withdraw(self, model):
        """Takes back the forces of the model's last step (a step that fails after adding them)."""
        self.impl.withdraw(model)


class PythonBridge:
    name = 'python'

    def step(self, model, updateField, timeStep, reducer=None, regionTest=None):
        return _simplifiedfluid.stepWithPython(model, self, updateField, timeStep, reducer, regionTest)

    def withdraw(self, model):
        _simplifiedfluid.withdrawWithPython(model, self)

    @staticmethod
    def readState(ids, contactForces):
        """(present, state, contact forces or None) of the bodies ids: state rows are pos, vel, ori (x y z w)."""
        O = wrapper.Omega()
        bodies, container = O.bodies, O.forces
        count = len(bodies)
        n = len(ids)
        present = np.zeros(n, dtype=np.uint8)
        state = np.zeros((n, 10))
        forces = np.zeros((n, 3)) if contactForces else None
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
            if contactForces:
                f = container.f(i, False)  # the contact forces of this step, as the native bridge reads them
                other += (f[0], f[1], f[2])
        present[kept] = 1
        state[kept] = np.array(values, dtype=float).reshape(-1, 10)
        if contactForces:
            forces[kept] = np.array(other, dtype=float).reshape(-1, 3)
        return present, state, forces

    @staticmethod
    def addForces(ids, forces):
        container = wrapper.Omega().forces
        for i, f in zip(ids.tolist(), forces.tolist()):
            container.addF(i, Vector3(*f))
