"""Minimum fluidisation of a DEM bed with inflowVelocity, DiFelice drag and the level pressure
gradient: the bed surface starts to rise at the U_mf of the DiFelice balance for the bed's
measured (interior) voidage, within 5%; that U_mf is within 30% of Wen-Yu; and the pressure
drop of the fluidised bed carries its buoyant weight, within 5%.

resistanceRatio = 0: the balance assumes a uniform bed, with the same interstitial velocity in
every cell of a level. With the default ratio the fluid channels through the looser cells at the
walls of this 10-diameter-wide box, and the bed needs about 15% more flow to lift."""
import math
import random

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
    for i in ids:
        O.bodies[i].state.vel = (0, 0, 0)
    O.materials[grain].frictionAngle = 0.4
    O.interactions.clear()  # re-detected with the new friction when the scene is loaded
    O.saveTmp('fluidisationBed')
    return ids


def fluidEngine(U):
    return sf.SimplifiedFluidEngine(region=((0, 0, 0), (WIDTH, WIDTH, 0.04)), dragLaw='DiFelice', fluidDensity=RHO_F,
                                    fluidViscosity=NU, buoyancy='pressureGradient', cellSizeRelative=2 * (1 - 1e-9), mask=1,
                                    inflowVelocity=U, resistanceRatio=0)


def balanceUmf(eps):
    """Superficial velocity at which a uniform bed of voidage eps is carried: with the level
    pressure gradient a particle feels the lift F/eps, so F(U/eps, eps) = eps (rho_p - rho_f) g V_p."""
    target = eps * (RHO_P - RHO_F) * G * math.pi * D ** 3 / 6
    lo, hi = 0.0, 1.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if analytic.dragForce('DiFelice', mid, D, RHO_F, NU, eps=eps) < target else (lo, mid)
    return lo * eps


def surfaceHeight(O, ids):
    """Mean height of the top tenth of the bed, where the expansion begins."""
    z = np.sort([O.bodies[i].state.pos[2] for i in ids])
    return z[-len(z) // 10:].mean()


@pytest.fixture(scope='module')
def bed():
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
    Umf = balanceUmf(eps)
    runs = {}
    for factor in (0.0, 0.95, 1.05, 1.5):
        O.loadTmp('fluidisationBed')
        fluid = fluidEngine(factor * Umf)
        O.engines = demEngines([fluid], damping=0.2)
        half = int(0.15 / O.dt)
        O.run(half, True)
        middle = surfaceHeight(O, ids)
        O.run(half, True)
        end = surfaceHeight(O, ids)
        excess = -(fluid.pressureGradient + RHO_F * G)  # dp/dz above hydrostatic, per level
        runs[factor] = dict(rise=(end - middle) / D, pressureDrop=np.sum(excess) * fluid.cellSize[2])
    O.reset()
    weight = len(ids) * math.pi * D ** 3 / 6 * (RHO_P - RHO_F) * G / WIDTH ** 2
    return dict(eps=eps, Umf=Umf, runs=runs, weightPerArea=weight)


def test_bed_is_a_dense_packing(bed):
    assert 0.36 < bed['eps'] < 0.44


def test_bed_starts_to_expand_at_the_difelice_umf(bed):
    rise = {f: r['rise'] for f, r in bed['runs'].items()}
    # the surface's rise over the second half of each run, in diameters
    assert abs(rise[0.0]) < 2e-5 and abs(rise[0.95]) < 2e-5  # at rest
    assert rise[1.05] > max(5e-5, 10 * max(abs(rise[0.0]), abs(rise[0.95])))  # it has begun to lift
    assert rise[1.5] > 0.05 and rise[1.5] > 100 * rise[1.05]  # well above U_mf it expands


def test_umf_within_30_percent_of_wen_yu(bed):
    archimedes = RHO_F * (RHO_P - RHO_F) * G * D ** 3 / (RHO_F * NU) ** 2
    wenYu = (math.sqrt(33.7 ** 2 + 0.0408 * archimedes) - 33.7) * NU / D
    assert bed['Umf'] == pytest.approx(wenYu, rel=0.30)


def test_fluidised_pressure_drop_carries_the_buoyant_weight(bed):
    assert bed['runs'][1.5]['pressureDrop'] == pytest.approx(bed['weightPerArea'], rel=0.05)
    assert bed['runs'][0.95]['pressureDrop'] < bed['weightPerArea']  # below U_mf the contacts carry the rest
