# The engine under yade.mpy: wall time per step and communication per field update for np = 1, 2
# and 3 on one fixed scene, and a weak-scaling estimate for 64 ranks from the measured messages.
# On a 2-core machine np = 3 is oversubscribed, so this shows overhead, not speed-up.
# Run with:  yade -n -x scripts/bench_mpi.py [N] [--flow-model pressure]   (N spheres, default 6000; about 2 minutes)
#   The pressure model stores the whole grid on every rank and exchanges its cell sums between every
#   pair of ranks: its messages, printed here, grow with the grid and the square of the ranks.
# (it runs itself once per np in a child `yade`, with OpenMPI's root and oversubscription settings)
import json
import math
import os
import subprocess
import sys
import tempfile
import time

CHILD = os.environ.get('SFE_BENCH_MPI_CHILD')
N = int(float(next((a for a in sys.argv[1:] if a[0].isdigit()), 6000)))  # yade -x: argv[0] is this script
STEPS = 100
FLOW = 'pressure' if '--flow-model' in sys.argv and sys.argv[sys.argv.index('--flow-model') + 1] == 'pressure' else 'level'

if CHILD:
    from yade import mpy as mp
    from yade import utils, wrapper

    import simplifiedfluid as sf
    from simplifiedfluid.benchmarking import StepTimer, mpiReducer, storedBlock

    NP, OUT = int(os.environ['SFE_BENCH_MPI_NP']), os.environ['SFE_BENCH_MPI_OUT']
    side = round(N ** (1 / 3))
    spacing = 0.012
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    O.bodies.append(utils.wall(-1.0, axis=2))
    for i in range(side):
        for j in range(side):
            for k in range(N // (side * side)):
                b = utils.sphere((spacing * (i + 0.5), spacing * (j + 0.5), 0.05 + spacing * k), 0.004, material=mat)
                b.state.vel = (0, 0, -0.01 * ((i + j + k) % 3))
                if NP > 1:
                    b.subdomain = 1 + i * (NP - 1) // side
                O.bodies.append(b)
    width = spacing * side
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (width, width, 0.1 + spacing * N / side ** 2)), fluidDensity=1000,
                                     fluidViscosity=1e-6, cellSizeRelative=2, buoyancy='pressureGradient', flowModel=FLOW, label='fluid')
    O.engines = [wrapper.ForceResetter(),
                 wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()], label='collider'),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                         [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0, label='newton')]
    O.dt = 1e-5
    mp.mpirun(5, NP)  # warm-up: split, grid, first collision
    engine = next(sf.engineOf(e) for e in O.engines if sf.engineOf(e))
    reducer = mpiReducer(engine)
    if reducer:
        reducer.calls = reducer.values = reducer.haloValues = 0
        reducer.seconds = 0.0
    timer = StepTimer(engine)  # under yade.mpy every step of the engine is a full one
    start = time.perf_counter()
    mp.mpirun(STEPS, NP)
    wall = (time.perf_counter() - start) / STEPS
    engineTime = timer.seconds / STEPS
    result = {'rank': mp.rank or 0, 'wall': wall, 'engine': engineTime, 'groupSize': engine.groupSize, 'gridCells': int(math.prod(engine.gridShape)),
              'block': storedBlock(engine), 'levels': engine.gridShape[2],
              'calls': reducer.calls if reducer else 0, 'values': reducer.values if reducer else 0,
              'halo': reducer.haloValues if reducer else 0,
              'seconds': reducer.seconds if reducer else 0.0}
    with open(os.path.join(OUT, f'np{NP}_rank{mp.rank or 0}.json'), 'w') as f:
        json.dump(result, f)
    if NP > 1:
        mp.comm.Barrier()
        if mp.rank == 0:
            mp.disconnect()
