# Fluidisation of a bed of glass beads by water fed from below: the pressure drop across the bed
# rises with the inflow velocity U until it carries the whole buoyant weight of the bed, and the bed
# expands beyond the minimum fluidisation velocity U_mf (Wen and Yu's correlation printed for
# comparison).
# The beads first settle by gravity alone (no fluid: quicker) onto the floor of a box with
# frictionless side walls, with a frictional contact law; then water flows in from below, and the
# inflow is raised stage by stage. Each stage reports its average over its second half.
# Run with:  yade -n -x scripts/examples/fluidised_bed.py [--particles 800] [--steps 4000] [--ratios 1 4] [--periodic]
#                [--settle-steps N] [--width 8] [--law DiFelice] [--terminal-ratios 0.2 0.3] [--umf] [--shift 0] [--cell-fields] [--resistance-ratio 10]
#   --ratios: the inflow velocities of the stages, in multiples of Wen and Yu's U_mf.
#   --terminal-ratios: the stages' inflow velocities in multiples of the single bead's terminal
#     velocity U_t instead (an expanded bed, whose homogeneity and voidage are then measured).
#   --periodic: a laterally periodic cell (O.periodic) in place of the side walls; the region spans
#     the cell across, so the grid is periodic there, and it stops below the cell's top.
#   --umf: first measure U_mf as in an experiment: the settled bed's pressure drop at two inflows
#     below it, extrapolated (a U + b U^2) to the buoyant weight; compared with Ergun's equation at
#     the voidage of the settled packing's interior.
#   --shift: the grid moved down by this part of a cell (the slab profile must not follow it).
#   --cell-fields: fieldInterpolation='cell' and voidFractionRefinement=1, the reference's: each
#     bead sees its cell's own values, and an expanded bed forms slabs a cell apart, locked to the
#     grid. By default ('auto', for DiFelice) what each bead sees is continuous as it moves
#     (fieldInterpolation='trilinear', voidFractionRefinement=2: doc/model.md section 5).
# Prints per stage "RESULT stage <U> <bed height> <pressure drop> <buoyant weight per area>",
# "RESULT voidage <bed voidage> <the law's uniform-bed voidage at U>" and "RESULT slabs <min> <max>
# <mean>": the time-mean solid fraction in slabs a quarter of a cell thick through the bed's interior
# (a cell above the floor to a cell below the bed's top, twice the beads' mean height), min and max
# relative to the mean. With --umf "RESULT umf <measured> <Ergun at the packing's voidage> <that
# voidage>", the packing's from the slabs of the settled bed's interior; with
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
from simplifiedfluid.analytic import dragForce, terminalSlip
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='fluidised_bed.py')
parser.add_argument('--particles', type=int, default=800)
parser.add_argument('--steps', type=int, default=4000, help='steps of each inflow stage')
parser.add_argument('--settle-steps', type=int, help='steps of the settling (default: --steps)')
parser.add_argument('--ratios', type=float, nargs='*', default=[1.0, 4.0], help='inflow velocities / U_mf (Wen-Yu); none: no stage')
parser.add_argument('--terminal-ratios', type=float, nargs='+', help='inflow velocities / U_t, in place of --ratios')
parser.add_argument('--periodic', action='store_true', help='a laterally periodic cell in place of the side walls')
parser.add_argument('--width', type=float, default=8, help='side of the square box, in diameters')
parser.add_argument('--law', default='DiFelice', help='dragLaw')
parser.add_argument('--umf', action='store_true', help='measure U_mf from the fixed bed and compare it with Ergun')
parser.add_argument('--shift', type=float, default=0.0, help='grid shift downwards, in cells')
parser.add_argument('--resistance-ratio', type=float, default=10.0, help='resistanceRatio')
parser.add_argument('--cell-fields', action='store_true',
                    help="fieldInterpolation='cell' and voidFractionRefinement=1: each bead sees its cell's values (the reference's)")
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g = 1e-3, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
width = args.width * d                                   # square box, side [m]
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
    for i in range(round(args.width)):
        for j in range(round(args.width)):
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

