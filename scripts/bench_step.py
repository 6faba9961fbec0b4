# Cost of SimplifiedFluidEngine next to the bare DEM step and YADE's own HydroForceEngine, on the
# same loose cloud of spheres, all measured side by side in this one run.
# Run with:  yade -n -j2 -x scripts/bench_step.py [N ...] [--table doc/perf/bench_step.md]   (default N = 10 1000 10000 100000;
#            --table also writes the tables for doc/performance.md, see scripts/make_performance.py)
#            yade -n -j1 -x scripts/bench_step.py --only native,hydro 100000   (some columns only;
#            run with -j1 and -j2 for the OpenMP speed-up; the others print as nan)
# Two figures for each engine, both the minimum over interleaved repeats:
#   - wall: the wall time an engine adds to a step, the engine's minimum less the bare step's, with
#     the steps driven by a loop of O.step() ("step") and by O.run(n, True) ("run"). Under O.run a
#     Python engine also pays for a new Python thread state at every GIL acquisition. YADE's own
#     ForceEngine adding a zero force to every body shows what any engine that adds forces costs
#     YADE (its force container is summed over the threads once any force was added).
#   - own: the engine's Engine.execTime per particle-step (O.timingEnabled), loop of O.step().
# Configurations: "native" is the engine with its defaults; "native over one force" is what the
# engine adds to a step where YADE already sums forces (a ForceEngine on one body, as contacts make
# it in most scenes), which leaves out YADE's summing of the force container; "interval 10" has fieldUpdateInterval=10;
# "pressure" and "pressure 10" are flowModel='pressure' at intervals 1 and 10, against the level
# model's "native" and "interval 10"; "python" the Python bridge; "floor" the native bridge alone (state read and a zero force, run by
# YADE's loop natively); "function" the same with the state read through getStateValuesFromIds
# instead of the learned layout (the A/B of the layout read); "tall" the same particles in a region 20 times taller, stored on the
# occupied block and on the whole grid ("tall whole"); "1/10 inside" a region holding the bottom
# tenth of the cloud; "periodic" and "pressure periodic" the same cloud in a laterally periodic cell
# (O.periodic, the region spanning it across, positions wrapped), against "native" and "pressure";
# "cell" region='cell' in that cell (the whole cell, 1.25 times the cloud's height), and "stretching"
# the same with the cell stretched by a diagonal velGrad (the period read at each field update, and
# the grid rebuilt to it). The fields table: "trilinear" fieldInterpolation='trilinear', "hat
# binning" volumeFractionMethod='hat' and "smoothing 1" one smoothing pass, against "native";
# "continuous" DiFelice at cellSizeRelative 2 with fieldInterpolation='trilinear' and
# voidFractionRefinement=2 (what 'auto' chooses for DiFelice), against "DiFelice csr 2", the same
# with the cells' values (fieldInterpolation='cell', voidFractionRefinement=1). The cost
# table: two dilute clouds of about 13 and 50 cells a sphere, the engine against HydroForceEngine
# there and against itself visiting every cell ("every cell"); and volumeFractionMethod='overlap'
# against 'centroid' at cellSizeRelative 5, 3 and 2. The pressure table: flowModel='pressure' with
# the field every step at cellSizeRelative 5, 3 and 2, pressureSolver 'auto', 'GAMG' and 'IC', against the
# level model's "centroid" at the same cells.
import sys
import time

from yade import O
from yade.minieigenHP import Matrix3
from yade.wrapper import ForceEngine, ForceResetter, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine
from simplifiedfluid.progress import Progress
from simplifiedfluid.benchmarking import (CLOUD_RADIUS, Table, demEngines, floorEngine, heapInUse, hydroEngine, looseCloud, looseCloudBox,
                                          readStateThroughFunction, setWholeGrid, spreadOf, aboveNoise, tableOption, visitEveryCell,
                                          writeFragment)

