# Cost of SimplifiedFluidEngine next to the bare DEM step and YADE's own HydroForceEngine, on the
# same loose cloud of spheres, all measured side by side in this one run.
# Run with:  yade -n -j2 -x scripts/bench_step.py [N ...]      (default N = 10 1000 10000 100000)
#            yade -n -j1 -x scripts/bench_step.py --only native,hydro 100000   (some columns only;
#            run with -j1 and -j2 for the OpenMP speed-up; the others print as nan)
# Two figures for each engine, both the minimum over interleaved repeats:
#   - wall: the wall time an engine adds to a step, against the bare step of the same repeat, with
#     the steps driven by a loop of O.step() ("step") and by O.run(n, True) ("run"). Under O.run a
#     Python engine also pays for a new Python thread state at every GIL acquisition.
#   - own: the engine's Engine.execTime per particle-step (O.timingEnabled), loop of O.step().
# Configurations: "native" is the engine with its defaults; "interval 10" has fieldUpdateInterval=10;
# "python" the Python bridge; "floor" the native bridge alone (state read and a zero force, run by
# YADE's loop natively); "tall" the same particles in a region 20 times taller, stored on the
# occupied block and on the whole grid ("tall whole"); "1/10 inside" a region holding the bottom
# tenth of the cloud.
import random
import sys
import time

from yade import O, utils
from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, FrictMat, HydroForceEngine, InsertionSortCollider,
                          InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.benchmarking import floorEngine, setWholeGrid

RADIUS, SOLID_FRACTION, TALL = 0.001, 0.05, 20
REPEATS = 5  # each configuration of each N is measured this many times, interleaved; the minimum is kept
# Steps per measurement: about 2e6 particle-steps, so that a small N is timed over as long as a large
# one, between 20 and 20 000 steps.
steps = lambda n: max(20, min(20000, int(2e6 / n)))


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


def measure(n, extra, drive):
    """(wall us per step, the extra engine's own ns per particle-step) with the steps driven by drive."""
    O.loadTmp(f'cloud{n}')
    O.engines = demEngines(extra)
    O.run(2, True)  # warm-up: grid build, group, collider, the engine's patch
    count = steps(n)
    timed = drive == 'step'
    O.timingEnabled = timed
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    start = time.perf_counter()
    if drive == 'run':
        O.run(count, True)
    else:
        for _ in range(count):
            O.step()
    wall = (time.perf_counter() - start) / count * 1e6
    O.timingEnabled = False
    return wall, (extra[0].execTime / count / n if extra and timed else float('nan'))


only = next((a.split('=', 1)[1] if '=' in a else sys.argv[sys.argv.index(a) + 1] for a in sys.argv[1:] if a.startswith('--only')), None)
sizes = [int(float(a)) for a in sys.argv[1:] if a[0].isdigit() and a != only] or [10, 1000, 10000, 100000]
floors = []  # what the floor engines need while they step


def runsFor(n):
    """The configurations of one N: key -> (engines to add, the drives measured)."""
    region = buildCloud(n)
    tallBox = (region[0], (region[1][0], region[1][1], TALL * region[1][2]))
    tenthBox = (region[0], (region[1][0], region[1][1], 0.1 * region[1][2]))
    fluid = lambda bridge='native', box=region, **kw: SimplifiedFluidEngine(region=box, fluidDensity=1000, fluidViscosity=1e-6,
                                                                              bridge=bridge, **kw)

    def floor():
        O.loadTmp(f'cloud{n}')
        engine = fluid()
        O.engines = [ForceResetter(), engine]
        O.step()  # grid and group
        runner, kept = floorEngine(engine)
        floors[:] = [engine, kept]
        return [runner]

    def wholeGrid():
        e = fluid(box=tallBox)
        setWholeGrid(e)
        return [e]

    both, step = ('step', 'run'), ('step',)
    return {'hydro': (lambda: [hydroEngine(n, region)], both), 'native': (lambda: [fluid()], both),
            'interval10': (lambda: [fluid(fieldUpdateInterval=10)], both), 'python': (lambda: [fluid('python')], step),
            'floor': (floor, step), 'tall': (lambda: [fluid(box=tallBox)], step), 'whole': (wholeGrid, step),
            'tenth': (lambda: [fluid(box=tenthBox)], step)}


