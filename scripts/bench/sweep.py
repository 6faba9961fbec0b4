# One run of the run-time-against-error sweep; yade-batch gives it one line of sweep.table:
#   yade-batch -j 2 --job-threads 2 scripts/bench/sweep.table scripts/bench/sweep.py   (one job at a time)
# (alone: yade -n -x scripts/bench/sweep.py uses the defaults below). Appends a JSON line with
# the parameters, the wall time of its steps (not of building the scene) and its two errors to
# $SFE_SWEEP_OUT/results.jsonl:
#   sphere   (one sphere released from rest, Re_t = 50, Schiller-Naumann): 'terminalError' is the
#            error of the velocity after 10 relaxation times against the analytic terminal velocity,
#            'historyError' the largest error of the velocity at each relaxation time against the
#            equation of motion integrated finely (analytic.settlingHistory), over the terminal one;
#   hindered (5324 spheres, each at a random place in its site of a lattice, phi = 0.2, DiFelice,
#            pressure gradient, no contacts): 'richardsonZakiError' is the error of the mean
#            settling velocity of the middle half against Richardson-Zaki with Rowe's exponent,
#            'balanceError' against DiFelice's own balance for a homogeneous suspension
#            (analytic.hinderedSettlingVelocity): the numerical part (cells and binning), since
#            DiFelice and Rowe differ by about 3% at these Re.
import json
import math
import os
import random
import time

from yade import O, utils
from yade.wrapper import ForceResetter, FrictMat, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine, analytic
from simplifiedfluid.progress import Progress

utils.readParamsFromTable(problem='sphere', cellSizeRelative=5.0, fieldUpdateInterval=1, dtFraction=0.05, method='centroid',
                          integration='explicit', noTableOk=True)
from yade.params import table  # noqa: E402

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81
# Lattice sites across the suspension's column: prime, so that the cells (whose number across is
# an integer) line up with the sites only when a cell is 1 or 11 sites wide.
SITES, PHI = 11, 0.2


def relaxationTime(slip):
    """The linear response time [s] of a sphere of that terminal slip: slip / (buoyant g)."""
    return slip / (G * (1 - RHO_F / RHO_P))


def fluidEngine(region, **kw):
    return SimplifiedFluidEngine(region=region, fluidDensity=RHO_F, fluidViscosity=NU, fieldUpdateInterval=table.fieldUpdateInterval,
                                 volumeFractionMethod=table.method, dragIntegration=table.integration, **kw)


def engines(fluid):
    return [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -G), damping=0)]


def advance(steps):
    """Wall time [s] of that many steps, by O.step() from this thread: under O.run(n, True) a Python
    engine waits for the GIL at every step."""
    start = time.perf_counter()
    for _ in range(steps):
        O.step()
    return time.perf_counter() - start


def sphere():
    d = analytic.diameterForReynolds(50.0, RHO_P, RHO_F, NU, G)
    slip = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G)
    relaxation = relaxationTime(slip)
    h = table.cellSizeRelative * d
    width = 20 * h
    height = max(4 * h, 14 * slip * relaxation + 2 * h)
    mat = O.materials.append(FrictMat(density=RHO_P))
    O.bodies.append(utils.sphere((width / 2, width / 2, height - h), d / 2, material=mat))
    O.engines = engines(fluidEngine(((0, 0, 0), (width, width, height)), buoyancy='hydrostatic', cellSizeRelative=table.cellSizeRelative))
    O.dt = table.dtFraction * relaxation
    stepsPerRelaxation = round(1 / table.dtFraction)
    times, speeds, wall = [], [], 0.0
    progress = Progress('sweep sphere', 10)
    for k in range(10):
        wall += advance(stepsPerRelaxation)
        progress.done(f'{k + 1} relaxation times')
        times.append(O.time)  # after k steps the velocity is that of t = k dt (explicit drag: forward Euler's)
        speeds.append(-O.bodies[0].state.vel[2])
    history = analytic.settlingHistory('SchillerNaumann', d, RHO_P, RHO_F, NU, times, G)
    return dict(terminalError=abs(speeds[-1] - slip) / slip, historyError=max(abs(v - r) for v, r in zip(speeds, history)) / slip, wallTime=wall,
                particles=1)


def hindered():
    # One sphere at a random place in each site of a cubic lattice: the solid fraction is PHI on
    # any scale above the lattice's, so what a cell holds varies only through the spheres near its
    # faces, which is what the cell size and the binning method act on.
    d = 1e-4
    spacing = d * (math.pi / (6 * PHI)) ** (1 / 3)
    width = SITES * spacing  # a 1 x 1 x 4 column
    rng = random.Random(1)
    mat = O.materials.append(FrictMat(density=RHO_P))
    for i in range(SITES):
        for j in range(SITES):
            for k in range(4 * SITES):
                centre = tuple((n + rng.random()) * spacing for n in (i, j, k))
                O.bodies.append(utils.sphere(centre, d / 2, material=mat))
    # The cells' own values (not DiFelice's default, the finer void fraction): the error is the time
    # step's and the cells' against the balance of the homogeneous suspension.
    O.engines = engines(fluidEngine(((0, 0, 0), (width, width, 4 * width)), dragLaw='DiFelice', buoyancy='pressureGradient',
                                    cellSizeRelative=table.cellSizeRelative, fieldInterpolation='cell', voidFractionRefinement=1))
    single = analytic.terminalSlip('DiFelice', d, RHO_P, RHO_F, NU, G)
    O.dt = table.dtFraction * relaxationTime(single)
    steps, stages = round(40 / table.dtFraction), 10  # long enough to time; the top sinks about 1.2 diameters
    progress, wall = Progress('sweep hindered', stages), 0.0
    for k in range(stages):
        wall += advance(steps * (k + 1) // stages - steps * k // stages)
        progress.done(f'iteration {O.iter} of {steps}')
    middle = [b.state.vel[2] for b in O.bodies if width <= b.state.pos[2] < 3 * width]
    v = -sum(middle) / len(middle)
    rz = analytic.richardsonZakiRowe(single, d, PHI, NU)
    balance = analytic.hinderedSettlingVelocity('DiFelice', d, PHI, RHO_P, RHO_F, NU, G)
    return dict(richardsonZakiError=abs(v - rz) / rz, balanceError=abs(v - balance) / balance, wallTime=wall, particles=len(O.bodies))


measured = {'sphere': sphere, 'hindered': hindered}[table.problem]()
defaults = SimplifiedFluidEngine()
tableKeyOf = {'cellSizeRelative': 'cellSizeRelative', 'fieldUpdateInterval': 'fieldUpdateInterval', 'volumeFractionMethod': 'method',
              'dragIntegration': 'integration'}
isDefault = all(getattr(defaults, attribute) == getattr(table, key) for attribute, key in tableKeyOf.items())
result = dict(problem=table.problem, cellSizeRelative=table.cellSizeRelative, fieldUpdateInterval=table.fieldUpdateInterval,
              dtFraction=table.dtFraction, method=table.method, integration=table.integration, defaults=isDefault, steps=O.iter,
              **measured)
out = os.environ.get('SFE_SWEEP_OUT', 'sweep-results')
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, 'results.jsonl'), 'a') as f:
    f.write(json.dumps(result) + '\n')
print('RESULT', json.dumps(result))