TALL = 20
# From a million spheres the step has no collider and no contacts: the collider's first sweep along
# the column compares each sphere's bounds with those of thousands of others (about 1e10 comparisons
# at 1e6), an hour on this machine. The engines' own times do not depend on it.
NO_CONTACTS_FROM = 1000000
REPEATS = 5  # each configuration of each N is measured this many times, interleaved; the minimum is kept
# Steps per measurement: about 2e6 particle-steps, so that a small N is timed over as long as a large
# one, between 20 and 20 000 steps.
steps = lambda n: max(20, min(20000, int(2e6 / n)))


# The dilute clouds: at the default cells of 5 diameters (1e-6 m^3), about 13 and 50 cells a sphere.
DILUTE = {'dilute13': 4.19e-3 / 13, 'dilute50': 4.19e-3 / 50}
built = set()  # the scenes saved so far, (scene, N)


def buildScene(scene, n):
    """Saves the scene of n spheres as O.saveTmp(f'{scene}{n}'), at its first use: the cloud, a
    dilute one, or the cloud in a laterally periodic cell ('periodic'; 'stretching' with a velGrad)."""
    if (scene, n) in built:
        return
    print(f'[bench_step] building the scene {scene!r} of N = {n}', file=sys.stderr, flush=True)
    if scene in DILUTE:
        looseCloud(O, n, solidFraction=DILUTE[scene])
    else:
        region = looseCloud(O, n)
        if scene != 'cloud':
            side, height = region[1][0], region[1][2]
            O.periodic = True  # periodic across, the cloud's region spanning the cell there; along z the cell is taller
            O.cell.hSize = Matrix3(side, 0, 0, 0, side, 0, 0, 0, 1.25 * height)
            if scene == 'stretching':
                O.cell.velGrad = Matrix3(1e-3, 0, 0, 0, 1e-3, 0, 0, 0, 0)
    O.saveTmp(f'{scene}{n}')
    built.add((scene, n))


SCENES = {'periodic': 'periodic', 'pressurePeriodic': 'periodic', 'cell': 'periodic', 'stretching': 'stretching',
          **{scene + kind: scene for scene in DILUTE for kind in ('', 'Every', 'Hydro')}}


def measure(n, extra, drive, scene='cloud'):
    """(wall us per step, the extra engine's own ns per particle-step, the heap it took in its warm-up
    [bytes]) with the steps driven by drive."""
    buildScene(scene, n)
    O.loadTmp(f'{scene}{n}')
    O.engines = demEngines(extra, contacts=n < NO_CONTACTS_FROM)
    heap = heapInUse()
    O.run(12, True)  # warm-up: grid build, group, collider, the engine's patch, the state layout learned once the bodies moved
    heap = heapInUse() - heap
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
    return wall, (extra[0].execTime / count / n if extra and timed else float('nan')), heap


only = next((a.split('=', 1)[1] if '=' in a else sys.argv[sys.argv.index(a) + 1] for a in sys.argv[1:] if a.startswith('--only')), None)
table = tableOption(sys.argv)
sizes = [int(float(a)) for a in sys.argv[1:] if a[0].isdigit() and a != only and a != table] or [10, 1000, 10000, 100000]
floors = []  # what the floor engines need while they step
diluteCells = {}  # (scene, N): the grid's cells a sphere
pressureCells = {}  # (cellSizeRelative, N): the grid's cells


