# SimplifiedFluidEngine: a scene saved with its engine and loaded again continues bit for bit:
# positions, velocities and drag after the load equal those of the uninterrupted run. A check in
# YADE's format (yade --check): it raises on failure and is quiet when it passes.
import random

from yade import utils, wrapper

import simplifiedfluid as sf

try:
    CheckError = YadeCheckError  # defined by YADE's check runner
except NameError:
    CheckError = RuntimeError

O.reset()
rng = random.Random(11)
mat = O.materials.append(wrapper.FrictMat(density=2500))
ids = [O.bodies.append(utils.sphere((rng.uniform(0.01, 0.09), rng.uniform(0.01, 0.09), rng.uniform(0.02, 0.19)), 0.003, material=mat))
       for _ in range(300)]
O.engines = [wrapper.ForceResetter(), wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb()]),
             wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom()], [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()],
                                     [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
             sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.1, 0.1, 0.2)), dragLaw='DiFelice', fluidDensity=1000, fluidViscosity=1e-6,
                                      buoyancy='pressureGradient', fieldUpdateInterval=5, dragIntegration='implicit', label='water'),
             wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
O.dt = 1e-4


def state():
    return [(tuple(O.bodies[i].state.pos), tuple(O.bodies[i].state.vel), tuple(sf.engineOf(O.engines[3]).fluidForce(i))) for i in ids]


O.run(50, True)
O.saveTmp('simplifiedFluidCheck')
O.run(50, True)
uninterrupted = state()
O.loadTmp('simplifiedFluidCheck')
O.run(50, True)
after = state()
if after != uninterrupted or not any(f != (0, 0, 0) for _, _, f in after):
    raise CheckError("the run continued from the saved scene differs from the uninterrupted run")
