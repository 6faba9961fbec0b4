# Cost per particle-step of SimplifiedFluidEngine next to the bare DEM step and YADE's own
# HydroForceEngine, on the same loose cloud of spheres, all measured in this one run.
# Run with:  yade -n -x scripts/bench_step.py [N ...]      (default N = 1000 10000 100000)
#            yade -n -j1 -x scripts/bench_step.py --only native,hydro 100000   (some columns only;
#            run with -j1 and -j2 for the OpenMP speed-up; the others print as nan)
# Per-engine times come from YADE's timing (O.timingEnabled, Engine.execTime). Steps are driven by
# O.step() from this thread; "native O.run" repeats the native engine under O.run(n, True), where
# a Python engine also pays for taking the GIL from the waiting main thread at every step.
# "tall": the same particles in a region 20 times taller (mostly empty), with the fields stored on
# the occupied block (the default) and on the whole grid; tall/compact is their cost ratio.
# "1/10 inside": a region holding the bottom tenth of the cloud; the other particles cost only the
# state read and the membership test, next to the floor.
# "interval 10": fieldUpdateInterval=10; between updates the native step reads, places, computes and
# adds each part of the particles in one pass.
import __main__
import random
import sys
import time

from yade import O, utils
from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, FrictMat, HydroForceEngine, InsertionSortCollider,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, PyRunner,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine

RADIUS, SOLID_FRACTION, TALL = 0.001, 0.05, 20
# Steps per measurement: at least 20, and about 2e6 particle-steps, so that a small N is timed over
# as long as a large one (on a noisy machine a 20-step run of 1e3 spheres lasts a few ms).
steps = lambda n: max(20, int(2e6 / n))


def buildCloud(n, seed=1):
    O.reset()
    rng = random.Random(seed)
    side = (n * 4.0 / 3.0 * 3.14159 * RADIUS ** 3 / SOLID_FRACTION / 4.0) ** (1.0 / 3.0)  # a 1 x 1 x 4 column
    mat = O.materials.append(FrictMat(density=2500, young=1e7))
    for _ in range(n):
        b = utils.sphere((rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, 4 * side)), RADIUS, material=mat)
        b.state.vel = (rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01))
        O.bodies.append(b)
    O.dt = 1e-5
    O.saveTmp(f'cloud{n}')
    return ((0, 0, 0), (side, side, 4 * side))


def demEngines(extra):
    return [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])] \
        + extra + [NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]


def hydroEngine(n, region):
    nCell = 50
    return HydroForceEngine(densFluid=1000, viscoDyn=1e-3, zRef=0, gravity=(0, 0, -9.81), deltaZ=region[1][2] / nCell,
                            nCell=nCell, vxFluid=[0.0] * (nCell + 1), phiPart=[0.0] * nCell, vxPart=[0.0] * nCell,
                            ids=list(range(n)), vFluctX=[0.0] * n, vFluctY=[0.0] * n, vFluctZ=[0.0] * n)


def measure(n, extra, background=False):
    """ns per particle-step: (whole step, the extra engine alone)."""
    O.loadTmp(f'cloud{n}')
    O.engines = demEngines(extra)
    O.run(2, True)  # warm-up: grid build, group, collider
    count = steps(n)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    start = time.perf_counter()
    if background:
        O.run(count, True)
    else:
        for _ in range(count):
            O.step()
    wall = (time.perf_counter() - start) / count / n * 1e9
    O.timingEnabled = False
    return wall, (extra[0].execTime / count / n if extra else 0.0)


def floor(engine, n):
    """The native bridge alone, as an engine in the DEM step like the fluid engine itself: read the
    state and add a zero force (same parts and threads as the engine's step), ns per particle."""
    __main__.floorEngine = engine
    return measure(n, [PyRunner(command='floorEngine._bridge.floorStep(floorEngine._model, O)', iterPeriod=1)])[1]