def runsFor(n):
    """The configurations of one N: key -> (engines to add, the drives measured)."""
    region = looseCloudBox(n)
    tallBox = (region[0], (region[1][0], region[1][1], TALL * region[1][2]))
    tenthBox = (region[0], (region[1][0], region[1][1], 0.1 * region[1][2]))
    fluid = lambda bridge='native', box=region, **kw: SimplifiedFluidEngine(region=box, fluidDensity=1000, fluidViscosity=1e-6,
                                                                              bridge=bridge, **kw)

    def stepped(engine, throughLayout):
        """engine after 12 steps of its own on the cloud (grid, group, and the layout learned once
        the bodies moved), its state read through the layout or through the function."""
        buildScene('cloud', n)
        O.loadTmp(f'cloud{n}')
        O.engines = [ForceResetter(), engine, NewtonIntegrator(damping=0)]
        O.run(12, True)
        if not throughLayout:
            readStateThroughFunction(engine)
        return engine

    def floor(throughLayout=True):
        engine = stepped(fluid(), throughLayout)
        runner, kept = floorEngine(engine)
        floors[:] = [engine, kept]
        return [runner]

    def wholeGrid():
        e = fluid(box=tallBox)
        setWholeGrid(e)
        return [e]

    both, step = ('step', 'run'), ('step',)
    # YADE's periodic collider refuses a sphere whose bounding box spans half the cell: in a cell
    # narrower than about four diameters (N = 10) the periodic scenes are not measured ('-').
    periodic = step if region[1][0] > 8 * CLOUD_RADIUS else ()
    oneForce = lambda: ForceEngine(ids=[0], force=(0, 0, 0))  # a scene whose forces YADE sums anyway, as contacts make it
    return {'hydro': (lambda: [hydroEngine(n, region)], both), 'forceEngine': (lambda: [ForceEngine(ids=list(range(n)), force=(0, 0, 0))], both),
            'oneForce': (lambda: [oneForce()], both), 'oneForceNative': (lambda: [oneForce(), fluid()], both),
            'native': (lambda: [fluid()], both),
            'interval10': (lambda: [fluid(fieldUpdateInterval=10)], both), 'python': (lambda: [fluid('python')], step),
            'pressure': (lambda: [fluid(flowModel='pressure')], step),
            'pressure10': (lambda: [fluid(flowModel='pressure', fieldUpdateInterval=10)], both),
            'floor': (floor, step), 'floorFunction': (lambda: floor(False), step),
            'nativeFunction': (lambda: [stepped(fluid(), False)], step), 'tall': (lambda: [fluid(box=tallBox)], step), 'whole': (wholeGrid, step),
            'tenth': (lambda: [fluid(box=tenthBox)], step),
            'periodic': (lambda: [fluid()], periodic), 'pressurePeriodic': (lambda: [fluid(flowModel='pressure')], periodic),
            'cell': (lambda: [fluid(box='cell')], periodic), 'stretching': (lambda: [fluid(box='cell')], periodic),
            'trilinear': (lambda: [fluid(fieldInterpolation='trilinear')], step), 'hat': (lambda: [fluid(volumeFractionMethod='hat')], step),
            'smoothing': (lambda: [fluid(smoothing=1)], step), 'diFelice2': (lambda: [fluid(dragLaw='DiFelice', cellSizeRelative=2, fieldInterpolation='cell',
                                                                                      voidFractionRefinement=1)], step),
            'diFelice2Continuous': (lambda: [fluid(dragLaw='DiFelice', cellSizeRelative=2, fieldInterpolation='trilinear',
                                                   voidFractionRefinement=2)], step),
            **{f'{method}{csr}': ((lambda m=method, c=csr: [fluid(volumeFractionMethod=m, cellSizeRelative=c)]), step)
               for method in ('centroid', 'overlap') for csr in (5, 3, 2)},
            **{f'pressure{solver}{csr}': ((lambda s=solver, c=csr: [fluid(flowModel='pressure', pressureSolver=s, cellSizeRelative=c)]), step)
               for solver in ('auto', 'GAMG', 'IC') for csr in (5, 3, 2)},
            **{key: value for scene in DILUTE for key, value in diluteRuns(n, scene, fluid).items()}}


def diluteRuns(n, scene, fluid):
    """The dilute cloud `scene`: the engine skipping the empty cells, visiting every cell, and HydroForceEngine."""
    box = looseCloudBox(n, DILUTE[scene])

    def everyCell():
        e = fluid(box=box)
        visitEveryCell(e)
        return [e]
    return {scene: (lambda: [fluid(box=box)], ('step',)), scene + 'Every': (everyCell, ('step',)),
            scene + 'Hydro': (lambda: [hydroEngine(n, box)], ('step',))}


