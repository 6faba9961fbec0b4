# The engine's cost on a bed at rest with stock contact laws, next to the bare DEM step, all in
# this one run. The bed is a hexagonal packing of touching spheres, so every contact is active.
# Run with:  yade -n -j2 -x scripts/bench_bed.py [N]      (default N = 50000)
import sys
import time

from yade import O, pack
from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, FrictMat, InsertionSortCollider, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine

n = int(float(sys.argv[1])) if len(sys.argv) > 1 else 50000
STEPS, RADIUS = 20, 0.001
side = (n * (2 * RADIUS) ** 3 / 0.74 / 2) ** (1 / 3)  # a 1 x 1 x 2 column of touching spheres
O.materials.append(FrictMat(density=2500, young=1e7))
O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (side, side, 2 * side)), RADIUS, 0))
region = ((0, 0, 0), (side, side, 2 * side))
O.dt = 1e-6
O.saveTmp('bed')
print(f'{len(O.bodies)} spheres')


def measure(extra):
    O.loadTmp('bed')
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])] \
        + extra + [NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.2)]
    for _ in range(2):
        O.step()
    start = time.perf_counter()
    for _ in range(STEPS):
        O.step()
    return (time.perf_counter() - start) / STEPS


fluid = lambda **kw: SimplifiedFluidEngine(region=region, fluidDensity=1000, fluidViscosity=1e-6, **kw)
bare = measure([])
rows = [('SchillerNaumann, field every step', measure([fluid()])),
        ('SchillerNaumann, fieldUpdateInterval=10', measure([fluid(fieldUpdateInterval=10)])),
        ('constCd (no Re), every step', measure([fluid(dragLaw='constCd', Cd=0.44)])),
        ('DiFelice (eps interpolation), every step', measure([fluid(dragLaw='DiFelice')]))]
print(f'\nbare DEM step: {bare * 1e3:.2f} ms = {bare / len(O.bodies) * 1e9:.0f} ns per particle')
print(f"{'engine':<44} | {'step [ms]':>9} | {'added':>7}")
for name, t in rows:
    print(f'{name:<44} | {t * 1e3:9.2f} | {(t - bare) / bare * 100:6.1f}%')
