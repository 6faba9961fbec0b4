# The engine under yade.mpy: wall time per step and communication per field update for np = 1, 2
# and 3 on one fixed scene, and a weak-scaling estimate for 64 ranks from the measured messages.
# On a 2-core machine np = 3 is oversubscribed, so this shows overhead, not speed-up.
# Run with:  yade -n -x scripts/bench_mpi.py [N]       (N spheres, default 6000; about 2 minutes)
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

if CHILD:
    from yade import mpy as mp
    from yade import utils, wrapper

    import simplifiedfluid as sf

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
                                     fluidViscosity=1e-6, cellSizeRelative=2, buoyancy='pressureGradient', label='fluid')
    O.engines = [wrapper.ForceResetter(),
                 wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()], label='collider'),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                         [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0, label='newton')]
    O.dt = 1e-5
    mp.mpirun(5, NP)  # warm-up: split, grid, first collision
    engine = next(e for e in O.engines if isinstance(e, sf.SimplifiedFluidEngine))
    reducer = engine._mpi.reducer if engine._mpi else None
    if reducer:
        reducer.calls = reducer.values = 0
        reducer.seconds = 0.0
    start = time.perf_counter()
    mp.mpirun(STEPS, NP)
    wall = (time.perf_counter() - start) / STEPS
    result = {'rank': mp.rank or 0, 'wall': wall, 'groupSize': engine.groupSize, 'gridCells': int(math.prod(engine.gridShape)),
              'block': engine._model.storedBlock(), 'levels': engine.gridShape[2],
              'calls': reducer.calls if reducer else 0, 'values': reducer.values if reducer else 0,
              'seconds': reducer.seconds if reducer else 0.0}
    with open(os.path.join(OUT, f'np{NP}_rank{mp.rank or 0}.json'), 'w') as f:
        json.dump(result, f)
    if NP > 1:
        mp.comm.Barrier()
        if mp.rank == 0:
            mp.disconnect()
else:
    out = tempfile.mkdtemp(prefix='sfe-bench-mpi-')
    env = dict(os.environ, SFE_BENCH_MPI_CHILD='1', SFE_BENCH_MPI_OUT=out, OMPI_ALLOW_RUN_AS_ROOT='1',
               OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1', OMPI_MCA_rmaps_base_oversubscribe='1')
    rows = {}
    for np_ in (1, 2, 3):
        run = subprocess.run(['yade', '-n', '-j1', '-x', os.path.abspath(sys.argv[0]), str(N)], env=dict(env, SFE_BENCH_MPI_NP=str(np_)),
                             capture_output=True, text=True, timeout=1200)
        if run.returncode or not os.path.exists(os.path.join(out, f'np{np_}_rank0.json')):
            sys.exit(f'np={np_} failed:\n{run.stdout[-2000:]}{run.stderr[-2000:]}')
        rows[np_] = [json.load(open(os.path.join(out, f'np{np_}_rank{r}.json'))) for r in range(np_)]
    print(f'\n{N} spheres, {STEPS} steps, field update every step (fieldUpdateInterval=1), buoyancy=pressureGradient')
    print(f"{'np':>3} | {'wall/step [ms]':>14} | {'reductions/step':>15} | {'doubles/step':>12} | {'comm/step [ms]':>14} | {'comm share':>10}")
    for np_, ranks in rows.items():
        wall = max(r['wall'] for r in ranks)
        calls = max(r['calls'] for r in ranks) / STEPS
        values = max(r['values'] for r in ranks) / STEPS
        comm = max(r['seconds'] for r in ranks) / STEPS
        print(f'{np_:>3} | {wall * 1e3:14.2f} | {calls:15.1f} | {values:12.0f} | {comm * 1e3:14.3f} | {comm / wall * 100:9.1f}%')
    ranks3 = rows[3]
    block = ranks3[0]['block']
    blockCells = math.prod(h - l + 1 for l, h in zip(*block))
    values3 = max(r['values'] for r in ranks3) / STEPS
    comm3 = max(r['seconds'] for r in ranks3) / STEPS
    # Weak scaling to 64 ranks (63 workers) with the same particles per worker: the stored block, and
    # with it each field update's message, grows with the workers; a ring allreduce moves about
    # 2 (P - 1) / P of the message per rank, in about 2 log2 P latency steps.
    perWorkerCells = blockCells / 2
    message64 = values3 * 63 / 2
    bytes3, bytes64 = 8 * values3, 8 * message64
    print(f'\nstored block at np=3: {blockCells} cells of {ranks3[0]["gridCells"]}; {values3:.0f} doubles reduced per step')
    print('comm/step is the time inside the reductions, waiting for the slowest rank included (here mostly waiting).')
    # On paper, with a ring allreduce (about 2 log2 P latencies and 2 (P - 1) / P of the message per
    # rank) on an assumed cluster network: 2 us latency, 5 GB/s.
    latency, bandwidth, P = 2e-6, 5e9, 64
    calls3 = max(r['calls'] for r in ranks3) / STEPS
    estimate = lambda doubles, p: calls3 * 2 * math.log2(p) * latency + 2 * (p - 1) / p * 8 * doubles / bandwidth
    print(f'weak-scaling estimate for {P} ranks (same spheres per worker; the block, and so the message, grows with the workers):')
    print(f'  {message64:.0f} doubles ({bytes64 / 1e6:.2f} MB) per step against {values3:.0f} ({bytes3 / 1e6:.3f} MB) at np=3, '
          f'{message64 / values3:.0f}x; with 2 us latency and 5 GB/s: {estimate(message64, P) * 1e3:.2f} ms per step '
          f'(np=3 on that network: {estimate(values3, 3) * 1e3:.3f} ms).')
    print('  The reduction is global over the stored block, not bounded by a halo: see doc/user-guide.md, "YADE\'s MPI mode".')
