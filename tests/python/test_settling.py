"""A single sphere settling in a wide region reaches the analytic terminal velocity within 0.5%, in
both flow models."""
import math

import pytest
from yade import utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic

from scenes import standardEngines

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81


def settle(O, law, d, buoyancy, Cd=None, cellSizeRelative=5, widthCells=20, relaxations=15, flowModel='level'):
    """Drops one sphere from rest; returns (final vertical velocity, engine, its cell's lambda)."""
    slip = analytic.terminalSlip(law, d, RHO_P, RHO_F, NU, G, buoyancy, Cd)
    gEff = G * (1 - (RHO_F / RHO_P if buoyancy else 0))
    relaxation = slip / gEff  # linear response time; the quadratic regime relaxes faster
    steps = 40 * relaxations
    h = cellSizeRelative * d
    width, height = widthCells * h, max(4 * h, 1.3 * relaxations * slip * relaxation + 2 * h)
    mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
    O.bodies.append(utils.sphere((width / 2, width / 2, height - h), d / 2, material=mat))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (width, width, height)), dragLaw=law, Cd=Cd, fluidDensity=RHO_F,
                                     fluidViscosity=NU, cellSizeRelative=cellSizeRelative,
                                     buoyancy='hydrostatic' if buoyancy else 'none', flowModel=flowModel)
    O.engines = standardEngines(fluid, gravity=(0, 0, -G))
    O.dt = relaxation / 40
    O.run(steps, True)
    assert min(fluid.gridShape[:2]) >= 20
    return O.bodies[0].state.vel[2], fluid, slip


def fluidAtTheSphere(O, fluid):
    """The fluid velocity (x, y, z) of the sphere's cell."""
    cell = tuple(int((O.bodies[0].state.pos[a] - fluid.gridOrigin[a]) // fluid.cellSize[a]) for a in range(3))
    u = fluid.fluidVelocity[cell]
    return u if u.ndim else [0.0, 0.0, float(u)]  # the level model's is along z only


@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
@pytest.mark.parametrize('buoyancy', [False, True], ids=['noBuoyancy', 'hydrostatic'])
@pytest.mark.parametrize('Re', [0.01, 1.0, 50.0, 500.0])
def test_schiller_naumann_terminal_velocity(O, Re, buoyancy, flowModel):
    d = analytic.diameterForReynolds(Re, RHO_P, RHO_F, NU, G)
    v, fluid, slip = settle(O, 'SchillerNaumann', d, buoyancy, flowModel=flowModel)
    if buoyancy:
        assert slip * d / NU == pytest.approx(Re, rel=1e-9)  # the case is the intended Re_t
    assert -v == pytest.approx(slip, rel=5e-3)


@pytest.mark.parametrize('buoyancy', [False, True], ids=['noBuoyancy', 'hydrostatic'])
def test_constant_cd_terminal_velocity(O, buoyancy):
    v, fluid, slip = settle(O, 'constCd', 2e-3, buoyancy, Cd=0.8)
    assert -v == pytest.approx(slip, rel=5e-3)
    # the closed form of a constant C_d: 1/2 rho Cd A v^2 = weight
    weight = (RHO_P - (RHO_F if buoyancy else 0)) * G * math.pi * 8e-9 / 6
    assert slip == pytest.approx(math.sqrt(weight / (0.5 * RHO_F * 0.8 * math.pi * 1e-6)), rel=1e-9)


@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
@pytest.mark.parametrize('buoyancy', [False, True], ids=['noBuoyancy', 'hydrostatic'])
@pytest.mark.parametrize('Re', [1.0, 50.0])
def test_difelice_terminal_velocity(O, Re, buoyancy, flowModel):
    # Large cells make the sphere's own volume fraction ~5e-4; the reference uses the same eps.
    d = analytic.diameterForReynolds(Re, RHO_P, RHO_F, NU, G)
    v, fluid, _ = settle(O, 'DiFelice', d, buoyancy, cellSizeRelative=10, flowModel=flowModel)
    cellVolume = math.prod(fluid.cellSize)
    eps = 1 - math.pi * d ** 3 / 6 / cellVolume
    slip = analytic.terminalSlip('DiFelice', d, RHO_P, RHO_F, NU, G, buoyancy, eps=eps)
    ux, uy, uz = fluidAtTheSphere(O, fluid)  # the return flow of the fluid the sphere displaces
    # spread over the sphere's level in the level model; in the pressure model it goes around the
    # sphere's cell through the cells near it, so more of it is seen there
    assert max(abs(ux), abs(uy), abs(uz)) < (1e-4 if flowModel == 'level' else 1e-3) * slip
    assert uz - v == pytest.approx(slip, rel=5e-3)
