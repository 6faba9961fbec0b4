# A bidisperse suspension of glass beads settling in a closed vessel of water, run with several
# choices of cell size, to show what the choice does when the diameters differ by a factor of 5.
#   (a) the default: cells of cellSizeRelative 5 times the group's LARGEST diameter, 25 small
#       diameters d, so the box is --cells cells across and 6 levels high;
#   (b), (c), ...: referenceDiameter = d and cells of --fine d each (by default 5 d, one large
#       diameter, and 12.5 d, 2.5 large diameters), with volumeFractionMethod='overlap', which a
#       sphere larger than a cell needs.
# Many small beads (d) sit on a cubic lattice and a few large ones (5 d) in columns 12.5 d wide,
# 25 d apart along a column (see the placement below), mixed through the middle 100 d of the box
# with 25 d of clear water above and below. They do not touch (no contact law and no collider: spheres may overlap).
# Implicit DiFelice drag with 'pressureGradient' buoyancy; inflowVelocity 0, so the water the beads
# displace flows back up through each level. The beads see the cells' own values
# (fieldInterpolation='cell', voidFractionRefinement=1), the homogeneous mixture of the reference
# below: with DiFelice's default, the finer void fraction, a bead sees the others where they are,
# and on the small beads' lattice beside large beads that departs from the mixture's mean.
# Reference: the drag law's own balance in a homogeneous mixture. Each species' drag carries
# eps (rho_p - rho_f) g V (the mixture's pressure gradient carries the rest) at the slip s_i; in a
# closed vessel the return flow gives the settling speed v_i = s_i - sum_j phi_j s_j.
# The speeds are the means over the beads that start in the middle half of the suspension, which
# stay inside the mixed zone for the whole run, averaged over the second half of the run (the
# large beads' relaxation time is about 5 ms, the run 50 ms).
# Run with:  yade -n -x scripts/examples/bidisperse_settling.py [--phi-small 0.12] [--fine 5 12.5] [--cells 2] [--time 0.05]
# Prints "RESULT phi" (the two solid fractions), then per choice "RESULT grid", "RESULT cellSize",
# "RESULT levelsAcross", "RESULT small", "RESULT large" and "RESULT depletedZone" (the fields are
# named on each line).
import argparse
import math
import random
import sys

import numpy as np
from yade import O, Vector3, utils
from yade.wrapper import ForceResetter, FrictMat, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.analytic import terminalSlip
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='bidisperse_settling.py')
parser.add_argument('--phi-small', type=float, default=0.12, help='solid fraction of the small beads in the mixture')
parser.add_argument('--fine', type=float, nargs='+', default=[5.0, 12.5],
                    help='cell sizes of the referenceDiameter choices (b), (c), ... in small diameters')
parser.add_argument('--cells', type=int, default=2, help='default-sized cells (25 small diameters) across the box')
parser.add_argument('--time', type=float, default=0.05, help='simulated time per choice [s]')
args = parser.parse_args(sys.argv[1:])

d, ratio = 5e-5, 5.0                                 # small diameter [m]; large / small
D = ratio * d
rhoP, rhoF, nu, g = 2500.0, 1000.0, 1e-6, 9.81       # [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
coarse = 5 * D                                       # the default cell: cellSizeRelative 5 of the large diameter
width = args.cells * coarse
below, suspension, above = coarse, 4 * coarse, coarse  # clear water, mixture, clear water: whole default levels
height = below + suspension + above
sites = max(1, round(width / (d * (math.pi / (6 * args.phi_small)) ** (1 / 3))))
spacing = width / sites                              # small beads: cubic lattice of this spacing
layers = round(suspension / spacing)
# Large beads: columns of coarse/2 x coarse/2, each at a random place across its column, one
# bead per coarse along it, at a height offset of its own (the offsets spread evenly over one
# coarse). So every slab one default level thick holds one large bead per column at any time
# while they sink together, and the beads sit anywhere in the cells of the fine choices. Random
# heights instead leave a level a few beads more or less for much of the run, which moves the
# small beads' speed by the return flow of those beads (by 7% with the defaults).
columns = 2 * args.cells
uS, uL = (terminalSlip('DiFelice', x, rhoP, rhoF, nu, g, buoyancy=True) for x in (d, D))
tauL = uL / (g * (1 - rhoF / rhoP))                  # the large bead's relaxation time, about
dt = tauL / 20
steps = int(round(args.time / dt))
interval = 5                                         # fieldUpdateInterval


