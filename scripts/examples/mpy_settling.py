# A dilute suspension of glass beads settling in a closed vessel, run under YADE's MPI mode
# (yade.mpy) on the master and 2 workers, and then serially for comparison.
# Run with:  yade -n -x scripts/examples/mpy_settling.py [--steps 300] [--np 3]
#   --np counts the master: 3 is the master and 2 workers. mp.mpirun spawns the workers itself, as
#   root too; it needs no OpenMPI variables (mpiexec -n 3 yade ... does, as root).
# Every rank runs this script: mpy starts the workers with the same command line. Two things an
# mpy script needs:
#   - the master (rank 0) keeps at least one body of its own: here a wall far below the beads;
#   - each sphere's body.subdomain names the worker that moves it (or set mp.DOMAIN_DECOMPOSITION);
#   - O.engines holds an InsertionSortCollider, which mpy uses to split the scene, even where the
#     beads never touch.
# Prints "RESULT settling <mpy> <serial> <analytic>": the mean settling velocity of the beads [m/s]
# under mpy (merged back to the master), in the serial run from the same start, and the drag law's
# own hindered settling velocity; then the largest difference of the beads' velocities between the
# two runs, relative to the largest velocity.
import argparse
import math
import sys

import numpy as np
from yade import O, utils
from yade import mpy as mp
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, ForceResetter, FrictMat, Ig2_Sphere_Sphere_ScGeom,
                          Ig2_Wall_Sphere_ScGeom, InsertionSortCollider, InteractionLoop, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, Sphere)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.analytic import hinderedSettlingVelocity
from simplifiedfluid.progress import Progress

parser = argparse.ArgumentParser(prog='mpy_settling.py')
parser.add_argument('--steps', type=int, default=300)
parser.add_argument('--np', type=int, default=3, help='ranks, the master included')
args = parser.parse_args(sys.argv[1:])

d, rhoP, rhoF, nu, g, phi = 2e-4, 2500.0, 1000.0, 1e-6, 9.81, 0.05  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2], [-]
spacing = d * (math.pi / (6 * phi)) ** (1 / 3)  # lattice spacing for solid fraction phi
side, layers = 8, 24                            # lattice sites across (x and y) and up
h = 4 * spacing                                 # cells of 4 x 4 x 4 sites

O.reset()
glass = O.materials.append(FrictMat(density=rhoP))
O.bodies.append(utils.wall(-1.0, axis=2, material=glass))  # the master's own body (subdomain 0), far below
for i in range(side):
    for j in range(side):
        for k in range(layers):
            # (k + 0.5) sites up, with 2 cells of clear water below and 1 above
            b = utils.sphere(((i + 0.5) * spacing, (j + 0.5) * spacing, 2 * h + (k + 0.5) * spacing), d / 2, material=glass)
            O.bodies.append(b)
fluid = SimplifiedFluidEngine(region=((0, 0, 0), (side * spacing, side * spacing, 2 * h + layers * spacing + h)),
                              dragLaw='DiFelice', fluidDensity=rhoF, fluidViscosity=nu, buoyancy='pressureGradient',
                              cellSizeRelative=h / d * (1 - 1e-9), label='water')
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                             [Law2_ScGeom_FrictPhys_CundallStrack()]),
             fluid, NewtonIntegrator(gravity=(0, 0, -g), damping=0)]
O.dt = rhoP * d ** 2 / (18 * rhoF * nu) / 20  # a twentieth of the bead's Stokes response time
beads = [b.id for b in O.bodies if isinstance(b.shape, Sphere)]
O.saveTmp('start')


def velocities():
    return np.array([O.bodies[i].state.vel for i in beads])


serial = None
if not mp.rank:  # the serial reference, on the master only, from the saved start
    progress = Progress('mpy_settling', 2)
    O.run(args.steps, True)
    serial = velocities()
    progress.done('serial run')
    O.loadTmp('start')
# Split along x: the left half of the beads on worker 1, the right half on worker 2 (with --np 3).
for i in beads:
    O.bodies[i].subdomain = 1 + int(O.bodies[i].state.pos[0] / (side * spacing) * (args.np - 1))
mp.mpirun(args.steps, args.np, withMerge=True)  # the master gets the workers' bodies back at the end
if not mp.rank:
    progress.done(f'mpy run on {args.np} ranks')
    distributed = velocities()
    analytic = hinderedSettlingVelocity('DiFelice', d, phi, rhoP, rhoF, nu, g)
    print(f"{len(beads)} beads, grid {' '.join(map(str, fluid.gridShape))}, {args.steps} steps of {O.dt:.3g} s")
    print(f"RESULT settling {-distributed[:, 2].mean():.7g} {-serial[:, 2].mean():.7g} {analytic:.7g}"
          "   (mean settling velocity [m/s]: mpy, serial, the drag law's hindered settling)")
    print(f"RESULT difference {np.abs(distributed - serial).max() / np.abs(serial).max():.3e}   (mpy against serial, relative)")
    mp.disconnect()
