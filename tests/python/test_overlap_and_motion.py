"""Overlap binning and moving regions."""
import math
import random

import numpy as np
import pytest
from yade import utils, wrapper

from scenes import cloudEngine, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


@pytest.mark.parametrize('seed', [1, 2, 3, 4])
def test_overlap_conserves_the_particle_volume(O, seed):
    randomCloud(O, 500, ((-0.01, -0.01, -0.01), (0.21, 0.21, 0.41)), radius=(0.002, 0.012), seed=seed)
    fluid = cloudEngine(volumeFractionMethod='overlap', cellSizeRelative=1)
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    region = fluid.region
    inside = [b for b in O.bodies if all(region.lower[a] <= b.state.pos[a] <= region.upper[a] for a in range(3))]
    total = sum(4 / 3 * math.pi * b.shape.radius ** 3 for b in inside)
    binned = np.sum(fluid.volumeFraction * fluid.effectiveVolume)
    assert binned == pytest.approx(total, rel=1e-12)
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-12


def test_overlap_shares_follow_the_geometry(O):
    # a sphere centred on a cell corner puts 1/8 in each of the 8 cells; one centred in a cell,
    # well away from its faces, stays whole
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    O.bodies.append(utils.sphere((0.1, 0.1, 0.2), 0.01, material=mat))
    O.bodies.append(utils.sphere((0.05, 0.05, 0.05), 0.01, material=mat))
    fluid = cloudEngine(volumeFractionMethod='overlap', cellSizeRelative=5)  # 0.1 m cells
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    V = 4 / 3 * math.pi * 1e-6
    shares = fluid.volumeFraction * fluid.effectiveVolume / V
    assert shares[0, 0, 0] == pytest.approx(1, rel=1e-12)
    assert np.allclose(shares[0:2, 0:2, 1:3], 1 / 8, rtol=1e-12)


def test_overlap_matches_monte_carlo_shares(O):
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    centre, r = (0.093, 0.108, 0.2041), 0.013
    O.bodies.append(utils.sphere(centre, r, material=mat))
    fluid = cloudEngine(volumeFractionMethod='overlap', cellSizeRelative=1, region=((0, 0, 0), (0.208, 0.208, 0.416)))
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    h = np.array(fluid.cellSize)
    rng = np.random.default_rng(5)
    points = rng.uniform(-r, r, size=(400000, 3))
    points = points[np.sum(points ** 2, axis=1) <= r * r] + centre
    counts = np.zeros(fluid.gridShape)
    np.add.at(counts, tuple(np.floor(points / h).astype(int).T), 1)
    expected = counts / len(points)
    got = fluid.volumeFraction * fluid.effectiveVolume / (4 / 3 * math.pi * r ** 3)
    assert np.abs(got - expected).max() < 3e-3  # Monte-Carlo noise ~1e-3


def test_moving_region_gives_the_same_fields_shifted(O):
    velocity, time = (0.01, -0.02, 0.03), 0.5
    fields = []
    for motion, lower in [(velocity, (0, 0, 0)), (None, tuple(v * time for v in velocity))]:
        O.reset()
        randomCloud(O, 400, ((0.02, 0.0, 0.03), (0.2, 0.18, 0.4)), seed=11, speed=0.1)
        upper = tuple(l + s for l, s in zip(lower, (0.2, 0.2, 0.4)))
        fluid = cloudEngine(region=(lower, upper), regionMotion=motion)
        O.engines = standardEngines(fluid, integrate=False)  # particles stay put
        O.dt = time / 10
        O.run(11, True)  # the last step runs at O.time = time
        fields.append((tuple(fluid.gridOrigin), fluid.volumeFraction, fluid.fluidVelocity, [tuple(fluid.dragForce(i)) for i in range(400)]))
    (originA, lamA, uA, fA), (originB, lamB, uB, fB) = fields
    assert np.allclose(originA, originB, rtol=1e-15, atol=1e-15)
    assert np.array_equal(lamA, lamB) and np.array_equal(uA, uB)
    assert np.allclose(np.array(fA), np.array(fB), rtol=1e-12, atol=0)


def test_particles_left_behind_by_a_moving_region_get_no_drag(O):
    ids = randomCloud(O, 100, BOX, seed=2)
    fluid = cloudEngine(regionMotion=lambda t: (0.0, 0.0, 10.0 * t))  # 1 m per 0.1 s
    O.engines = standardEngines(fluid, integrate=False)
    O.dt = 0.01
    O.step()
    assert all(fluid.dragForce(i).norm() > 0 for i in ids)
    for _ in range(5):
        O.step()  # the region is now 0.5 m above the particles
    assert tuple(fluid.gridOrigin) == pytest.approx((0, 0, 10.0 * O.time - 10.0 * O.dt), abs=1e-12)
    assert all(fluid.dragForce(i).norm() == 0 for i in ids)
