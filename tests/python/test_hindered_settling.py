"""Hindered settling of a homogeneous suspension: DiFelice with the pressure gradient settles at the
velocity of its own force balance (1%) and of Richardson-Zaki with Rowe's exponent (10%), in both
flow models (the pressure model with each cell's gradient). The lattice is the homogeneous
suspension of the balance with the cells' own values ('cell', 1); with the default fields
(continuous at the particle for DiFelice) what a sphere sees depends on its place in the finer
cells (doc/model.md section 5), and the lattice settles at the balance on average."""
import math

import numpy as np
import pytest
from yade import utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid import analytic

from scenes import standardEngines

RHO_P, RHO_F, NU, G = 2500.0, 1000.0, 1e-6, 9.81


CELL_FIELDS = dict(fieldInterpolation='cell', voidFractionRefinement=1)


def suspensionVelocity(O, d, phi, cellsPerAxis=(2, 2, 9), sitesPerCell=4, buoyancy='pressureGradient', flowModel='level',
                       fields=CELL_FIELDS, spread=1e-3):
    """Mean settling velocity of spheres on a cubic lattice at solid fraction phi (no contacts),
    measured in the middle levels, which the top (thinning as the lattice sinks) has not yet reached;
    their velocities within `spread` of the mean, relative."""
    spacing = d * (math.pi / (6 * phi)) ** (1 / 3)
    h = sitesPerCell * spacing
    upper = tuple(n * h for n in cellsPerAxis)
    mat = O.materials.append(wrapper.FrictMat(density=RHO_P))
    sites = [np.arange(n * sitesPerCell) for n in cellsPerAxis]
    for i in sites[0]:
        for j in sites[1]:
            for k in sites[2]:
                O.bodies.append(utils.sphere(((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing), d / 2, material=mat))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), upper), dragLaw='DiFelice', fluidDensity=RHO_F, fluidViscosity=NU,
                                     cellSizeRelative=h / d * (1 - 1e-9), buoyancy=buoyancy,  # rounds to h exactly
                                     flowModel=flowModel, **fields)
    O.engines = standardEngines(fluid, gravity=(0, 0, -G))
    vSingle = analytic.terminalSlip('DiFelice', d, RHO_P, RHO_F, NU, G, True)
    relaxation = vSingle / G
    O.dt = relaxation / 50
    O.run(400, True)
    bulk = fluid.volumeFraction[:, :, 3:-3]
    assert np.ptp(bulk) < 1e-12 and bulk.mean() == pytest.approx(phi, rel=1e-9)
    levels = [int(b.state.pos[2] // fluid.cellSize[2]) for b in O.bodies]
    v = np.array([b.state.vel[2] for b, k in zip(O.bodies, levels) if 3 <= k < cellsPerAxis[2] - 3])
    assert len(v) > 0 and np.ptp(v) < spread * abs(v.mean()), np.ptp(v) / abs(v.mean())  # the bulk is still homogeneous
    return -v.mean(), vSingle


@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
@pytest.mark.parametrize('phi', [0.05, 0.1, 0.2, 0.3])
@pytest.mark.parametrize('d', [1e-4, 4e-4], ids=['ReLow', 'ReModerate'])
def test_hindered_settling_follows_richardson_zaki(O, d, phi, flowModel):
    v, vSingle = suspensionVelocity(O, d, phi, flowModel=flowModel)
    assert v == pytest.approx(analytic.hinderedSettlingVelocity('DiFelice', d, phi, RHO_P, RHO_F, NU, G), rel=1e-2)
    assert v == pytest.approx(analytic.richardsonZakiRowe(vSingle, d, phi, NU), rel=0.10)


@pytest.mark.parametrize('phi', [0.1, 0.3])
def test_with_the_default_fields_the_lattice_settles_at_the_balance_on_average(O, phi):
    """'auto' fields (trilinear, refinement 2): a sphere sees the others' volume at the finer scale,
    which on the lattice depends on its place in the finer cells and beside the walls (measured: the
    velocities 0.3% and 1.4% apart, the mean 0.06% and 0.14% below the balance at 0.1 and 0.3)."""
    d = 1e-4
    v, _ = suspensionVelocity(O, d, phi, fields={}, spread=0.02)
    assert v == pytest.approx(analytic.hinderedSettlingVelocity('DiFelice', d, phi, RHO_P, RHO_F, NU, G), rel=5e-3)


def test_without_pressure_gradient_the_suspension_settles_too_fast(O):
    # hydrostatic buoyancy alone balances the whole buoyant weight by drag, not eps of it: in the
    # Stokes regime the suspension settles 1/eps too fast (exponent chi instead of about 4.7)
    d, phi = 1e-4, 0.3
    withGradient, _ = suspensionVelocity(O, d, phi)
    O.reset()
    hydrostatic, _ = suspensionVelocity(O, d, phi, buoyancy='hydrostatic')
    assert hydrostatic / withGradient == pytest.approx(1 / (1 - phi), rel=0.03)
