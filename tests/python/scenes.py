"""Small scenes shared by the tests."""
import random
import warnings

import numpy as np

from yade import utils, wrapper

import simplifiedfluid as sf


def standardEngines(fluid, gravity=(0, 0, -9.81), integrate=True):
    """Without integrate, bodies keep the state the engine saw, so its forces can be recomputed."""
    engines = [wrapper.ForceResetter(), fluid]
    return engines + [wrapper.NewtonIntegrator(gravity=gravity, damping=0)] if integrate else engines


def forcesOf(O, ids):
    """The forces in YADE's container on bodies ids, synced, as an (n, 3) array."""
    return np.array([O.forces.f(i, True) for i in ids])


def stillEngines(*engines):
    """Engines for bodies that do not move: nothing integrates, and a last PyRunner syncs YADE's force
    container as NewtonIntegrator would (unsynced, ForceResetter leaves the forces of earlier steps
    in it)."""
    sync = wrapper.PyRunner(command='import yade.wrapper; yade.wrapper.Omega().forces.f(0, True)', iterPeriod=1, initRun=True)
    return [wrapper.ForceResetter(), *engines, sync]


def randomCloud(O, n, box, radius=(0.004, 0.006), speed=0.05, seed=1, density=2500, groupMask=1):
    """n spheres with uniform random centres in box and random velocities; returns their ids."""
    rng = random.Random(seed)
    mat = O.materials.append(wrapper.FrictMat(density=density))
    (x0, y0, z0), (x1, y1, z1) = box
    ids = []
    for _ in range(n):
        centre = (rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(z0, z1))
        b = utils.sphere(centre, rng.uniform(*radius), material=mat)
        b.groupMask = groupMask
        b.state.vel = tuple(rng.uniform(-speed, speed) for _ in range(3))
        ids.append(O.bodies.append(b))
    return ids


def cloudEngine(**kw):
    settings = dict(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000.0, fluidViscosity=1e-6, cellSizeRelative=2)
    settings.update(kw)
    return sf.SimplifiedFluidEngine(**settings)


def warningsSaid(action, containing):
    """The texts of the warnings that action() gave which contain `containing`, each as often as given."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        action()
    return [str(w.message) for w in caught if containing in str(w.message)]