# The sizes are interleaved too: this machine's speed drifts over minutes, and the flatness over N
# compares sizes that were measured in the same stretch of time. A million spheres or more are
# measured twice, not five times, so that the run stays within minutes; each measurement prints a
# progress line, the first within a minute at any N.
runs = {n: runsFor(n) for n in sizes}
inf, nan = float('inf'), float('nan')
wall = {(n, k, d): inf for n in sizes for k in list(runs[n]) + ['bare'] for d in ('step', 'run')}
own = {(n, k): inf for n in sizes for k in runs[n]}
heap = {}  # (N, key): the least heap a warm-up took [bytes]
bareWalls = {(n, d): [] for n in sizes for d in ('step', 'run')}  # every repeat of the bare step: its spread is the noise
wanted = lambda k: not only or k in only.split(',') + ['floor', 'bare']  # the floor always
repeatsOf = lambda n: REPEATS if n < 1000000 else 2
plan = [(repeat, n, drive, k, make) for repeat in range(REPEATS) for n in sizes if repeat < repeatsOf(n) for drive in ('step', 'run')
        for k, (make, drives) in [('bare', (lambda: [], ('step', 'run')))] + list(runs[n].items())
        if drive in drives and wanted(k) and not (k == 'python' and repeat)]  # python: far slower, and far from the noise: once is enough
progress = Progress('bench_step', len(plan), weights=[n * (steps(n) + 40) for _, n, _, _, _ in plan])
for repeat, n, drive, k, make in plan:
    engines = make()
    w, mine, took = measure(n, engines, drive, SCENES.get(k, 'cloud'))
    if k in DILUTE:
        shape = engines[0].gridShape
        diluteCells[k, n] = shape[0] * shape[1] * shape[2] / n
    if k.startswith('pressureauto'):
        shape = engines[0].gridShape
        pressureCells[int(k[-1]), n] = shape[0] * shape[1] * shape[2]
    wall[n, k, drive] = min(wall[n, k, drive], w)
    if k == 'bare':
        bareWalls[n, drive].append(w)
    heap[n, k] = min(heap.get((n, k), inf), took)
    if drive == 'step' and k != 'bare':
        own[n, k] = min(own[n, k], mine)
    progress.done(f'repeat {repeat + 1}, N = {n}, {k} ({drive})')
# The added cost is the difference of the minima: each minimum is the least disturbed of its repeats.
added = {key: (w - wall[key[0], 'bare', key[2]] if w < inf else nan) for key, w in wall.items()}
bare = {(n, d): wall[n, 'bare', d] for n in sizes for d in ('step', 'run')}
own = {key: (v if v < inf else nan) for key, v in own.items()}

fmt = lambda v, digits=1: f'{v:.{digits}f}' if v == v and abs(v) < inf else '-'  # '-': not measured
# The bare step's own spread over its repeats (largest less smallest): an added wall time within it
# cannot be told from the noise, and is said so rather than printed as a figure.
noise = {key: spreadOf(ws) for key, ws in bareWalls.items()}
audible = lambda v, n, drive: aboveNoise(v, noise[n, drive])
fmtAdded = lambda v, n, drive: fmt(v) if v != v or audible(v, n, drive) else 'below noise'
wallTable = Table('Wall time added to a step [us] (the minimum over interleaved repeats less the bare step\'s minimum; "below noise": '
                  'within the bare step\'s spread over its repeats, in the column "bare spread")',
                  ('N', 'drive', 'bare step', 'bare spread', 'ForceEngine', 'HydroForce', 'SFE native', 'native/Hydro', 'native over one force', 'interval 10',
                   'int10/Hydro', 'pressure 10', 'p10/int10', 'floor', 'python'))
for n in sizes:
    for drive in ('step', 'run'):
        h, e, i, p = added[n, 'hydro', drive], added[n, 'native', drive], added[n, 'interval10', drive], added[n, 'pressure10', drive]
        # A ratio of two added times only where both stand out of the noise.
        ratio = lambda a, b: a / b if audible(a, n, drive) and audible(b, n, drive) else nan
        overOneForce = wall[n, 'oneForceNative', drive] - wall[n, 'oneForce', drive]
        overOneForce = overOneForce if overOneForce == overOneForce and abs(overOneForce) < inf else nan
        shown = lambda v: fmtAdded(v, n, drive)
        wallTable.add(str(n), drive, fmt(bare[n, drive]), fmt(noise[n, drive]), shown(added[n, 'forceEngine', drive]), shown(h), shown(e),
                      fmt(ratio(e, h), 2), shown(overOneForce), shown(i), fmt(ratio(i, h), 2), shown(p), fmt(ratio(p, i), 2),
                      shown(added[n, 'floor', drive]), shown(added[n, 'python', drive]))
