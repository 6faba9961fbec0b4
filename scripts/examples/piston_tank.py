# A horizontal plate oscillating up and down in a closed water tank drives the fluid: in the level
# that holds the plate, the water flows past the plate's edges with the flux the plate sweeps.
# The tank (facets) has a bed of glass beads on its floor; the plate, two facets moved by a
# HarmonicMotionEngine, is the engine's sourceMesh (an open surface acts by its projected area).
# The fields go to VTK (open <out>/piston.pvd in ParaView) and the level profiles of fluid
# velocity and volume fraction to <out>/profiles.png.
# With --flow-model pressure the fluid moves in three dimensions: it goes around the plate's edges,
# and <out>/slice.png draws the field in the vertical mid-plane as arrows.
# Run with:  yade -n -x scripts/examples/piston_tank.py [--layers 8] [--steps 2500] [--out DIR]
#                [--flow-model level|pressure]
#   DIR defaults to a new temporary folder.
# Prints the output paths and, for the plate's level at the last step, the fluid, bead and plate
# fluxes and the mass balance residual (fluid + beads + plate) / plate. Up to 10 layers, no bead
# reaches the levels the plate sweeps, so the fluid flux there is exactly minus the plate's, in
# both models. In the pressure model it also prints the mean outward (radial) fluid velocity in the
# ring of cells around the plate's middle, in the plate's level and the levels below and above it:
# over a rising plate the water goes outward, to flow down past its edges, and under it inward.
# The default run ends with the plate sinking (plateVelocity < 0), and the flow the other way
# round: outward under the plate, up past its edges, inward over it.
import argparse
import math
import os
import sys
import tempfile

import numpy as np
from yade import O, geom, pack, utils
from yade.wrapper import (Bo1_Facet_Aabb, Bo1_Sphere_Aabb, ForceResetter, FrictMat, HarmonicMotionEngine,
                          Ig2_Facet_Sphere_ScGeom, Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.progress import Progress

import matplotlib
matplotlib.use('Agg')  # draws to files, no display needed
import matplotlib.pyplot as plt  # noqa: E402

parser = argparse.ArgumentParser(prog='piston_tank.py')
parser.add_argument('--layers', type=int, default=8, help='layers of beads in the bed')
parser.add_argument('--steps', type=int, default=2500)
parser.add_argument('--out', default=None, help='output folder (default: a new temporary folder)')
parser.add_argument('--flow-model', default='level', choices=('level', 'pressure'), help="the engine's flowModel")
args = parser.parse_args(sys.argv[1:])
out = args.out or tempfile.mkdtemp(prefix='piston_tank_')
os.makedirs(out, exist_ok=True)

d, rhoP, rhoF, nu, g = 2e-3, 2500.0, 1000.0, 1e-6, 9.81  # [m], [kg/m^3], [kg/m^3], [m^2/s], [m/s^2]
width, height = 12 * d, 30 * d       # tank: square floor, side width [m]; height [m]
plateSide, amplitude, frequency = 6 * d, 3 * d, 5.0  # the plate oscillates about mid-height [m], [m], [Hz]

O.reset()
glass = O.materials.append(FrictMat(density=rhoP, young=1e5, poisson=0.3, frictionAngle=math.atan(0.5)))
O.bodies.append(geom.facetBox((width / 2, width / 2, height / 2), (width / 2, width / 2, height / 2), material=glass))
bedHeight = d + (args.layers - 0.5) * math.sqrt(2 / 3) * d  # hexagonal close packing: layers sqrt(2/3) d apart
beads = O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (width, width, bedHeight)), radius=d / 2, gap=0,
                                         material=glass))
lo, hi, z = (width - plateSide) / 2, (width + plateSide) / 2, height / 2
plate = O.bodies.append([utils.facet(((lo, lo, z), (hi, lo, z), (hi, hi, z)), material=glass),
                         utils.facet(((lo, lo, z), (hi, hi, z), (lo, hi, z)), material=glass)])

fluid = SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), dragLaw='DiFelice', fluidDensity=rhoF,
                              fluidViscosity=nu, buoyancy='pressureGradient', cellSizeRelative=4, sourceMesh=plate,
                              vtkPeriod=max(1, args.steps // 10), vtkPrefix=os.path.join(out, 'piston'),
                              flowModel=args.flow_model, label='water')
O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb()]),
             InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()],
                             [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()]),
             HarmonicMotionEngine(ids=plate, A=(0, 0, amplitude), f=(0, 0, frequency)),  # plate velocity -A w cos(w t)
             fluid, NewtonIntegrator(gravity=(0, 0, -g), damping=0.2)]
O.dt = 0.5 * utils.PWaveTimeStep()


def fluidFraction():
    return np.maximum(0, 1 - fluid.volumeFraction - fluid.meshFraction)  # the plate's swept cells carry no fluid


