"""Minimum fluidisation of a DEM bed with inflowVelocity, DiFelice drag and the level pressure
gradient.
- U_mf is measured as in an experiment: where the fixed bed's pressure drop, extrapolated from
  two inflows below it, reaches the bed's buoyant weight. It matches the DiFelice balance for the
  bed's measured voidage (level by level) within 8%, and the bed rises above it, not below. Over
  six beds that settled differently, measured / balance was 0.947 to 1.004 (0.956 on one thread).
- The DiFelice U_mf of the bed's interior voidage is within 30% of Wen-Yu. The bed's own U_mf is
  higher (about 1.2 times) because its floor and surface levels are looser and carry less drag.
- Once fluidised, the pressure drop carries the buoyant weight within 5%.

resistanceRatio = 0: the balance assumes a uniform bed, with the same interstitial velocity in
every cell of a level. With the default ratio the fluid channels through the looser cells at the
walls of this 10-diameter-wide box, and the bed needs about 15% more flow to lift.

The bed is computed in a child process on one thread, so that it is the same at every run: on two,
YADE sums the contact forces in an order that varies from run to run, and the settled bed (its
voidage from 0.389 to 0.395) and U_mf with it changed between runs. Another CPU may still settle
another bed (the build is for the machine's own instruction set)."""
import json
import math
import os
import random
import subprocess
import sys

import numpy as np
import pytest
from yade import utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic

D, RHO_P, RHO_F, NU, G = 1e-3, 2500.0, 1000.0, 1e-6, 9.81
WIDTH, PER_SIDE, LAYERS = 10e-3, 9, 16


def demEngines(extra, damping):
    return [wrapper.ForceResetter(), wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb(), wrapper.Bo1_Wall_Aabb()]),
            wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom(), wrapper.Ig2_Wall_Sphere_ScGeom()],
                                    [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()], [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()])] \
        + extra + [wrapper.NewtonIntegrator(gravity=(0, 0, -G), damping=damping)]


def settleBed(O):
    """Frictionless settling gives a dense bed; friction is then switched on so that it stays
    rigid until it is lifted. The walls stay frictionless and cannot hold the bed up."""
    grain = O.materials.append(wrapper.FrictMat(density=RHO_P, young=1e5, poisson=0.3, frictionAngle=0.0))
    wall = O.materials.append(wrapper.FrictMat(density=RHO_P, young=1e5, poisson=0.3, frictionAngle=0.0))
    for position, axis in [(0, 2), (0, 0), (WIDTH, 0), (0, 1), (WIDTH, 1)]:
        O.bodies.append(utils.wall(position, axis=axis, material=wall))
    rng, spacing = random.Random(1), WIDTH / PER_SIDE
    jitter = lambda: rng.uniform(-0.05, 0.05) * D  # breaks the lattice, which would stack loosely
    ids = [O.bodies.append(utils.sphere(((i + 0.5) * spacing + jitter(), (j + 0.5) * spacing + jitter(), (k + 0.5) * 1.2 * D),
                                        D / 2, material=grain))
           for k in range(LAYERS) for i in range(PER_SIDE) for j in range(PER_SIDE)]
    O.engines = demEngines([], damping=0.5)
    O.dt = 0.5 * utils.PWaveTimeStep()
    O.run(int(0.3 / O.dt), True)
    O.materials[grain].frictionAngle = 0.4
    O.interactions.clear()  # re-detected with the new friction
    O.run(int(0.1 / O.dt), True)
    for i in ids:
        O.bodies[i].state.vel = (0, 0, 0)
    O.saveTmp('fluidisationBed')
    return ids


def fluidEngine(U):
    return sf.SimplifiedFluidEngine(region=((0, 0, 0), (WIDTH, WIDTH, 0.04)), dragLaw='DiFelice', fluidDensity=RHO_F,
                                    fluidViscosity=NU, buoyancy='pressureGradient', cellSizeRelative=2 * (1 - 1e-9), mask=1,
                                    inflowVelocity=U, resistanceRatio=0)


def balanceUmf(lam):
    """Superficial velocity U at which a bed with volume fraction lam[k] in level k is carried. A
    particle of level k feels the slip U/eps_k and, with the level pressure gradient, the lift
    F/eps_k; levels hold particles in proportion to lam_k:
        sum_k lam_k F(U/eps_k, eps_k)/eps_k = sum_k lam_k (rho_p - rho_f) g V_p."""
    lam = np.atleast_1d(lam)
    lam = lam[lam > 0]
    weight = (RHO_P - RHO_F) * G * math.pi * D ** 3 / 6 * np.sum(lam)
    lift = lambda U: sum(n * analytic.dragForce('DiFelice', U / (1 - n), D, RHO_F, NU, eps=1 - n) / (1 - n) for n in lam)
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if lift(mid) < weight else (lo, mid)
    return lo