ownTable = Table('Own time per particle-step [ns] (Engine.execTime, loop of O.step())',
                 ('N', 'HydroForce', 'SFE native', 'native/Hydro', 'python', 'python/native', 'floor', 'floor, function', 'floor/function',
                  'native, function', 'native/function', 'tall', 'tall whole',
                  'tall/compact', 'whole/compact', '1/10 inside', 'interval 10', 'int10/Hydro', 'pressure', 'pressure/native',
                  'pressure 10', 'p10/int10', 'periodic', 'periodic/native', 'pressure periodic', 'pp/pressure', 'cell',
                  'stretching', 'stretching/cell'))
for n in sizes:
    o = lambda k: own[n, k]
    ownTable.add(str(n), fmt(o('hydro'), 0), fmt(o('native'), 0), fmt(o('native') / o('hydro'), 2), fmt(o('python'), 0),
                 fmt(o('python') / o('native'), 2), fmt(o('floor'), 0), fmt(o('floorFunction'), 0), fmt(o('floor') / o('floorFunction'), 2),
                 fmt(o('nativeFunction'), 0), fmt(o('native') / o('nativeFunction'), 2), fmt(o('tall'), 0), fmt(o('whole'), 0),
                 fmt(o('tall') / o('native'), 2), fmt(o('whole') / o('native'), 2), fmt(o('tenth'), 0), fmt(o('interval10'), 0),
                 fmt(o('interval10') / o('hydro'), 2), fmt(o('pressure'), 0), fmt(o('pressure') / o('native'), 2), fmt(o('pressure10'), 0),
                 fmt(o('pressure10') / o('interval10'), 2), fmt(o('periodic'), 0), fmt(o('periodic') / o('native'), 2),
                 fmt(o('pressurePeriodic'), 0), fmt(o('pressurePeriodic') / o('pressure'), 2), fmt(o('cell'), 0),
                 fmt(o('stretching'), 0), fmt(o('stretching') / o('cell'), 2))
fieldsTable = Table('Own time per particle-step [ns] of what a particle sees of the fields (section 5 of doc/model.md)',
                    ('N', 'SFE native', 'trilinear', 'trilinear/native', 'hat binning', 'hat/native', 'smoothing 1', 'smoothing/native',
                     'DiFelice csr 2', 'continuous', 'continuous/DiFelice'))
for n in sizes:
    o = lambda k: own[n, k]
    fieldsTable.add(str(n), fmt(o('native'), 0), fmt(o('trilinear'), 0), fmt(o('trilinear') / o('native'), 2), fmt(o('hat'), 0),
                    fmt(o('hat') / o('native'), 2), fmt(o('smoothing'), 0), fmt(o('smoothing') / o('native'), 2), fmt(o('diFelice2'), 0),
                    fmt(o('diFelice2Continuous'), 0), fmt(o('diFelice2Continuous') / o('diFelice2'), 2))
costTable = Table('Own time per particle-step [ns] where the cells outnumber the spheres, and of overlap binning (doc/performance.md)',
                  ('N', 'cells a sphere', 'HydroForce', 'SFE', 'SFE/Hydro', 'every cell', 'SFE/every cell', 'cells a sphere', 'HydroForce',
                   'SFE', 'SFE/Hydro', 'every cell', 'SFE/every cell', 'overlap/centroid csr 5', 'csr 3', 'csr 2'))
