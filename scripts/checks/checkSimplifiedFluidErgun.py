# SimplifiedFluidEngine: the pressure drop of water through a fixed bed of spheres against Ergun's
# equation, and the bed's momentum balance: the force on the spheres equals the pressure drop
# times the bed's cross-section, to round-off. A check in YADE's format (yade --check): it raises
# on failure and is quiet when it passes.
import numpy as np
from yade import utils, wrapper

import simplifiedfluid as sf

try:
    CheckError = YadeCheckError  # defined by YADE's check runner
except NameError:
    CheckError = RuntimeError

d, rhoF, nu, U = 2e-3, 1000.0, 1e-6, 0.01  # [m], [kg/m^3], [m^2/s], superficial velocity [m/s]
n = (10, 10, 30)  # fixed spheres along x, y, z on a cubic lattice of spacing d: voidage 1 - pi/6
O.reset()
mat = O.materials.append(wrapper.FrictMat(density=2500))
O.bodies.append([utils.sphere(((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), d / 2, material=mat, fixed=True)
                 for i in range(n[0]) for j in range(n[1]) for k in range(n[2])])
size = tuple(c * d for c in n)
fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), size), dragLaw='DiFelice', fluidDensity=rhoF, fluidViscosity=nu,
                                 inflowVelocity=U, buoyancy='pressureGradient', volumeFractionMethod='overlap',
                                 cellSizeRelative=5, verbosity=1)
O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0), damping=0)]
O.dt = 1e-5
O.run(2, True)

eps = 1 - fluid.volumeFraction.mean()
if abs(eps - (1 - np.pi / 6)) > 1e-12:
    raise CheckError(f"voidage {eps}, expected 1 - pi/6 (each cell holds whole lattice spheres)")
gradient = -np.asarray(fluid.pressureGradient)  # -dp/dz of each level [Pa/m]
# DiFelice sees the finer void fraction by default (fieldsInUse): next to the region's lower and
# upper faces its own-part rule is the open grid's (doc/model.md section 5), and those two levels'
# gradient is 0.34% below the others'.
if np.ptp(gradient[1:-1]) > 1e-12 * gradient.mean() or np.ptp(gradient) > 0.005 * gradient.mean():
    raise CheckError(f"the pressure gradient differs between the levels of a uniform bed: {gradient}")
mu = rhoF * nu
ergun = 150 * mu * (1 - eps) ** 2 * U / (eps ** 3 * d ** 2) + 1.75 * rhoF * (1 - eps) * U ** 2 / (eps ** 3 * d)
# DiFelice's drag law on this lattice gives 16% less than Ergun's correlation.
if abs(gradient.mean() / ergun - 1) > 0.2:
    raise CheckError(f"pressure gradient {gradient.mean():.6g} Pa/m, Ergun {ergun:.6g} Pa/m: more than 20% apart")
onSpheres = sum(O.forces.f(b.id)[2] for b in O.bodies)
pressureDrop = gradient.sum() * fluid.cellSize[2]
if abs(onSpheres - pressureDrop * size[0] * size[1]) > 1e-12 * onSpheres:
    raise CheckError(f"force on the bed {onSpheres} N, pressure drop x area {pressureDrop * size[0] * size[1]} N")
