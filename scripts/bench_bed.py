# The engine's cost on a bed at rest with stock contact laws, next to the bare DEM step, all in
# this one run. The bed is a hexagonal packing of touching spheres, so every contact is active.
# Run with:  yade -n -j2 -x scripts/bench_bed.py [N] [--table doc/perf/bench_bed.md]      (default N = 50000;
#            the packing fills the box of N spheres at a solid fraction of 0.74, so it holds about 1.6 to 1.8 N)
# "added (wall)" is the smallest over the repeats of a whole step against the bare step of the same
# repeat, and "below noise" where it is within the bare step's own spread over the repeats;
# "engine/bare" is the engine's own Engine.execTime over the bare step, the steadier of the two on a
# noisy machine, and a difference of two own times within their spreads is said to be below noise. YADE's own HydroForceEngine, on every sphere with the fluid at rest, shows
# what native YADE code adds to the same step. The pressure model (flowModel='pressure') runs beside
# the level model, at every step and at fieldUpdateInterval=10. "DiFelice (eps interpolation)" reads
# the void fraction interpolated between the cells (fieldInterpolation='cell', voidFractionRefinement=1).
import sys
import time
import warnings

from yade import O, pack
from yade.wrapper import (Bo1_Sphere_Aabb, ForceResetter, FrictMat, InsertionSortCollider, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack,
                          NewtonIntegrator)

from simplifiedfluid import SimplifiedFluidEngine, SimplifiedFluidWarning
from simplifiedfluid.progress import Progress
from simplifiedfluid.benchmarking import Table, aboveNoise, floorEngine, hydroEngine, spreadOf, tableOption, writeFragment

n = int(float(sys.argv[1])) if len(sys.argv) > 1 and sys.argv[1][0].isdigit() else 50000
tablePath = tableOption(sys.argv)
STEPS, RADIUS = 50, 0.001
side = (n * (2 * RADIUS) ** 3 / 0.74 / 2) ** (1 / 3)  # a 1 x 1 x 2 column of touching spheres
O.materials.append(FrictMat(density=2500, young=1e7))
O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (side, side, 2 * side)), RADIUS, 0))
region = ((0, 0, 0), (side, side, 2 * side))
O.dt = 1e-6
O.saveTmp('bed')
print(f'{len(O.bodies)} spheres')


def measure(extra):
    """(wall time of a whole step, the extra engine's own time per step from Engine.execTime) [s]."""
    O.loadTmp('bed')
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])] \
        + extra + [NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.2)]
    for _ in range(2):
        O.step()
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    start = time.perf_counter()
    for _ in range(STEPS):
        O.step()
    wall = (time.perf_counter() - start) / STEPS
    O.timingEnabled = False
    return wall, (extra[0].execTime * 1e-9 / STEPS if extra else 0.0)


fluid = lambda **kw: SimplifiedFluidEngine(region=region, fluidDensity=1000, fluidViscosity=1e-6, **kw)
floors = []  # what the floor engines need while they step


def floor():
    """The bridge floor, run natively by YADE's loop: reads the group's state and adds a zero force."""
    O.loadTmp('bed')
    engine = fluid()
    O.engines = [ForceResetter(), engine]
    with warnings.catch_warnings():  # no integrator on purpose: the engine only sets up the floor's group and layout
        warnings.simplefilter('ignore', SimplifiedFluidWarning)
        O.step()
    runner, kept = floorEngine(engine)
    floors[:] = [engine, kept]
    return runner


configs = [('SchillerNaumann, field every step', lambda: fluid()),
           ('SchillerNaumann, fieldUpdateInterval=10', lambda: fluid(fieldUpdateInterval=10)),
           ("flowModel='pressure', every step", lambda: fluid(flowModel='pressure')),
           ("flowModel='pressure', fieldUpdateInterval=10", lambda: fluid(flowModel='pressure', fieldUpdateInterval=10)),
           ('constCd (no Re), every step', lambda: fluid(dragLaw='constCd', Cd=0.44)),
           ('DiFelice (eps interpolation), every step', lambda: fluid(dragLaw='DiFelice', fieldInterpolation='cell', voidFractionRefinement=1)),
           ('bridge floor: state read + zero force', floor),
           ("YADE's HydroForceEngine (C++), fluid at rest", lambda: hydroEngine(len(O.bodies), region))]
REPEATS = 5  # interleaved; the minimum of each is kept
BUSY_SPREAD = 0.6  # beyond this machine's own drift (up to 1.6 times, doc/performance.md): something else was running
bares, wall, added, owns = [], {}, {}, {}
progress = Progress('bench_bed', REPEATS)
for repeat in range(REPEATS):
    bareNow = measure([])[0]
    bares.append(bareNow)
    for name, make in configs:
        w, e = measure([make()])
        a = w / bareNow - 1  # against the bare step of the same repeat: minima of different repeats can fall minutes apart
        wall[name], added[name] = min(wall.get(name, w), w), min(added.get(name, a), a)
        owns.setdefault(name, []).append(e)
    progress.done(f'repeat {repeat + 1}, {len(configs) + 1} configurations')
bare, bareSpread = min(bares), spreadOf(bares) / min(bares)
own = {name: min(times) for name, times in owns.items()}
table = Table(f'Settled bed of {len(O.bodies)} spheres: bare step {bare * 1e3:.2f} ms ({bare / len(O.bodies) * 1e9:.0f} ns per particle), '
              f'its spread over the repeats {bareSpread * 100:.1f}% ("below noise": an added time within it)',
              ('engine', 'step [ms]', 'added (wall)', 'engine/bare'))
for name, _ in configs:
    table.add(name, f'{wall[name] * 1e3:.2f}', f'{added[name] * 100:.1f}%' if aboveNoise(added[name], bareSpread) else 'below noise',
              f'{own[name] / bare * 100:.1f}%')
print(table.text())


def ownAbove(name, reference):
    """name's own time above reference's, in % of the bare step, or 'below noise' within their spreads."""
    difference, spread = (own[name] - own[reference]) / bare, max(spreadOf(owns[name]), spreadOf(owns[reference])) / bare
    return (f'{difference * 100:.1f}% of the bare step' if aboveNoise(difference, spread) else
            f"below noise (the own times' spread is {spread * 100:.1f}% of the bare step)")


FLOOR, INTERVAL10 = 'bridge floor: state read + zero force', 'SchillerNaumann, fieldUpdateInterval=10'
PRESSURE10 = "flowModel='pressure', fieldUpdateInterval=10"
note = (f"With fieldUpdateInterval=10 the engine's own time above the floor is {ownAbove(INTERVAL10, FLOOR)}; "
        f"the floor is {own[FLOOR] / bare * 100:.1f}%.")
pressureNote = f"At fieldUpdateInterval=10 the pressure model's own time above the level model's is {ownAbove(PRESSURE10, INTERVAL10)}."
notes = [note, pressureNote]
if bareSpread > BUSY_SPREAD:
    notes.append(f"The bare step varied by {bareSpread * 100:.0f}% over the repeats, more than {BUSY_SPREAD * 100:.0f}%: the machine was busy, "
                 "so the wall figures say little. The own times (engine/bare) are steadier; run again on a quiet machine.")
print('\n'.join(notes))
if tablePath:
    writeFragment(tablePath, 'yade -n -j2 -x scripts/bench_bed.py' + (f' {n}' if n != 50000 else ''), [table], notes)
