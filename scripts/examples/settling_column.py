# Hindered settling of a column of glass beads in water: the sedimentation front (the top of the
# suspension) sinks at the Richardson-Zaki speed u_t (1 - phi)^n.
# The beads start at rest on a cubic lattice at solid fraction phi, with clear water below and
# above; they do not touch, so no contact law is needed. DiFelice drag with the level pressure
# gradient ('pressureGradient' buoyancy) gives the hindrance.
# Run with:  yade -n -x scripts/examples/settling_column.py [--particles 3072] [--steps 600] [--phi 0.1]
# Prints "RESULT front <t> <height>" at five times, then the measured and predicted front speeds.
# There is no floor: run much longer and the column leaves through the bottom of the region.
import argparse
import math
import sys

import numpy as np
from yade import O, utils
from yade.wrapper import ForceResetter, FrictMat, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.analytic import richardsonZakiRowe, roweExponent, terminalSlip
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='settling_column.py')
parser.add_argument('--particles', type=int, default=3072, help='number of beads (rounded up to whole lattice layers)')
parser.add_argument('--steps', type=int, default=600)
parser.add_argument('--phi', type=float, default=0.1, help='initial solid fraction')
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g = 4e-4, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
spacing = d * (math.pi / (6 * args.phi)) ** (1 / 3)  # lattice spacing for solid fraction phi
perCell, cellsAcross = 4, 2                          # lattice sites along each axis of a cell; cells across
h = perCell * spacing                                # cell size
side = cellsAcross * perCell                         # sites along x and y
layers = -(-args.particles // side ** 2)             # lattice layers, rounded up...
layers = perCell * -(-layers // perCell)             # ...to whole cells
below, above = 2, 1                                  # clear-water cells under and over the column
height = (below + layers // perCell + above) * h

O.reset()
glass = O.materials.append(FrictMat(density=rhoP))
for i in range(side):
    for j in range(side):
        for k in range(layers):
            centre = ((i + 0.5) * spacing, (j + 0.5) * spacing, below * h + (k + 0.5) * spacing)
            O.bodies.append(utils.sphere(centre, d / 2, material=glass))

fluid = SimplifiedFluidEngine(region=((0, 0, 0), (side * spacing, side * spacing, height)), dragLaw='DiFelice',
                              fluidDensity=rhoF, fluidViscosity=nu, buoyancy='pressureGradient',
                              fieldUpdateInterval=5, cellSizeRelative=h / d * (1 - 1e-9),  # cells of exactly h
                              label='water')
O.engines = [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -g), damping=0)]
uT = terminalSlip('DiFelice', d, rhoP, rhoF, nu, g, buoyancy=True)
O.dt = uT / g / 10  # a tenth of the bead's response time


def frontHeight():
    """Top of the suspension: the bottom of the highest level above phi/2, plus the solid volume
    at and above it spread at the initial solid fraction."""
    level = fluid.volumeFraction.mean(axis=(0, 1))
    top = np.flatnonzero(level > args.phi / 2)[-1]
    return fluid.gridOrigin[2] + (top + level[top:].sum() / args.phi) * fluid.cellSize[2]


times, fronts = [], []
progress = Progress('settling_column', 10)
for step in range(args.steps):
    O.step()
    if step % fluid.fieldUpdateInterval == 0:  # the field was updated in this step
        times.append(O.time)
        fronts.append(frontHeight())
    if (step + 1) * 10 // args.steps > step * 10 // args.steps:
        progress.done(f'step {step + 1} of {args.steps}')
for k in np.linspace(0, len(times) - 1, 5).astype(int):
    print(f"RESULT front {times[k]:.4f} {fronts[k]:.6f}   (time [s], height [m])")

late = len(times) // 5  # skip the start, while the beads accelerate
speed = -np.polyfit(times[late:], fronts[late:], 1)[0]
Ret = uT * d / nu
predicted = richardsonZakiRowe(uT, d, args.phi, nu)
print(f"grid {fluid.gridShape}, {len(O.bodies)} beads, u_t {uT:.5f} m/s, Re_t {Ret:.2f}, n {roweExponent(Ret):.3f}")
print(f"RESULT frontSpeed {speed:.7g}")
print(f"RESULT richardsonZaki {predicted:.7g}")
print(f"RESULT relativeError {(speed - predicted) / predicted:+.4f}")
