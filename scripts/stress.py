# The stress matrix at full size, as a pass/fail table with its figures. The test suite
# runs the same checks reduced (tests/python/test_stability.py, tests/cpp/test_stability.cpp).
# Run with:  yade -n -j2 -x scripts/stress.py [soakSteps]      (default 100000; about 10 minutes)
import math
import random
import sys
import time
import warnings

import numpy as np
from yade import O, pack, utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic
from simplifiedfluid.progress import Progress

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81
SOAK_STEPS = int(float(sys.argv[1])) if len(sys.argv) > 1 else 100000
rows = []


def report(check, figure, passed):
    rows.append((check, figure, 'pass' if passed else 'FAIL'))
    print(f'{check:<58} {figure:<44} {rows[-1][2]}', flush=True)


def integrator():
    return wrapper.NewtonIntegrator(gravity=(0, 0, -G), damping=0)


def settle(integration, x, d):
    """Settling speed error after reaching steady state at dt = x tau_p; (relative error, diverged)."""
    O.reset()
    slip = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G, buoyancy=False)
    tau = slip / G
    steps = max(30, int(15 / x))
    h = 5 * d
    height = 2 * G * (x * tau) ** 2 + 1.5 * steps * x * tau * slip + 10 * h
    O.bodies.append(utils.sphere((10 * h, 10 * h, height - 2 * h), d / 2, material=O.materials.append(wrapper.FrictMat(density=RHO_P))))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (20 * h, 20 * h, height)), fluidDensity=RHO_F, fluidViscosity=NU,
                                     dragIntegration=integration, verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid, integrator()]
    O.dt = x * tau
    O.run(steps, True)
    v = -O.bodies[0].state.vel[2]
    return abs(v - slip) / slip


def timeStepMatrix():
    for x in (0.01, 0.03, 0.1, 0.3, 1, 3, 10, 30, 100):
        error = settle('implicit', x, 1e-4)
        report(f'implicit drag, dt/tau_p = {x:g}', f'terminal velocity error {error:.1e}', error < 1e-3)
    for x in (0.1, 0.5, 0.9):
        error = settle('explicit', x, 1e-4)
        report(f'explicit drag, dt/tau_p = {x:g}', f'terminal velocity error {error:.1e}', error < 1e-3)
    for x in (2.5, 3, 10):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            error = settle('explicit', x, 3e-5)
        warned = any('explicit drag oscillates' in str(w.message) for w in caught)
        report(f'explicit drag, dt/tau_p = {x:g} (should blow up)', f'warned {warned}, error after the run {error:.1e}',
               warned and error > 1)


def reynoldsMatrix():
    """Every law from Re = 1e-6 to 1e5: finite, positive, increasing with the slip, no jumps. With 10
    points a decade, F ~ Re^1 .. Re^2 gives neighbour ratios from 1.26 to 1.58."""
    for law in sf.dragLawNames():
        O.reset()
        d = 1e-3
        mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
        Re = np.logspace(-6, 5, 111)
        for k, re in enumerate(Re):
            b = utils.sphere((0.05 + 0.1 * (k % 10), 0.05 + 0.1 * (k // 10 % 10), 0.5), d / 2, material=mat)
            b.state.vel = (-re * NU / d, 0, 0)  # across the flow direction: no back-flow, w = -v exactly
            O.bodies.append(b)
        fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (1, 1, 1)), fluidDensity=RHO_F, fluidViscosity=NU, dragLaw=law,
                                         Cd=0.5 if law == 'constCd' else None, verbosity=0, cellSizeRelative=100,
                                         resistanceRatio=0)
        O.engines = [wrapper.ForceResetter(), fluid]
        O.dt = 1e-6
        O.step()
        F = np.array([fluid.dragForce(i)[0] for i in range(len(Re))])
        finite = np.isfinite(F).all() and (F > 0).all()
        ratio = F[1:] / F[:-1]
        report(f'{law}: Re 1e-6 .. 1e5 (111 points)', f'finite {finite}, neighbour ratio {ratio.min():.3f} .. {ratio.max():.3f}',
               finite and ratio.min() > 1.2 and ratio.max() < 1.6)


def packedBed():
    for verbosity in (0, 1, 2):
        O.reset()
        O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0), (0.05, 0.05, 0.05)), 0.0025, 0))
        for b in O.bodies:
            b.state.vel = (0, 0, 0.01 * (b.state.pos[0] - 0.025))
        fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.05, 0.05, 0.05)), fluidDensity=1000, fluidViscosity=1e-6,
                                         cellSizeRelative=2, volumeFractionThreshold=0.3, verbosity=verbosity)
        O.engines = [wrapper.ForceResetter(), fluid]
        O.dt = 1e-5
        outcome = 'ran'
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter('always')
            try:
                O.run(2, True)
            except RuntimeError as e:
                outcome = 'raised' if 'no open cell carrying fluid' in str(e) else f'other error: {e}'
        warned = any('no open cell' in str(w.message) for w in caught)
        expected = {0: ('ran', False), 1: ('ran', True), 2: ('raised', False)}[verbosity]
        finite = all(math.isfinite(c) for b in O.bodies for c in fluid.dragForce(b.id))
        report(f'packed bed, closed cells, verbosity={verbosity}', f'{outcome}, warned {warned}, '
               f'{fluid.assertionCounts.get("unbalancedLevel", 0)} unbalanced levels', (outcome, warned) == expected and finite)