# The sizes are interleaved too: this machine's speed drifts over minutes, and the flatness over N
# compares sizes that were measured in the same stretch of time.
runs = {n: runsFor(n) for n in sizes}
nan = float('nan')
bare = {(n, d): float('inf') for n in sizes for d in ('step', 'run')}
added = {(n, k, d): nan for n in sizes for k, (_, drives) in runs[n].items() for d in ('step', 'run')}
own = {(n, k): nan for n in sizes for k in runs[n]}
for repeat in range(REPEATS):
    for n in sizes:
        for drive in ('step', 'run'):
            bareNow = measure(n, [], drive)[0]
            bare[n, drive] = min(bare[n, drive], bareNow)
            for k, (make, drives) in runs[n].items():
                if drive not in drives or (only and k not in only.split(',') + ['floor']):  # the floor always
                    continue
                if k == 'python' and repeat:
                    continue  # far slower, and far from the noise: once is enough
                wall, mine = measure(n, make(), drive)
                # Against the bare step of the same repeat: minima of different repeats can fall minutes apart.
                added[n, k, drive] = min(added[n, k, drive], wall - bareNow) if added[n, k, drive] == added[n, k, drive] else wall - bareNow
                if drive == 'step':
                    own[n, k] = min(own[n, k], mine) if own[n, k] == own[n, k] else mine

print('\nWall time added to a step [us] (min of interleaved repeats, against the bare step of the same repeat)')
header = ('N', 'drive', 'bare step', 'HydroForce', 'SFE native', 'native/Hydro', 'interval 10', 'int10/Hydro', 'floor', 'python')
print(' | '.join(f'{h:>12}' for h in header))
for n in sizes:
    for drive in ('step', 'run'):
        h, e, i = added[n, 'hydro', drive], added[n, 'native', drive], added[n, 'interval10', drive]
        ratio = lambda a: a / h if h > 0 else nan
        cells = (n, drive, bare[n, drive], h, e, ratio(e), i, ratio(i), added[n, 'floor', drive], added[n, 'python', drive])
        print(' | '.join(f'{c:>12}' if isinstance(c, str) else f'{c:>12.2f}' if j in (5, 7) else f'{c:>12.1f}' for j, c in enumerate(cells)))

print('\nOwn time per particle-step [ns] (Engine.execTime, loop of O.step())')
header = ('N', 'HydroForce', 'SFE native', 'native/Hydro', 'python', 'python/native', 'floor', 'tall', 'tall whole', 'tall/compact',
          'whole/compact', '1/10 inside', 'interval 10', 'int10/Hydro')
print(' | '.join(f'{h:>12}' for h in header))
for n in sizes:
    o = lambda k: own[n, k]
    cells = (n, o('hydro'), o('native'), o('native') / o('hydro'), o('python'), o('python') / o('native'), o('floor'), o('tall'),
             o('whole'), o('tall') / o('native'), o('whole') / o('native'), o('tenth'), o('interval10'), o('interval10') / o('hydro'))
    print(' | '.join(f'{c:>12.2f}' if j in (3, 5, 9, 10, 13) else f'{c:>12.0f}' for j, c in enumerate(cells)))
large = [n for n in sizes if n >= 1000]
if len(large) > 1:
    spread = lambda k: max(own[n, k] for n in large) / min(own[n, k] for n in large)
    print(f"\nspread over N >= 1000 (largest / smallest own ns per particle-step): SFE native {spread('native'):.2f}, "
          f"interval 10 {spread('interval10'):.2f}, floor {spread('floor'):.2f}, HydroForce {spread('hydro'):.2f}")
