# One run of the run-time-against-error sweep; yade-batch gives it one line of sweep.table:
#   yade-batch -j 2 scripts/bench/sweep.table scripts/bench/sweep.py
# (alone: yade -n -x scripts/bench/sweep.py uses the defaults below). Appends a JSON line with
# the parameters, the wall time of the simulation and its error to $SFE_SWEEP_OUT/results.jsonl.
import json
import math
import os
import time

from yade import O, utils
from yade.wrapper import ForceResetter, FrictMat, NewtonIntegrator

from simplifiedfluid import SimplifiedFluidEngine, analytic

utils.readParamsFromTable(problem='sphere', cellSizeRelative=5.0, fieldUpdateInterval=1, dtFraction=0.025,
                          method='centroid', noTableOk=True)
from yade.params import table  # noqa: E402

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81


def engines(fluid):
    return [ForceResetter(), fluid, NewtonIntegrator(gravity=(0, 0, -G), damping=0)]


def sphere():
    """Terminal velocity of one sphere at Re_t = 50 (Schiller-Naumann) against the analytic one."""
    d = analytic.diameterForReynolds(50.0, RHO_P, RHO_F, NU, G)
    slip = analytic.terminalSlip('SchillerNaumann', d, RHO_P, RHO_F, NU, G)
    relaxation = slip / (G * (1 - RHO_F / RHO_P))
    h = table.cellSizeRelative * d
    width = 20 * h
    height = max(4 * h, 14 * slip * relaxation + 2 * h)
    mat = O.materials.append(FrictMat(density=RHO_P))
    O.bodies.append(utils.sphere((width / 2, width / 2, height - h), d / 2, material=mat))
    O.engines = engines(SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), fluidDensity=RHO_F, fluidViscosity=NU,
                                              buoyancy='hydrostatic', cellSizeRelative=table.cellSizeRelative,
                                              fieldUpdateInterval=table.fieldUpdateInterval, volumeFractionMethod=table.method))
    O.dt = table.dtFraction * relaxation
    O.run(int(10 / table.dtFraction), True)
    return abs(-O.bodies[0].state.vel[2] - slip) / slip, 1


def hindered():
    """A homogeneous suspension at phi = 0.2 (DiFelice, pressure gradient) against Richardson-Zaki (Rowe)."""
    d, phi = 1e-4, 0.2
    spacing = d * (math.pi / (6 * phi)) ** (1 / 3)
    sites = int(round(table.cellSizeRelative * d / spacing)) or 1
    h, cells = sites * spacing, (2, 2, 9)
    mat = O.materials.append(FrictMat(density=RHO_P))
    for i in range(cells[0] * sites):
        for j in range(cells[1] * sites):
            for k in range(cells[2] * sites):
                O.bodies.append(utils.sphere(((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing), d / 2, material=mat))
    fluid = SimplifiedFluidEngine(region=((0, 0, 0), tuple(n * h for n in cells)), dragLaw='DiFelice', fluidDensity=RHO_F,
                                  fluidViscosity=NU, buoyancy='pressureGradient', cellSizeRelative=h / d * (1 - 1e-9),
                                  fieldUpdateInterval=table.fieldUpdateInterval, volumeFractionMethod=table.method)
    O.engines = engines(fluid)
    single = analytic.terminalSlip('DiFelice', d, RHO_P, RHO_F, NU, G)
    O.dt = table.dtFraction * single / G
    O.run(int(8 / table.dtFraction), True)
    middle = [b.state.vel[2] for b in O.bodies if 3 * h <= b.state.pos[2] < 6 * h]
    v = -sum(middle) / len(middle)
    Ret = single * d / NU
    n = (4.7 + 0.41 * Ret ** 0.75) / (1 + 0.175 * Ret ** 0.75)
    reference = single * (1 - phi) ** n
    return abs(v - reference) / reference, len(O.bodies)


start = time.perf_counter()
error, particles = {'sphere': sphere, 'hindered': hindered}[table.problem]()
wall = time.perf_counter() - start
result = dict(problem=table.problem, cellSizeRelative=table.cellSizeRelative, fieldUpdateInterval=table.fieldUpdateInterval,
              dtFraction=table.dtFraction, method=table.method, steps=O.iter, particles=particles, wallTime=wall, error=error)
out = os.environ.get('SFE_SWEEP_OUT', 'sweep-results')
os.makedirs(out, exist_ok=True)
with open(os.path.join(out, 'results.jsonl'), 'a') as f:
    f.write(json.dumps(result) + '\n')
print('RESULT', json.dumps(result))