def verticalVelocity():
    u = fluid.fluidVelocity
    return u[..., 2] if u.ndim == 4 else u  # the pressure model gives all three components


def levelProfiles():
    """Per level: the mean volume fraction, and the mean fluid velocity weighted by fluid fraction."""
    eps = fluidFraction()
    fluidArea = eps.sum(axis=(0, 1))
    velocity = np.divide((eps * verticalVelocity()).sum(axis=(0, 1)), fluidArea, out=np.zeros_like(fluidArea),
                         where=fluidArea > 0)
    return fluid.volumeFraction.mean(axis=(0, 1)), velocity


snapshots = []
progress = Progress('piston_tank', 10)
for n in range(1, args.steps + 1):
    O.step()
    if n % max(1, args.steps // 4) == 0 or n == args.steps:
        snapshots.append((O.time, *levelProfiles()))
    if n * 10 // args.steps > (n - 1) * 10 // args.steps:
        progress.done(f'step {n} of {args.steps}')

# The plate's level at the last step, and the fluxes through it [m^3/s].
A = fluid.cellSize[0] * fluid.cellSize[1]
k = int(np.argmax(fluid.meshFraction.sum(axis=(0, 1))))
fluidFlux = A * np.sum((fluidFraction() * verticalVelocity())[:, :, k])
beadFlux = A * np.sum(fluid.volumeFraction[:, :, k] * fluid.particleVelocity[:, :, k, 2])
plateFlux = plateSide ** 2 * O.bodies[plate[0]].state.vel[2]  # the swept area times the plate's velocity

zLevels = fluid.gridOrigin[2] + (np.arange(fluid.gridShape[2]) + 0.5) * fluid.cellSize[2]
fig, (axPhi, axU) = plt.subplots(1, 2, sharey=True, figsize=(8, 5))
for t, phi, u in snapshots:
    axPhi.plot(phi, zLevels, marker='o', label=f"t = {t:.3f} s")
    axU.plot(u, zLevels, marker='o')
axPhi.set(xlabel='volume fraction (level mean)', ylabel='z [m]')
axU.set(xlabel='fluid velocity [m/s] (level mean, fluid-weighted)')
axPhi.legend()
fig.tight_layout()
png = os.path.join(out, 'profiles.png')
fig.savefig(png, dpi=100)

if args.flow_model == 'pressure':
    # The vertical mid-plane y = width / 2: the fluid velocity (u_x, u_z) of its cells as arrows.
    u = fluid.fluidVelocity
    j = fluid.gridShape[1] // 2
    xCentres = fluid.gridOrigin[0] + (np.arange(fluid.gridShape[0]) + 0.5) * fluid.cellSize[0]
    X, Z = np.meshgrid(xCentres, zLevels, indexing='ij')
    fig, ax = plt.subplots(figsize=(4, 8))
    ax.quiver(X, Z, u[:, j, :, 0], u[:, j, :, 2], angles='xy')
    ax.plot([lo, hi], [O.bodies[plate[0]].state.pos[2]] * 2, 'r-', lw=3, label='plate')
    ax.set(xlabel='x [m]', ylabel='z [m]', title=f"fluid velocity at y = {width / 2:g} m, t = {O.time:.3f} s", aspect='equal')
    ax.legend()
    fig.tight_layout()
    slicePng = os.path.join(out, 'slice.png')
    fig.savefig(slicePng, dpi=100)
    print(f"RESULT slicePng {slicePng}")
    # The outward velocity in the ring of cells around the middle column, per level.
    centre = (np.array(fluid.gridShape[:2]) - 1) / 2
    I, J = np.meshgrid(np.arange(fluid.gridShape[0]), np.arange(fluid.gridShape[1]), indexing='ij')
    rx, ry = I - centre[0], J - centre[1]
    ring = np.hypot(rx, ry) > 0
    for name, level in (('belowLevelOutward', k - 1), ('plateLevelOutward', k), ('aboveLevelOutward', k + 1)):
        radial = (u[:, :, level, 0] * rx + u[:, :, level, 1] * ry) / np.where(ring, np.hypot(rx, ry), 1)
        print(f"RESULT {name} {radial[ring].mean():.9e}")
    print(f"RESULT plateVelocity {O.bodies[plate[0]].state.vel[2]:.9e}")

print(f"{len(beads)} beads, grid {fluid.gridShape}, dt {O.dt:.3g} s, plate in level {k}")
print(f"RESULT pvd {fluid.vtkPrefix}.pvd")
print(f"RESULT png {png}")
print(f"RESULT plateLevel {k}")
print(f"RESULT plateFlux {plateFlux:.9e}")
print(f"RESULT fluidFlux {fluidFlux:.9e}")
print(f"RESULT beadFlux {beadFlux:.9e}")
print(f"RESULT fluxResidual {(fluidFlux + beadFlux + plateFlux) / abs(plateFlux):.3e}")