def extremeGrids():
    cases = [('one cell', ((0, 0, 0), (0.1, 0.1, 0.1)), 0.01, 20, None),
             ('a single level', ((0, 0, 0), (1, 1, 0.05)), 0.01, 2, None),
             ('region thinner than a particle', ((0, 0, 0), (1, 1, 0.01)), 0.05, 1, None),
             ('8e6 - 1 cells (7 x 199 x 5743)', ((0, 0, 0), (0.875, 24.875, 717.875)), 0.0625, 1, None),
             ('8e6 + cells (refused)', ((0, 0, 0), (1.0, 125.0, 125.125)), 0.0625, 1, 'exceeds the limit')]
    for name, region, r, rel, error in cases:
        O.reset()
        (x0, y0, z0), (x1, y1, z1) = region
        for k in range(3):
            f = 0.25 + 0.25 * k
            O.bodies.append(utils.sphere((min(x1, 1) * f, min(y1, 1) * f, min(z1, 1) * f), r))
        fluid = sf.SimplifiedFluidEngine(region=region, fluidDensity=1000, fluidViscosity=1e-6, cellSizeRelative=rel,
                                         inflowVelocity=0.01, verbosity=1)
        O.engines = [wrapper.ForceResetter(), fluid]
        O.dt = 1e-5
        try:
            with warnings.catch_warnings():
                warnings.simplefilter('ignore')
                O.run(2, True)
            shape = fluid.gridShape
            finite = all(math.isfinite(c) for b in O.bodies for c in fluid.dragForce(b.id))
            residual = np.abs(fluid.levelResiduals()).max()
            report(f'grid: {name}', f'{shape}, residual {residual:.1e}', error is None and finite and residual < 1e-12)
        except RuntimeError as e:
            report(f'grid: {name}', 'refused with a message' if error and error in str(e) else str(e)[:44], bool(error and error in str(e)))


