# A bed of glass beads with water jetting in through the middle of its floor (flowModel='pressure'
# with an inflowMask): the jet spreads through the bed in three dimensions, and the bed fluidises
# above the jet first, while the beads by the walls stay put.
# The box is wide along x and thin along y, so that the bed is nearly two-dimensional. The beads
# settle by gravity alone first (no fluid: quicker) onto the floor, with a frictional contact law
# and frictionless side walls; then water enters at inflowVelocity through the central strip of the
# floor, --jet wide, and nowhere else.
# Run with:  yade -n -x scripts/examples/jet_bed.py [--particles 1000] [--steps 4000] [--ratio 12] [--jet 4]
#   --ratio: the jet's velocity in multiples of Wen and Yu's U_mf; --jet: the strip's width in diameters.
# Prints "RESULT height <over the jet> <at the walls>" (twice the mean height of the bead centres in
# the strip over the jet, and in the strips of the same width along the two walls [m]), before the
# water flows and at the end, and the last field solve's iterations.
import argparse
import math
import sys

import numpy as np
from yade import O, pack, utils
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, ForceResetter, FrictMat, Ig2_Sphere_Sphere_ScGeom,
                          Ig2_Wall_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='jet_bed.py')
parser.add_argument('--particles', type=int, default=1000)
parser.add_argument('--steps', type=int, default=4000, help='steps of the settling and of the jet')
parser.add_argument('--ratio', type=float, default=12.0, help="the jet's velocity / U_mf (Wen-Yu)")
parser.add_argument('--jet', type=float, default=4.0, help="the jet's width [diameters]")
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g = 1e-3, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
width, depth = 24 * d, 4 * d                             # the box's floor along x and y [m]
bedSolid = args.particles * math.pi * d ** 3 / 6 / (width * depth)  # height of the beads' volume alone [m]
height = 8 * bedSolid + 4 * d
jetHalf = args.jet * d / 2

O.reset()
glass = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=math.atan(0.5)))
smooth = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=0))
O.bodies.append(utils.wall(0, axis=2, sense=1, material=glass))  # the floor, frictional
for axis, side in ((0, width), (1, depth)):
    O.bodies.append([utils.wall(0, axis=axis, sense=1, material=smooth), utils.wall(side, axis=axis, sense=-1, material=smooth)])
cloud = pack.SpherePack()
cloud.makeCloud((0, 0, 0), (width, depth, bedSolid / 0.25), rMean=d / 2, rRelFuzz=0, num=args.particles, seed=1)
beads = cloud.toSimulation(material=glass)
assert len(beads) == args.particles, f"only {len(beads)} beads fit in the initial cloud"

Ar = g * d ** 3 * (rhoP / rhoF - 1) / nu ** 2              # Archimedes number
Umf = (math.sqrt(33.7 ** 2 + 0.0408 * Ar) - 33.7) * nu / d  # Wen and Yu (1966)
fluid = SimplifiedFluidEngine(region=((0, 0, 0), (width, depth, height)), dragLaw='DiFelice', fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='pressureGradient', cellSizeRelative=2, flowModel='pressure',
                              inflowVelocity=args.ratio * Umf,
                              inflowMask=lambda p: 1.0 if abs(p[0] - width / 2) < jetHalf else 0.0, label='water')
newton = NewtonIntegrator(gravity=(0, 0, -g), damping=0.3)
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                             [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             fluid, newton]
O.dt = 0.5 * utils.PWaveTimeStep()
print(f"{args.particles} beads, dt {O.dt:.3g} s, U_mf (Wen-Yu) {Umf:.5f} m/s, jet {args.jet:g} d at {args.ratio:g} U_mf")


def heights():
    """Twice the mean height of the bead centres over the jet, and along the two walls (strips as wide as the jet)."""
    x = np.array([O.bodies[i].state.pos[0] for i in beads])
    z = np.array([O.bodies[i].state.pos[2] for i in beads])
    overJet = np.abs(x - width / 2) < jetHalf
    atWalls = np.minimum(x, width - x) < jetHalf
    return 2 * z[overJet].mean(), 2 * z[atWalls].mean()


progress = Progress('jet_bed', 2)
fluid.dead = True  # settle without fluid first
for _ in range(args.steps):
    O.step()
fluid.dead = False
progress.done('settled without fluid')
print("RESULT height {:.6f} {:.6f}   (settled: over the jet, at the walls [m])".format(*heights()))
newton.damping = 0
for _ in range(args.steps):
    O.step()
progress.done('the jet')
print("RESULT height {:.6f} {:.6f}   (with the jet: over the jet, at the walls [m])".format(*heights()))
print(f"RESULT grid {' '.join(map(str, fluid.gridShape))}")
print(f"RESULT solve {fluid.solveReport['iterations']} {fluid.solveReport['relativeResidual']:.3e}   (iterations, residual)")
print(f"RESULT maxLevelResidual {np.abs(fluid.levelResiduals()).max():.3e}")
