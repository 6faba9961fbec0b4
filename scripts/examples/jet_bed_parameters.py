# What resistanceRatio and volumeFractionThreshold change: the jet bed of jet_bed.py (flowModel=
# 'pressure', water entering through a strip in the middle of the floor), settled once and then run
# with the jet at three values of each setting, the other at its default (resistanceRatio 10,
# volumeFractionThreshold 1: no cell moves with its particles).
# Run with:  yade -n -x scripts/examples/jet_bed_parameters.py [--particles 1000] [--steps 4000]
#            [--ratios 0 10 50] [--thresholds 1 0.7 0.6] [--jet-ratio 12]
# Prints one line per run, "RESULT run <setting> <value> <height over jet> <height at walls>
# <uz over jet> <uz at walls> <pressure drop> <closed cells> <unsolved cells> <level residual>":
# twice the mean
# height of the bead centres in the strip over the jet and in the strips along the two walls [m];
# the mean vertical fluid velocity (interstitial) in the cells of the lower half of the settled bed,
# over the jet and along the walls [m/s]; plotData()'s pressureDrop across the region [Pa]; the
# cells at or above the threshold, the cells the solve left to move with what fills them, and the
# largest relative imbalance of a level (plotData()'s maxLevelResidual).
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

parser = argparse.ArgumentParser(prog='jet_bed_parameters.py')
parser.add_argument('--particles', type=int, default=1000)
parser.add_argument('--steps', type=int, default=4000, help='steps of the settling and of each run with the jet')
parser.add_argument('--ratios', type=float, nargs='*', default=[0, 10, 50], help='resistanceRatio values')
parser.add_argument('--thresholds', type=float, nargs='*', default=[1, 0.7, 0.6], help='volumeFractionThreshold values')
parser.add_argument('--jet-ratio', type=float, default=12.0, help="the jet's velocity / U_mf (Wen-Yu)")
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g = 1e-3, 2500.0, 1000.0, 1e-6, 9.81  # as in jet_bed.py
width, depth, jetWidth = 24 * d, 4 * d, 4 * d
bedSolid = args.particles * math.pi * d ** 3 / 6 / (width * depth)
height = 8 * bedSolid + 4 * d

O.reset()
glass = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=math.atan(0.5)))
smooth = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=0))
O.bodies.append(utils.wall(0, axis=2, sense=1, material=glass))
for axis, side in ((0, width), (1, depth)):
    O.bodies.append([utils.wall(0, axis=axis, sense=1, material=smooth), utils.wall(side, axis=axis, sense=-1, material=smooth)])
cloud = pack.SpherePack()
cloud.makeCloud((0, 0, 0), (width, depth, bedSolid / 0.25), rMean=d / 2, rRelFuzz=0, num=args.particles, seed=1)
beads = cloud.toSimulation(material=glass)

Ar = g * d ** 3 * (rhoP / rhoF - 1) / nu ** 2
Umf = (math.sqrt(33.7 ** 2 + 0.0408 * Ar) - 33.7) * nu / d  # Wen and Yu (1966)
fluid = SimplifiedFluidEngine(region=((0, 0, 0), (width, depth, height)), dragLaw='DiFelice', fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='pressureGradient', cellSizeRelative=2, flowModel='pressure',
                              inflowVelocity=args.jet_ratio * Umf,
                              inflowMask=lambda p: 1.0 if abs(p[0] - width / 2) < jetWidth / 2 else 0.0, label='water')
newton = NewtonIntegrator(gravity=(0, 0, -g), damping=0.3)
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                             [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             fluid, newton]
O.dt = 0.5 * utils.PWaveTimeStep()
runs = [('resistanceRatio', r) for r in args.ratios] + [('volumeFractionThreshold', t) for t in args.thresholds]
progress = Progress('jet_bed_parameters', 1 + len(runs))


def strips(x):
    """Masks of the strip over the jet and of the two strips along the walls, as wide as the jet."""
    return np.abs(x - width / 2) < jetWidth / 2, np.minimum(x, width - x) < jetWidth / 2


def heights():
    x = np.array([O.bodies[i].state.pos[0] for i in beads])
    z = np.array([O.bodies[i].state.pos[2] for i in beads])
    overJet, atWalls = strips(x)
    return 2 * z[overJet].mean(), 2 * z[atWalls].mean()


fluid.dead = True  # settle without fluid first, once for every run
for _ in range(args.steps):
    O.step()
settled = heights()
O.saveTmp('settled')
progress.done('settled without fluid')
print("RESULT settled {:.6f} {:.6f}   (over the jet, at the walls [m])".format(*settled))
print(f"{args.particles} beads, U_mf (Wen-Yu) {Umf:.5f} m/s, jet {args.jet_ratio:g} U_mf, {args.steps} steps a run")
for name, value in runs:
    O.loadTmp('settled')
    water = next(e for e in O.engines if isinstance(e, SimplifiedFluidEngine))
    newton = next(e for e in O.engines if isinstance(e, NewtonIntegrator))
    water.inflowMask = lambda p: 1.0 if abs(p[0] - width / 2) < jetWidth / 2 else 0.0  # a callable is not saved
    # verbosity 1: a level that does not carry the inflow warns once instead of stopping the run
    water.set(resistanceRatio=10.0, volumeFractionThreshold=1.0, verbosity=1)
    water.set(**{name: value})
    water.dead = False
    newton.damping = 0
    for _ in range(args.steps):
        O.step()
    h = water.cellSize
    xc = water.gridOrigin[0] + (np.arange(water.gridShape[0]) + 0.5) * h[0]
    zc = water.gridOrigin[2] + (np.arange(water.gridShape[2]) + 0.5) * h[2]
    overJet, atWalls = strips(xc)
    lower = zc < min(settled) / 2  # the levels of the lower half of the settled bed
    uz = np.asarray(water.fluidVelocity)[..., 2]
    uJet, uWalls = (uz[mask][:, :, lower].mean() for mask in (overJet, atWalls))
    closed = int((np.asarray(water.volumeFraction) >= water.volumeFractionThreshold).sum())
    data = water.plotData()
    print(f"RESULT run {name} {value:g} {heights()[0]:.6f} {heights()[1]:.6f} {uJet:.6f} {uWalls:.6f} "
          f"{data['pressureDrop']:.2f} {closed} {int(data['unsolvedCells'])} {data['maxLevelResidual']:.2e}")
    progress.done(f'{name} {value:g}')