cellSize = 2 * d  # cellSizeRelative 2
bottom = -args.shift * cellSize
fluid = SimplifiedFluidEngine(region=((0, 0, bottom), (width, width, height)), dragLaw=args.law, fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='pressureGradient', cellSizeRelative=2, mask=1, label='water',
                              resistanceRatio=args.resistance_ratio)
if args.cell_fields:
    fluid.set(fieldInterpolation='cell', voidFractionRefinement=1)
print('fields seen by the beads:', fluid.fieldsInUse)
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


def uniformVoidage(U):
    """The voidage at which the law's drag carries a uniform bed fed at U (the balance of modelUmf)."""
    lo, hi, target = 0.3, 1.0, lambda eps: eps * Vp * (rhoP - rhoF) * g
    for _ in range(60):
        eps = 0.5 * (lo + hi)
        lo, hi = (eps, hi) if dragForce(args.law, U / eps, d, rhoF, nu, eps=eps) > target(eps) else (lo, eps)
    return eps


def ergunUmf(eps):
    """Superficial U at which Ergun's pressure drop through a packed bed of voidage eps equals its buoyant weight."""
    mu, phi = rhoF * nu, 1 - eps
    a, b = 150 * mu * phi ** 2 / (eps ** 3 * d ** 2), 1.75 * rhoF * phi / (eps ** 3 * d)
    weight = phi * (rhoP - rhoF) * g
    return (-a + math.sqrt(a * a + 4 * b * weight)) / (2 * b)


def slabProfile(edges):
    """Solid fraction in the slabs between `edges` (z), from each bead's sphere slices."""
    r = d / 2
    z = np.array([O.bodies[i].state.pos[2] for i in beads])
    t = np.clip((edges[None, :] - z[:, None]) / r, -1, 1)
    below = np.pi * r ** 3 * (1 + t) ** 2 * (2 - t) / 3  # volume of each sphere below each edge
    return np.diff(below, axis=1).sum(axis=0) / (width * width * np.diff(edges))


def reload():
    """The settled bed again; O.loadTmp rebuilds the engines, so the names are bound anew."""
    global fluid, newton
    O.loadTmp('settledBed')
    fluid, newton = O.engines[-2], O.engines[-1]


def fixedBedDrop(U, steps):
    """The settled bed's pressure drop above hydrostatic at the inflow U, after `steps` steps."""
    reload()
    fluid.inflowVelocity = U
    for _ in range(steps):
        O.step()
    return -np.sum(fluid.pressureGradient - rhoF * newton.gravity[2]) * fluid.cellSize[2]


def bedHeight():
    return 2 * np.mean([O.bodies[i].state.pos[2] for i in beads])  # twice the mean height of the centres


def modelUmf(eps):
    """U at which the law's drag on a bed of voidage eps carries its buoyant weight; with the pressure
    gradient, each bead's drag then equals eps V_p (rho_p - rho_f) g at the interstitial slip U/eps."""
    lo, hi, target = 0.0, 1.0, eps * Vp * (rhoP - rhoF) * g
    for _ in range(60):
        U = 0.5 * (lo + hi)
        lo, hi = (U, hi) if dragForce(args.law, U / eps, d, rhoF, nu, eps=eps) < target else (lo, U)
    return U


Ut = terminalSlip(args.law, d, rhoP, rhoF, nu, g)
inflows = [r * Ut for r in args.terminal_ratios] if args.terminal_ratios else [r * Umf for r in args.ratios]
progress = Progress('fluidised_bed', 1 + len(inflows) + 2 * args.umf)
fluid.dead = True  # settle without fluid first
for _ in range(args.settle_steps or args.steps):
    O.step()
