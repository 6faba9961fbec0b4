# SimplifiedFluidEngine: mass balance of every grid level in a cloud of moving spheres, with inflow
# and a rising plate of facets: the fluid's, the particles' and the plate's fluxes through each
# level sum to the inflow, to round-off, at every step. A check in YADE's format (yade --check):
# it raises on failure and is quiet when it passes.
import random

import numpy as np
from yade import utils, wrapper

import simplifiedfluid as sf

try:
    CheckError = YadeCheckError  # defined by YADE's check runner
except NameError:
    CheckError = RuntimeError

O.reset()
rng = random.Random(7)
mat = O.materials.append(wrapper.FrictMat(density=2500))
for _ in range(2000):
    b = utils.sphere((rng.uniform(0.01, 0.19), rng.uniform(0.01, 0.19), rng.uniform(0.05, 0.39)), rng.uniform(0.003, 0.005), material=mat)
    b.state.vel = tuple(rng.uniform(-0.05, 0.05) for _ in range(3))
    O.bodies.append(b)
plate = [utils.facet(corners, wire=False, material=mat) for corners in
         (((0.05, 0.05, 0.02), (0.15, 0.05, 0.02), (0.15, 0.15, 0.02)), ((0.05, 0.05, 0.02), (0.15, 0.15, 0.02), (0.05, 0.15, 0.02)))]
plateIds = O.bodies.append(plate)
for i in plateIds:
    O.bodies[i].state.vel = (0, 0, 0.05)
    O.bodies[i].state.blockedDOFs = 'xyzXYZ'
fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000, fluidViscosity=1e-6, inflowVelocity=0.002,
                                 sourceMesh=plateIds, cellSizeRelative=3, volumeFractionMethod='overlap', verbosity=1)
O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
O.dt = 1e-4
for step in range(20):
    O.step()
    residual = np.abs(fluid.levelResiduals()).max()
    if not residual < 1e-12:
        raise CheckError(f"step {step}: a level's net flux differs from the inflow by {residual:.3g} of it")
if not (np.abs(fluid.fluidVelocity).max() > 0.002 and fluid.meshFraction.max() > 0):
    raise CheckError("the spheres and the plate moved no fluid: the balance was not exercised")
