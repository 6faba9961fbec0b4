"""The flow field computed inside YADE: mass balance, group and region selection, update interval."""
import math

import numpy as np
import pytest
from yade import pack, utils, wrapper

import simplifiedfluid as sf

from scenes import cloudEngine, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


@pytest.mark.parametrize('direction', ['x', 'y', 'z'])
@pytest.mark.parametrize('seed', [1, 2, 3])
def test_level_mass_balance_in_a_random_cloud(O, seed, direction):
    randomCloud(O, 600, BOX, seed=seed, speed=0.2)
    fluid = cloudEngine(direction=direction, inflowVelocity=0.01 * seed)
    O.engines = standardEngines(fluid)
    O.step()
    residual = fluid.levelResiduals()
    assert len(residual) == fluid.gridShape['xyz'.index(direction)]
    assert np.max(np.abs(residual)) < 1e-12
    # the volume fraction accounts for every particle volume
    total = sum(4 / 3 * math.pi * b.shape.radius ** 3 for b in O.bodies)
    assert np.sum(fluid.volumeFraction) * math.prod(fluid.cellSize) == pytest.approx(total, rel=1e-12)


def test_empty_region_has_fluid_at_rest_or_at_the_inflow(O):
    randomCloud(O, 10, ((0.5, 0.5, 0.5), (0.6, 0.6, 0.6)))  # all outside the region
    fluid = cloudEngine(inflowVelocity=0.02)
    O.engines = standardEngines(fluid)
    O.step()
    assert np.all(fluid.volumeFraction == 0)
    assert np.allclose(fluid.fluidVelocity, 0.02, rtol=1e-14, atol=0)


def test_inspection_shapes(O):
    randomCloud(O, 100, BOX)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid)
    with pytest.raises(RuntimeError, match='first step'):
        fluid.volumeFraction
    O.step()
    nx, ny, nz = fluid.gridShape
    assert fluid.volumeFraction.shape == (nx, ny, nz)
    assert fluid.particleVelocity.shape == (nx, ny, nz, 3)
    assert fluid.fluidVelocity.shape == (nx, ny, nz)
    assert tuple(fluid.gridOrigin) == (0, 0, 0)
    assert np.allclose(np.array(fluid.cellSize) * (nx, ny, nz), (0.2, 0.2, 0.4), rtol=1e-14)
    assert min(fluid.cellSize) >= 2 * 0.012 * (1 - 1e-12)  # cellSizeRelative 2 x the largest diameter


def test_mask_selects_the_group(O):
    inGroup = randomCloud(O, 50, BOX, seed=1, groupMask=0b01)
    outGroup = randomCloud(O, 50, BOX, seed=2, groupMask=0b10)
    fluid = cloudEngine(mask=0b01)
    O.engines = standardEngines(fluid)
    O.step()
    assert fluid.groupSize == 50
    assert all(fluid.dragForce(i).norm() > 0 for i in inGroup)
    assert all(O.forces.f(i, True).norm() == 0 for i in outGroup)
    fluid.mask = 0  # every sphere
    O.step()
    assert fluid.groupSize == 100


def test_ids_select_the_group(O):
    ids = randomCloud(O, 30, BOX)
    fluid = cloudEngine(ids=ids[:10])
    O.engines = standardEngines(fluid)
    O.step()
    assert fluid.groupSize == 10
    assert all(fluid.dragForce(i).norm() > 0 for i in ids[:10])
    assert all(fluid.dragForce(i).norm() == 0 for i in ids[10:])


def test_predicate_region_gives_drag_only_inside(O):
    ids = randomCloud(O, 400, BOX, seed=5)
    cylinder = pack.inCylinder((0.1, 0.1, 0.0), (0.1, 0.1, 0.4), 0.06)
    fluid = cloudEngine(region=cylinder)
    O.engines = standardEngines(fluid)
    O.step()
    inside = [i for i in ids if cylinder(O.bodies[i].state.pos, 0)]
    assert 0 < len(inside) < len(ids)
    for i in ids:
        assert (fluid.dragForce(i).norm() > 0) == (i in inside)
    total = sum(4 / 3 * math.pi * O.bodies[i].shape.radius ** 3 for i in inside)
    assert np.sum(fluid.volumeFraction) * math.prod(fluid.cellSize) == pytest.approx(total, rel=1e-12)


def test_field_is_updated_every_interval_only(O):
    randomCloud(O, 300, BOX, speed=2.0)  # fast: particles change cells between steps
    fluid = cloudEngine(fieldUpdateInterval=3, cellSizeRelative=1)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.dt = 2e-3
    fields = []
    for _ in range(7):
        O.step()
        fields.append(fluid.volumeFraction)
    same = [np.array_equal(fields[k], fields[k + 1]) for k in range(6)]
    assert same == [True, True, False, True, True, False]


def test_fluid_moves_against_the_particles(O):
    ids = randomCloud(O, 400, BOX, speed=0.0)
    for i in ids:
        O.bodies[i].state.vel = (0, 0, -0.1)
    fluid = cloudEngine()
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.step()
    occupied = fluid.volumeFraction > 0
    assert np.all(fluid.fluidVelocity[occupied] > 0)  # closed vessel: the fluid flows back up
    for i in ids:
        assert fluid.dragForce(i)[2] > 0