fluid.dead = False
progress.done('settled without fluid')
voidage = 1 - bedSolid / bedHeight()
print(f"RESULT settled {bedHeight():.6f} {voidage:.4f} {modelUmf(voidage):.6f}   "
      f"(bed height [m], voidage, U_mf of {args.law} drag at that voidage [m/s])")
newton.damping = 0  # from here on, only the fluid and friction dissipate energy
if args.umf:  # the fixed bed at 0.6 and 0.9 of the law's U_mf, each from the settled bed, for 0.15 s
    # the packing's voidage: the slabs from a cell above the floor to a cell below the top
    edges = np.arange(bottom, height, cellSize / 4)
    inside = (edges[:-1] >= cellSize - 1e-12) & (edges[1:] <= bedHeight() - cellSize + 1e-12)
    packing = 1 - slabProfile(edges)[inside].mean()
    O.saveTmp('settledBed')
    drops = {}
    for f in (0.6, 0.9):
        drops[f * modelUmf(voidage)] = fixedBedDrop(f * modelUmf(voidage), int(0.15 / O.dt))
        progress.done(f'fixed bed at {f:g} of the balance U_mf')
    (U1, p1), (U2, p2) = drops.items()
    b = (p2 / U2 - p1 / U1) / (U2 - U1)
    a = p1 / U1 - b * U1
    measured = (-a + math.sqrt(a * a + 4 * b * weight)) / (2 * b) if b else weight / a
    print(f"RESULT umf {measured:.6f} {ergunUmf(packing):.6f} {packing:.4f}   (U_mf measured, Ergun's at the packing's voidage "
          f"[m/s], that voidage; ratio {measured / ergunUmf(packing):.4f})")
    reload()
outside = 0
for U in inflows:
    fluid.inflowVelocity = U
    drops, heights, profiles = [], [], []
    edges = np.arange(bottom, height, cellSize / 4)
    for n in range(args.steps):
        O.step()
        if n >= args.steps // 2 and n % 10 == 0:  # sampled over the second half of the stage, once steady
            # -dp/dz in excess of hydrostatic, integrated over the levels
            drops.append(-np.sum(fluid.pressureGradient - rhoF * newton.gravity[2]) * fluid.cellSize[2])
            heights.append(bedHeight())
            if n % 200 == 0:
                profiles.append(slabProfile(edges))
        outside = max(outside, fluid.plotData()['outsideRegion']) if args.periodic else 0
    H = np.mean(heights)
    print(f"RESULT stage {fluid.inflowVelocity:.6f} {H:.6f} {np.mean(drops):.4f} {weight:.4f}"
          f"   (U [m/s], bed height [m], pressure drop [Pa], buoyant weight per area [Pa]; "
          f"drop/weight {np.mean(drops) / weight:.4f})")
    bedVoidage, lawVoidage = 1 - bedSolid / H, uniformVoidage(U)
    print(f"RESULT voidage {bedVoidage:.4f} {lawVoidage:.4f}   (the bed's, the law's uniform balance; "
          f"{100 * (bedVoidage / lawVoidage - 1):+.1f}%)")
    interior = (edges[:-1] >= cellSize - 1e-12) & (edges[1:] <= H - cellSize + 1e-12)
    slabs = np.mean(profiles, axis=0)[interior]
    mean = slabs.mean()
    print(f"RESULT slabs {slabs.min() / mean - 1:+.3f} {slabs.max() / mean - 1:+.3f} {mean:.4f}   (quarter-cell slabs of the "
          f"interior: least and most solid fraction relative to the mean, the mean)")
    progress.done(f'inflow {U / Ut:.3g} U_t ({U / Umf:.3g} U_mf)')
if args.periodic:
    crossed = sum(1 for i in beads if not all(0 <= O.bodies[i].state.pos[a] < width for a in (0, 1)))
    print(f"RESULT periodic {crossed} {outside}   (beads beyond the cell's sides by their unwrapped position, the "
          "most beads outside the region at a step)")
