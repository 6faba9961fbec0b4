# Run by test_engine_api with PETSC_OPTIONS set (PETSc reads it once per process): the pressure model
# with pressureSolver='GMG' on a grid whose hierarchy has 3 levels, then with 'IC'.
import random

from yade import O, utils
from yade.wrapper import ForceResetter, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine

rng = random.Random(1)
for _ in range(300):
    O.bodies.append(utils.sphere((rng.uniform(0, 0.03), rng.uniform(0, 0.03), rng.uniform(0, 0.03)), 0.0005))
fluid = SimplifiedFluidEngine(region=((0, 0, 0), (0.03, 0.03, 0.03)), fluidDensity=1000, fluidViscosity=1e-6, flowModel='pressure',
                              pressureSolver='GMG', inflowVelocity=0.01, cellSizeRelative=1.5)
O.engines = [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -9.81))]
O.dt = 1e-5
try:
    O.run(2, True)
    print('RESULT ran', fluid.solveReport['solver'], fluid.solveReport['preconditioner'])
except Exception as refusal:
    print('RESULT refused', type(refusal).__name__ + ':', refusal)
fluid.pressureSolver = 'IC'
O.run(2, True)
print('RESULT then', fluid.solveReport['solver'], fluid.solveReport['converged'])
# Then GAMG, on the KSP a refused or failed setup left: it starts from nothing (a PCMG left without its
# levels would stop the process, or solve in GAMG's name).
fluid.pressureSolver = 'GAMG'
try:
    O.run(2, True)
    print('RESULT gamg', fluid.solveReport['solver'], fluid.solveReport['preconditioner'])
except Exception as refusal:
    print('RESULT gamg refused', type(refusal).__name__)
