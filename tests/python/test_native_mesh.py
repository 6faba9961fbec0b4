"""The source mesh as the native field updates build it (meshRead, pkg/python/host/NativeMesh.hpp):
the same mesh, hence the same forces and mesh fields to round-off, as the Python path builds on
either bridge; a facet whose vertices, shape or existence changed sends its field update to Python."""
import numpy as np
import pytest
from yade import geom, wrapper

import simplifiedfluid.stepper as stepperModule

from scenes import cloudEngine, randomCloud

BOX = ((0.02, 0.02, 0.05), (0.18, 0.18, 0.35))
STEPS, INTERVAL = 23, 4


def nonZero(reasons):
    return {k: v for k, v in reasons.items() if v}


def run(O, bridge='native', change=None, **settings):
    """A cloud around a facet box that moves and turns: after each step the forces on the spheres and
    the mesh fields. change(O, facets) runs after step 9."""
    O.reset()
    ids = randomCloud(O, 150, BOX, seed=3)
    facets = O.bodies.append(geom.facetBox((0.1, 0.1, 0.2), (0.03, 0.04, 0.05), wallMask=63))
    for i in facets:
        s = O.bodies[i].state
        s.vel, s.angVel = (0.01, -0.02, 0.05), (0.5, -1.0, 2.0)
    fluid = cloudEngine(bridge=bridge, sourceMesh=facets, fieldUpdateInterval=INTERVAL, **settings)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
    O.dt = 1e-4
    history = []
    for k in range(STEPS):
        O.step()
        if k == 9 and change:
            change(O, facets)
        history.append(np.concatenate([np.array([tuple(fluid.fluidForce(i)) for i in ids]).ravel(),
                                       fluid.meshFraction.ravel(), fluid.meshVelocity.ravel()]))
    return np.array(history), fluid


def sameToRoundOff(a, b):
    scale = np.abs(b).max(axis=1, keepdims=True)
    return np.all(np.abs(a - b) <= 1e-12 * scale)


def test_native_field_updates_give_the_meshes_and_forces_of_the_python_path(O, monkeypatch):
    native, nf = run(O)
    python, pf = run(O, bridge='python')
    assert (nf.meshRead, pf.meshRead) == ('native', 'python')
    assert nonZero(nf.stepReasons) == {'first': 1, 'native': STEPS - 1}
    assert sameToRoundOff(native, python) and np.abs(python[:, :450]).max() > 0
    monkeypatch.setattr(stepperModule.NativeStepper, 'handMesh', lambda self, *args: 'refused by the test')
    inPython, f = run(O, verbosity=0)
    assert f.meshRead == 'python' and nonZero(f.stepReasons)['fieldUpdate'] == (STEPS - 1) // INTERVAL
    assert sameToRoundOff(native, inPython)


def moveVertex(O, facets):
    shape = O.bodies[facets[0]].shape
    v = list(shape.vertices)
    shape.vertices = [v[0] * 1.5, v[1], v[2]]


def eraseFacet(O, facets):
    O.bodies.erase(facets[3])


def replaceShape(O, facets):
    old = O.bodies[facets[5]].shape
    O.bodies[facets[5]].shape = wrapper.Facet(vertices=[v * 0.5 for v in old.vertices])


@pytest.mark.parametrize('change', [moveVertex, eraseFacet, replaceShape])
def test_a_changed_facet_sends_its_field_update_to_python_and_the_mesh_follows(O, change):
    native, nf = run(O, change=change)
    python, pf = run(O, bridge='python', change=change)
    assert nonZero(nf.stepReasons) == {'first': 1, 'fieldUpdate': 1, 'native': STEPS - 2} and nf.meshRead == 'native'
    assert sameToRoundOff(native, python)
    unchanged, _ = run(O)
    assert not sameToRoundOff(native, unchanged)  # the change reached the forces or the mesh fields