def build(seed=1):
    """The scene; returns the ids of the small and of the large beads, and the suspension's
    actual solid fractions (the lattice and the count round the requested ones)."""
    O.reset()
    glass = O.materials.append(FrictMat(density=rhoP))
    small = [O.bodies.append(utils.sphere(((i + 0.5) * spacing, (j + 0.5) * spacing, below + (k + 0.5) * spacing), d / 2,
                                          material=glass))
             for i in range(sites) for j in range(sites) for k in range(layers)]
    rng = random.Random(seed)
    offsets = [(m + 0.5) / columns ** 2 for m in range(columns ** 2)]
    rng.shuffle(offsets)
    large = [O.bodies.append(utils.sphere(((i + rng.random()) * coarse / 2, (j + rng.random()) * coarse / 2,
                                           below + (k + offsets[i * columns + j]) * coarse), D / 2, material=glass))
             for i in range(columns) for j in range(columns) for k in range(4)]
    volume = width ** 2 * suspension
    return small, large, len(small) * math.pi / 6 * d ** 3 / volume, len(large) * math.pi / 6 * D ** 3 / volume


def reference(phiS, phiL):
    """Closed-vessel settling speeds of the two species in a homogeneous mixture (see the header)."""
    e = 1 - phiS - phiL
    sS, sL = (terminalSlip('DiFelice', x, rhoP, rhoF, nu, e * g, buoyancy=True, eps=e) for x in (d, D))
    back = phiS * sS + phiL * sL
    return sS - back, sL - back


def run(choice, settings, progress, scene):
    """One choice, from the scene's initial state (the bodies are built once, for all the choices)."""
    small, large, phiS, phiL, start = scene
    for i, z in start.items():
        state = O.bodies[i].state
        state.pos, state.vel = Vector3(state.pos[0], state.pos[1], z), Vector3.Zero
    fluid = SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), dragLaw='DiFelice', fluidDensity=rhoF,
                                  fluidViscosity=nu, buoyancy='pressureGradient', dragIntegration='implicit',
                                  fieldUpdateInterval=interval, inflowVelocity=0.0, label='water',
                                  fieldInterpolation='cell', voidFractionRefinement=1, **settings)
    O.engines = [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -g), damping=0)]
    O.dt = dt
    middle = lambda ids: [i for i in ids if abs(start[i] - (below + suspension / 2)) < suspension / 4]
    bandS, bandL = middle(small), middle(large)
    speedS, speedL = [], []
    for step in range(steps):
        O.step()
        if step >= steps // 2 and step % interval == 0:
            speedS.append(-np.mean([O.bodies[i].state.vel[2] for i in bandS]))
            speedL.append(-np.mean([O.bodies[i].state.vel[2] for i in bandL]))
    vS, vL = float(np.mean(speedS)), float(np.mean(speedL))
    refS, refL = reference(phiS, phiL)
    h = fluid.cellSize[2]
    # The top of the suspension is small beads only down to the highest large bead: the large
    # beads have left it. Its thickness in levels says whether the profile can show it.
    topSmall = max(O.bodies[i].state.pos[2] for i in small) + d / 2
    topLarge = max(O.bodies[i].state.pos[2] for i in large) + D / 2
    shape = tuple(fluid.gridShape)
    print(f"RESULT grid {choice} {shape[0]} {shape[1]} {shape[2]}")
    print(f"RESULT cellSize {choice} {h / d:.4g}   (small diameters)")
    print(f"RESULT levelsAcross {choice} {suspension / h:.3g}   (levels across the initial suspension)")
    print(f"RESULT small {choice} {vS:.5g} {refS:.5g} {(vS - refS) / refS:+.4f}   (speed, reference [m/s], relative error)")
    print(f"RESULT large {choice} {vL:.5g} {refL:.5g} {(vL - refL) / refL:+.4f}   (speed, reference [m/s], relative error)")
    print(f"RESULT depletedZone {choice} {(topSmall - topLarge) / d:.3g} {(topSmall - topLarge) / h:.3g}   "
          "(thickness of the top layer without large beads, in small diameters and in levels)")
    progress.done(f"choice ({choice}), grid {shape}")


# (1 - 1e-9): cells of exactly the size asked for, which the boxes above are whole multiples of
choices = [('a', dict(cellSizeRelative=5 * (1 - 1e-9)))]
choices += [(chr(ord('b') + n), dict(cellSizeRelative=h * (1 - 1e-9), referenceDiameter=d, volumeFractionMethod='overlap'))
            for n, h in enumerate(args.fine)]
progress = Progress('bidisperse_settling', len(choices))
small, large, phiS, phiL = build()
scene = small, large, phiS, phiL, {i: O.bodies[i].state.pos[2] for i in small + large}
print(f"RESULT phi {phiS:.6g} {phiL:.6g}   (solid fractions of the small and the large beads in the mixture)")
for choice, settings in choices:
    run(choice, settings, progress, scene)
nS, nL = len(small), len(large)
print(f"{nS} small beads ({d * 1e6:.0f} um), {nL} large ({D * 1e6:.0f} um), phi {phiS:.4f} + {phiL:.4f}; single-bead u_t "
      f"{uS:.5f} and {uL:.5f} m/s; {steps} steps of {dt:.3g} s per choice")