for n in sizes:
    o = lambda k: own[n, k]
    row = [str(n)]
    for scene in DILUTE:
        cells = diluteCells.get((scene, n), nan)
        row += [fmt(cells, 1), fmt(o(scene + 'Hydro'), 0), fmt(o(scene), 0), fmt(o(scene) / o(scene + 'Hydro'), 2), fmt(o(scene + 'Every'), 0),
                fmt(o(scene) / o(scene + 'Every'), 2)]
    row += [fmt(o(f'overlap{csr}') / o(f'centroid{csr}'), 2) for csr in (5, 3, 2)]
    costTable.add(*row)
pressureTable = Table('Own time per particle-step [ns] of the pressure model, field every step, against the level model at the same cells '
                      '(auto: IC below 2 000 unknowns, GMG from there)',
                      ('N', 'csr', 'cells', 'level', 'pressure (auto)', 'auto/level', 'pressure (GAMG)', 'GAMG/level', 'pressure (IC)', 'IC/level',
                       'auto/GAMG', 'auto/IC'))
for n in sizes:
    o = lambda k: own[n, k]
    for csr in (5, 3, 2):
        a, gamg, ic, level = o(f'pressureauto{csr}'), o(f'pressureGAMG{csr}'), o(f'pressureIC{csr}'), o(f'centroid{csr}')
        pressureTable.add(str(n), str(csr), fmt(pressureCells.get((csr, n), nan), 0), fmt(level, 0), fmt(a, 0), fmt(a / level, 2), fmt(gamg, 0),
                          fmt(gamg / level, 2), fmt(ic, 0), fmt(ic / level, 2), fmt(a / gamg, 2), fmt(a / ic, 2))
memoryTable = Table('Own time per particle-step [ns] and the heap an engine takes in its first 12 steps [bytes a sphere] (less the bare step\'s)',
                    ('N', 'HydroForce', 'SFE native', 'native/Hydro', 'HydroForce heap', 'SFE heap'))
for n in sizes:
    o = lambda k: own[n, k]
    # below a byte a sphere, the difference is the heap's noise: 0; below the bare step's own (an
    # engine that took less than nothing), the heap's noise too, said so
    heapOf = lambda k: (lambda b: 0.0 if abs(b) < 1 else b)((heap[n, k] - heap[n, 'bare']) / n) if (n, k) in heap and (n, 'bare') in heap else nan
    fmtHeap = lambda b: 'below noise' if b < 0 else fmt(b, 0)
    memoryTable.add(str(n), fmt(o('hydro'), 0), fmt(o('native'), 0), fmt(o('native') / o('hydro'), 2), fmtHeap(heapOf('hydro')),
                    fmtHeap(heapOf('native')))
print(wallTable.text())
print(ownTable.text())
print(memoryTable.text())
print(fieldsTable.text())
print(costTable.text())
print(pressureTable.text())
notes = []
large = [n for n in sizes if n >= 1000]
if len(large) > 1:
    spread = lambda k: max(own[n, k] for n in large) / min(own[n, k] for n in large)
    notes.append(f"Spread over N >= 1000 (largest / smallest own ns per particle-step): SFE native {spread('native'):.2f}, "
                 f"interval 10 {spread('interval10'):.2f}, floor {spread('floor'):.2f}, HydroForce {spread('hydro'):.2f}.")
    print('\n' + notes[-1])
if table:
    # With --only, the tables that hold a measured configuration (the first two are the full run's).
    keysOf = {id(ownTable): [], id(wallTable): [], id(memoryTable): ['native', 'hydro'],
              id(costTable): [k for k in runs[sizes[0]] if k.startswith(('dilute', 'centroid', 'overlap'))],
              id(pressureTable): [k for k in runs[sizes[0]] if k.startswith(('pressureauto', 'pressureGAMG', 'pressureIC'))],
              id(fieldsTable): ['trilinear', 'hat', 'smoothing', 'diFelice2', 'diFelice2Continuous']}
    tables = [t for t in (ownTable, wallTable, memoryTable, fieldsTable, costTable, pressureTable)
              if not only or any(k in only.split(',') for k in keysOf[id(t)])]
    command = 'yade -n -j2 -x scripts/bench_step.py ' + (f'--only {only} ' if only else '') + ' '.join(map(str, sizes))
    writeFragment(table, command, tables, notes)