def randomScenes(count=1000):
    """Random radii, velocities, regions and options through the whole engine."""
    laws = sf.dragLawNames()
    bad, balanced, ran = 0, 0, 0
    start = time.perf_counter()
    for seed in range(count):
        rng = random.Random(seed)
        O.reset()
        lower = tuple(rng.uniform(-1, 1) for _ in range(3))
        size = tuple(rng.uniform(0.05, 0.5) for _ in range(3))
        upper = tuple(a + b for a, b in zip(lower, size))
        rMax = min(size) * rng.uniform(0.03, 0.2)
        mat = O.materials.append(wrapper.FrictMat(density=rng.uniform(500, 8000)))
        for _ in range(rng.randint(1, 120)):
            c = tuple(a - 0.1 * s + rng.uniform(0, 1.2) * s for a, s in zip(lower, size))
            b = utils.sphere(c, rMax * rng.uniform(0.2, 1), material=mat)
            b.state.vel = tuple(10 ** rng.uniform(-6, 1) * rng.uniform(-1, 1) for _ in range(3))
            O.bodies.append(b)
        law = rng.choice(laws)
        try:
            fluid = sf.SimplifiedFluidEngine(
                region=(lower, upper), fluidDensity=rng.uniform(0, 2000), fluidViscosity=rng.choice([0.0, 10 ** rng.uniform(-7, -2)]),
                dragLaw=law, Cd=rng.uniform(0.1, 2) if law == 'constCd' else None, direction=rng.choice('xyz'),
                cellSizeRelative=rng.uniform(1, 6), inflowVelocity=rng.uniform(-0.3, 0.3), resistanceRatio=rng.uniform(0, 50),
                volumeFractionMethod=rng.choice(['centroid', 'overlap']), buoyancy=rng.choice(['none', 'hydrostatic', 'pressureGradient']),
                dragIntegration=rng.choice(['explicit', 'implicit']), fieldUpdateInterval=rng.randint(1, 3), verbosity=0)
            O.engines = [wrapper.ForceResetter(), fluid, integrator()]
            O.dt = 10 ** rng.uniform(-6, -3)
            O.run(3, True)
        except RuntimeError as e:
            if 'exceeds the limit' in str(e):
                continue
            raise
        ran += 1
        forces = [fluid.fluidForce(b.id) for b in O.bodies]
        bad += not all(math.isfinite(c) for f in forces for c in f)
        unbalanced = fluid.assertionCounts.get('unbalancedLevel', 0)
        balanced += unbalanced > 0 or np.abs(fluid.levelResiduals()).max() <= 1e-10
    report(f'{ran} random scenes (of {count} seeds; the rest over the cell limit)',
           f'{bad} with a non-finite force, {ran - balanced} unbalanced; {time.perf_counter() - start:.0f} s', bad == 0 and balanced == ran)


def rssKiB():
    with open('/proc/self/status') as status:
        return next(int(line.split()[1]) for line in status if line.startswith('VmRSS'))


def soak(steps):
    O.reset()
    cloud = pack.SpherePack()
    cloud.makeCloud((0.01, 0.01, 0.05), (0.19, 0.19, 0.39), rMean=0.005, num=200, seed=1)
    ids = cloud.toSimulation(material=O.materials.append(wrapper.FrictMat(density=RHO_P)))
    O.bodies.append(utils.wall(0, axis=2))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=RHO_F, fluidViscosity=NU, cellSizeRelative=2,
                                     buoyancy='pressureGradient', dragIntegration='implicit')
    O.engines = [wrapper.ForceResetter(), wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()]),
                 wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                         [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()]),
                 fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -G), damping=0.1)]
    O.dt = 0.5 * utils.PWaveTimeStep()
    released = sum(O.bodies[i].state.mass * G * O.bodies[i].state.pos[2] for i in ids)
    chunk = max(1, steps // 20)
    O.run(chunk, True)
    rss0, energies, rss = rssKiB(), [], []
    start = time.perf_counter()
    while O.iter < steps:
        O.run(chunk, True)
        energies.append(sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ids))
        rss.append(rssKiB())
    growth = max(rss) - rss0
    report(f'soak: {steps} steps of a settling column, 200 spheres', f'max KE {max(energies):.2e} J < {released:.2e} J', max(energies) < released)
    report('soak: particle count', f'{fluid.groupSize} of {len(ids)}', fluid.groupSize == len(ids))
    report('soak: memory (RSS) after the first 5%', f'grew {growth} KiB; {time.perf_counter() - start:.0f} s', growth < 4096)


stages = [('time-step matrix', timeStepMatrix), ('Reynolds matrix', reynoldsMatrix), ('packed bed', packedBed),
          ('extreme grids', extremeGrids), ('random scenes', randomScenes), (f'soak of {SOAK_STEPS} steps', lambda: soak(SOAK_STEPS))]
# Expected seconds a stage: the random scenes take about 45 s, the soak about 5 ms a step, the others about 1 s.
progress = Progress('stress', len(stages), weights=[1, 1, 1, 1, 45, max(1, SOAK_STEPS * 0.005)])
for name, run in stages:
    run()
    progress.done(name)
failed = [r for r in rows if r[2] != 'pass']
print(f'\n{"check":<58} {"figure":<44} result')
for check, figure, result in rows:
    print(f'{check:<58} {figure:<44} {result}')
print(f'\n{len(rows) - len(failed)} of {len(rows)} checks passed')