else:
    from simplifiedfluid.progress import Progress

    out = tempfile.mkdtemp(prefix='sfe-bench-mpi-')
    env = dict(os.environ, SFE_BENCH_MPI_CHILD='1', SFE_BENCH_MPI_OUT=out, OMPI_ALLOW_RUN_AS_ROOT='1',
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMPI_MCA_rmaps_base_oversubscribe='1')
    rows = {}
    progress = Progress('bench_mpi', 3, weights=[1, 2, 3])  # a run costs about its rank count on 2 cores
    for np_ in (1, 2, 3):
        run = subprocess.run(['yade', '-n', '-j1', '-x', os.path.abspath(sys.argv[0]), str(N), '--flow-model', FLOW],
                             env=dict(env, SFE_BENCH_MPI_NP=str(np_)),
                             capture_output=True, text=True, timeout=1200)
        if run.returncode or not os.path.exists(os.path.join(out, f'np{np_}_rank0.json')):
            sys.exit(f'np={np_} failed:\n{run.stdout[-2000:]}{run.stderr[-2000:]}')
        rows[np_] = [json.load(open(os.path.join(out, f'np{np_}_rank{r}.json'))) for r in range(np_)]
        progress.done(f'np = {np_}')
    print(f'\n{N} spheres, {STEPS} steps, field update every step (fieldUpdateInterval=1), buoyancy=pressureGradient, flowModel={FLOW}')
    print(f"{'np':>3} | {'wall/step [ms]':>14} | {'engine/step [ms]':>16} | {'messages/step':>13} | {'halo doubles/step':>17} | "
          f"{'collective doubles/step':>23} | {'comm/step [ms]':>14} | {'comm share':>10}")
    for np_, ranks in rows.items():
        wall = max(r['wall'] for r in ranks)
        calls = max(r['calls'] for r in ranks) / STEPS
        halo = max(r['halo'] for r in ranks) / STEPS
        collective = max(r['values'] - r['halo'] for r in ranks) / STEPS
        comm = max(r['seconds'] for r in ranks) / STEPS
        engineTime = max(r['engine'] for r in ranks)
        print(f'{np_:>3} | {wall * 1e3:14.2f} | {engineTime * 1e3:16.2f} | {calls:13.1f} | {halo:17.0f} | {collective:23.0f} | {comm * 1e3:14.3f} | {comm / wall * 100:9.1f}%')
    ranks3 = rows[3]
    if FLOW == 'pressure':
        cells = ranks3[0]['gridCells']
        halo3 = max(r['halo'] for r in ranks3) / STEPS
        print(f'\nnp=3, the pressure model: every rank stores the whole grid, {cells} cells, and per step sends {halo3:.0f} doubles '
              f'({halo3 / cells:.1f} a cell of the grid: 4 of cell sums and 3 of drag to each of the 2 other ranks). This is the '
              'limit of its first distributed form: the messages grow with the grid and with the square of the ranks, and every '
              'rank solves the whole grid.')
        sys.exit(0)
    block = ranks3[1]['block']
    blockCells = math.prod(h - l + 1 for l, h in zip(*block))
    halo3 = max(r['halo'] for r in ranks3) / STEPS
    collective3 = max(r['values'] - r['halo'] for r in ranks3) / STEPS
    calls3 = max(r['calls'] for r in ranks3) / STEPS
    levels = ranks3[0]['levels']
    print(f'\nnp=3: a worker stores its own block, {blockCells} cells of {ranks3[0]["gridCells"]}, {levels} levels; per step a worker sends '
          f'{halo3:.0f} doubles on the halo (its overlap with the other worker) and takes part in {collective3:.0f} doubles of '
          'collectives (level totals, the blocks, the drag per level)')
    wholeCells = math.prod(h - l + 1 for l, h in zip(*rows[1][0]['block']))  # the serial run's block: all the spheres
    print(f'the serial run stores {wholeCells} cells; a reduction over that block, as before the halo exchange, would move '
          f'{4 * wholeCells} doubles per step for the cells alone: {4 * wholeCells / max(halo3, 1):.1f} times this halo')
    print('  Per rank, memory and the field update grow with its own block; at 64 ranks in slabs a worker would store about '
          f'{blockCells} cells, its slab and the ghost layers, whatever the grid.')
    print('engine/step is the engine\'s own wall time on the slowest rank, its messages included; comm/step is the time inside the '
          'messages, waiting for the slowest rank included (here mostly waiting: on 2 cores the ranks share the cores, and the '
          'rest of the wall time is the DEM step and mpy\'s own exchanges).')
    # Weak scaling, on paper, to 64 ranks (63 workers in slabs, the same spheres each): a worker's halo
    # is its overlap with its two neighbours, so it stays the same; the collectives carry a few
    # doubles per level (levels unchanged) plus 8 per rank for the blocks. Network assumed: 2 us
    # latency, 5 GB/s; an allreduce costs about 2 log2 P latencies and 2 (P - 1) / P of its message.
    latency, bandwidth, P = 2e-6, 5e9, 64
    allgather3, allgather64 = 8 * 3, 8 * P
    collective64 = collective3 - allgather3 + allgather64
    halo64 = 2 * halo3  # two neighbours instead of one
    collectiveCalls = calls3 - 1  # one of the messages is the halo exchange
    estimate = lambda halo, collective, p: (latency + 8 * halo / bandwidth) + collectiveCalls * 2 * math.log2(p) * latency \
        + 2 * (p - 1) / p * 8 * collective / bandwidth
    print(f'weak-scaling estimate for {P} ranks (63 workers in slabs, same spheres per worker):')
    print(f'  halo {halo64:.0f} doubles per worker and step (2 neighbours; {halo3:.0f} at np=3), collectives {collective64:.0f} '
          f'doubles ({collective3:.0f} at np=3); with 2 us latency and 5 GB/s: {estimate(halo64, collective64, P) * 1e3:.3f} ms per step '
          f'(np=3 on that network: {estimate(halo3, collective3, 3) * 1e3:.3f} ms).')
    print('  Neither grows with the grid: the halo with the overlap of neighbouring blocks, the collectives with the level count.')