def surfaceHeight(O, ids):
    """Mean height of the top tenth of the bed, where the expansion begins."""
    z = np.sort([O.bodies[i].state.pos[2] for i in ids])
    return z[-len(z) // 10:].mean()


def run(O, ids, U):
    """Half a run, then the other half: the surface's rise in the second half [diameters] and the
    pressure drop above hydrostatic at the end [Pa]."""
    O.loadTmp('fluidisationBed')
    fluid = fluidEngine(U)
    O.engines = demEngines([fluid], damping=0.2)
    half = int(0.15 / O.dt)
    O.run(half, True)
    middle = surfaceHeight(O, ids)
    O.run(half, True)
    excess = -(fluid.pressureGradient + RHO_F * G)  # dp/dz above hydrostatic, per level
    return dict(rise=(surfaceHeight(O, ids) - middle) / D, pressureDrop=np.sum(excess) * fluid.cellSize[2],
                profile=fluid.volumeFraction.mean(axis=(0, 1)))


def computeBed():
    O = wrapper.Omega()
    O.reset()
    ids = settleBed(O)
    O.loadTmp('fluidisationBed')
    probe = fluidEngine(0.0)
    O.engines = demEngines([probe], damping=0.2)
    O.step()
    lam = probe.volumeFraction.mean(axis=(0, 1))
    interior = np.flatnonzero(lam > 0.5 * lam.max())[1:-1]  # levels away from the floor and the surface
    eps = 1 - lam[interior].mean()
    weight = len(ids) * math.pi * D ** 3 / 6 * (RHO_P - RHO_F) * G / WIDTH ** 2
    uniform = balanceUmf(1 - eps)
    # the fixed bed: dp = a U + b U^2 through two inflows, extrapolated to the weight
    fixed = {U: run(O, ids, U) for U in (0.6 * uniform, 0.9 * uniform)}  # both below the bed's U_mf
    (U1, r1), (U2, r2) = fixed.items()
    p1, p2 = r1['pressureDrop'], r2['pressureDrop']
    b = (p2 / U2 - p1 / U1) / (U2 - U1)
    a = p1 / U1 - b * U1
    measured = (-a + math.sqrt(a * a + 4 * b * weight)) / (2 * b) if b else weight / a
    runs = {f: run(O, ids, f * measured) for f in (0.9, 1.1, 1.5)}
    O.reset()
    # the balance over the voidage profile the bed has under flow, at the end of the fixed-bed run
    return dict(eps=eps, uniformUmf=uniform, profileUmf=balanceUmf(r2['profile']), measuredUmf=measured, runs=runs,
                weightPerArea=weight)


@pytest.fixture(scope='module')
def bed():
    env = dict(os.environ, OMP_NUM_THREADS='1', PYTHONPATH=os.pathsep.join(sys.path))
    run = subprocess.run([sys.executable, os.path.abspath(__file__)], env=env, capture_output=True, text=True, timeout=1200)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    result = json.loads(run.stdout.splitlines()[-1])
    result['runs'] = {float(f): r for f, r in result['runs'].items()}
    return result


if __name__ == '__main__':
    assert wrapper.Omega().numThreads == 1, 'run with OMP_NUM_THREADS=1'
    print(json.dumps(computeBed(), default=lambda a: a.tolist()))


def test_bed_is_a_dense_packing(bed):
    assert 0.36 < bed['eps'] < 0.44


def test_measured_umf_is_the_difelice_balance_of_the_measured_voidage(bed):
    assert bed['measuredUmf'] == pytest.approx(bed['profileUmf'], rel=0.08)


def test_bed_expands_above_the_measured_umf_only(bed):
    rise = {f: r['rise'] for f, r in bed['runs'].items()}
    assert rise[1.1] > 1e-3  # the surface has lifted by a thousandth of a diameter or more
    assert rise[0.9] < 0.1 * rise[1.1]
    assert rise[1.5] > rise[1.1]


def test_umf_within_30_percent_of_wen_yu(bed):
    archimedes = RHO_F * (RHO_P - RHO_F) * G * D ** 3 / (RHO_F * NU) ** 2
    wenYu = (math.sqrt(33.7 ** 2 + 0.0408 * archimedes) - 33.7) * NU / D
    assert bed['uniformUmf'] == pytest.approx(wenYu, rel=0.30)


def test_fluidised_pressure_drop_carries_the_buoyant_weight(bed):
    assert bed['runs'][1.5]['pressureDrop'] == pytest.approx(bed['weightPerArea'], rel=0.05)
    assert bed['runs'][0.9]['pressureDrop'] < bed['weightPerArea']  # below U_mf the contacts carry the rest