only = next((a.split('=', 1)[1] if '=' in a else sys.argv[sys.argv.index(a) + 1] for a in sys.argv[1:] if a.startswith('--only')), None)
sizes = [int(float(a)) for a in sys.argv[1:] if a[0].isdigit() and a != only] or [1000, 10000, 100000]
REPEATS = 5  # each configuration of each N is measured this many times, interleaved; the minimum is kept


def runsFor(n):
    """The measurements of one N, by column key; each returns ns per particle-step."""
    region = buildCloud(n)
    tallBox = (region[0], (region[1][0], region[1][1], TALL * region[1][2]))
    tenthBox = (region[0], (region[1][0], region[1][1], 0.1 * region[1][2]))
    fluid = lambda bridge, box=region, **kw: SimplifiedFluidEngine(region=box, fluidDensity=1000, fluidViscosity=1e-6, bridge=bridge, **kw)

    def builtEngine():
        O.loadTmp(f'cloud{n}')
        e = fluid('native')
        O.engines = demEngines([e])
        O.run(2, True)  # grid and group
        return e

    def wholeGrid():
        e = fluid('native', tallBox)
        e._model.setCompactStorage(False)
        return e

    return {'bare': lambda: measure(n, [])[0], 'hydro': lambda: measure(n, [hydroEngine(n, region)])[1],
            'native': lambda: measure(n, [fluid('native')])[1],
            'interval10': lambda: measure(n, [fluid('native', fieldUpdateInterval=10)])[1], 'python': lambda: measure(n, [fluid('python')])[1],
            'run': lambda: measure(n, [fluid('native')], background=True)[1],
            'tall': lambda: measure(n, [fluid('native', tallBox)])[1], 'whole': lambda: measure(n, [wholeGrid()])[1],
            'tenth': lambda: measure(n, [fluid('native', tenthBox)])[1], 'floor': lambda: floor(builtEngine(), n)}


# The sizes are interleaved too: this machine's speed drifts over minutes, and the flatness over N
# compares sizes that were measured in the same stretch of time.
runs = {n: runsFor(n) for n in sizes}
best = {n: {k: float('inf') for k in runs[n]} for n in sizes}
for _ in range(REPEATS):
    for n in sizes:
        for k, run in runs[n].items():
            if only and k not in only.split(',') + ['floor']:  # the floor always
                best[n][k] = float('nan')
                continue
            if k == 'python' and best[n][k] < float('inf'):
                continue  # 100x slower and far from the noise: once is enough
            best[n][k] = min(best[n][k], run())
rows = [(n,) + tuple(best[n][k] for k in ('bare', 'hydro', 'native', 'python', 'floor', 'run', 'tall', 'whole', 'tenth', 'interval10'))
        for n in sizes]

print('\nns per particle-step (engine alone, from Engine.execTime; bare = whole DEM step without a fluid engine)')
header = ('N', 'bare DEM', 'HydroForce', 'SFE native', 'SFE python', 'native floor', 'native/Hydro', 'native/bare',
          'python/native', 'native O.run', 'tall', 'tall whole', 'tall/compact', 'whole/compact', '1/10 inside',
          'interval 10', 'int10/Hydro')
print(' | '.join(f'{h:>12}' for h in header))
for n, bare, hydro, sn, sp, fl, sr, st, sw, s10, si in rows:
    cells = (n, bare, hydro, sn, sp, fl, sn / hydro, sn / bare, sp / sn, sr, st, sw, st / sn, sw / sn, s10, si, si / hydro)
    print(' | '.join(f'{c:>12.2f}' if i in (6, 7, 8, 12, 13, 16) else f'{c:>12.0f}' for i, c in enumerate(cells)))
spread = lambda column: max(r[column] for r in rows) / min(r[column] for r in rows)
print(f"\nspread over N (largest / smallest ns per particle-step): SFE native {spread(3):.2f}, interval 10 {spread(10):.2f}, "
      f"floor {spread(5):.2f}, HydroForce {spread(2):.2f}")
