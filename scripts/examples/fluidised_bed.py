# Fluidisation of a bed of glass beads by water fed from below: the pressure drop across the bed
# rises with the inflow velocity U until it carries the whole buoyant weight of the bed, and the bed
# expands beyond the minimum fluidisation velocity U_mf (Wen and Yu's correlation printed for
# comparison).
# The beads first settle by gravity alone (no fluid: quicker) onto the floor of a box with
# frictionless side walls, with a frictional contact law; then water flows in from below, and the
# inflow is raised stage by stage. Each stage reports its average over its second half.
# Run with:  yade -n -x scripts/examples/fluidised_bed.py [--particles 800] [--steps 4000] [--ratios 1 4] [--periodic]
#   --ratios: the inflow velocities of the stages, in multiples of Wen and Yu's U_mf.
#   --periodic: a laterally periodic cell (O.periodic) in place of the side walls; the region spans
#     the cell across, so the grid is periodic there, and it stops below the cell's top.
# Prints per stage "RESULT stage <U> <bed height> <pressure drop> <buoyant weight per area>"; with
# --periodic also "RESULT periodic <beads that crossed the side boundary> <most beads outside the region at a step>".
import argparse
import math
import sys

import numpy as np
from yade import O, pack, utils
from yade.minieigenHP import Matrix3
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, ForceResetter, FrictMat, Ig2_Sphere_Sphere_ScGeom,
                          Ig2_Wall_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.analytic import dragForce
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='fluidised_bed.py')
parser.add_argument('--particles', type=int, default=800)
parser.add_argument('--steps', type=int, default=4000, help='steps of the settling and of each inflow stage')
parser.add_argument('--ratios', type=float, nargs='+', default=[1.0, 4.0], help='inflow velocities / U_mf (Wen-Yu)')
parser.add_argument('--periodic', action='store_true', help='a laterally periodic cell in place of the side walls')
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g = 1e-3, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
width = 8 * d                                            # square box, side [m]
Vp = math.pi * d ** 3 / 6
bedSolid = args.particles * Vp / width ** 2              # height of the beads' volume alone [m]
height = 10 * bedSolid + 4 * d                           # room for the initial cloud and the expanded bed

O.reset()
glass = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=math.atan(0.5)))
smooth = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=0))
if args.periodic:  # periodic across; along z the cell reaches above the region, which the bed never fills
    O.periodic = True
    O.cell.hSize = Matrix3(width, 0, 0, 0, width, 0, 0, 0, 1.5 * height)
    # YADE's collider takes no body as wide as a periodic cell (a wall): the floor is a layer of fixed
    # beads, their tops at z = 0. They collide with the bed (groupMasks 6 and 5 share bit 4) and stay
    # out of the fluid's group (mask 1)
    for i in range(8):
        for j in range(8):
            O.bodies.append(utils.sphere(((i + 0.5) * d, (j + 0.5) * d, -d / 2), d / 2, fixed=True, material=glass, mask=6))
else:
    O.bodies.append(utils.wall(0, axis=2, sense=1, material=glass))  # the floor, frictional
    for axis in (0, 1):
        O.bodies.append([utils.wall(0, axis=axis, sense=1, material=smooth),
                         utils.wall(width, axis=axis, sense=-1, material=smooth)])
cloud = pack.SpherePack()
cloud.makeCloud((0, 0, 0), (width, width, bedSolid / 0.25), rMean=d / 2, rRelFuzz=0, num=args.particles, seed=1)
beads = cloud.toSimulation(material=glass, mask=5)
assert len(beads) == args.particles, f"only {len(beads)} beads fit in the initial cloud"

fluid = SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), dragLaw='DiFelice', fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='pressureGradient', cellSizeRelative=2, mask=1, label='water')
newton = NewtonIntegrator(gravity=(0, 0, -g), damping=0.3)
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                             [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             fluid, newton]
O.dt = 0.5 * utils.PWaveTimeStep()

Ar = g * d ** 3 * (rhoP / rhoF - 1) / nu ** 2                 # Archimedes number
Umf = (math.sqrt(33.7 ** 2 + 0.0408 * Ar) - 33.7) * nu / d     # Wen and Yu (1966)
weight = args.particles * Vp * (rhoP - rhoF) * g / width ** 2  # buoyant weight per area [Pa]
print(f"{args.particles} beads, dt {O.dt:.3g} s, Ar {Ar:.0f}, U_mf (Wen-Yu) {Umf:.5f} m/s")
print(f"RESULT Umf {Umf:.6f}")
print(f"RESULT weightPerArea {weight:.4f}")


def bedHeight():
    return 2 * np.mean([O.bodies[i].state.pos[2] for i in beads])  # twice the mean height of the centres


def modelUmf(eps):
    """U at which DiFelice drag on a bed of voidage eps carries its buoyant weight; with the pressure
    gradient, each bead's drag then equals eps V_p (rho_p - rho_f) g at the interstitial slip U/eps."""
    lo, hi, target = 0.0, 1.0, eps * Vp * (rhoP - rhoF) * g
    for _ in range(60):
        U = 0.5 * (lo + hi)
        lo, hi = (U, hi) if dragForce('DiFelice', U / eps, d, rhoF, nu, eps=eps) < target else (lo, U)
    return U


progress = Progress('fluidised_bed', 1 + len(args.ratios))
fluid.dead = True  # settle without fluid first
for _ in range(args.steps):
    O.step()
fluid.dead = False
progress.done('settled without fluid')
voidage = 1 - bedSolid / bedHeight()
print(f"RESULT settled {bedHeight():.6f} {voidage:.4f} {modelUmf(voidage):.6f}   "
      "(bed height [m], voidage, U_mf of DiFelice drag at that voidage [m/s])")
newton.damping = 0  # from here on, only the fluid and friction dissipate energy
outside = 0
for ratio in args.ratios:
    fluid.inflowVelocity = ratio * Umf
    drops, heights = [], []
    for n in range(args.steps):
        O.step()
        if n >= args.steps // 2 and n % 10 == 0:  # sampled over the second half of the stage, once steady
            # -dp/dz in excess of hydrostatic, integrated over the levels
            drops.append(-np.sum(fluid.pressureGradient - rhoF * newton.gravity[2]) * fluid.cellSize[2])
            heights.append(bedHeight())
        outside = max(outside, fluid.plotData()['outsideRegion']) if args.periodic else 0
    print(f"RESULT stage {fluid.inflowVelocity:.6f} {np.mean(heights):.6f} {np.mean(drops):.4f} {weight:.4f}"
          f"   (U [m/s], bed height [m], pressure drop [Pa], buoyant weight per area [Pa]; "
          f"drop/weight {np.mean(drops) / weight:.4f})")
    progress.done(f'inflow {ratio:g} U_mf')
if args.periodic:
    crossed = sum(1 for i in beads if not all(0 <= O.bodies[i].state.pos[a] < width for a in (0, 1)))
    print(f"RESULT periodic {crossed} {outside}   (beads beyond the cell's sides by their unwrapped position, the "
          "most beads outside the region at a step)")
