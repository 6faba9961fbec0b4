"""volumeCorrection: the effective cell volume inside a non-box region and outside closed meshes."""
import math

import numpy as np
import pytest
from yade import geom, pack, utils, wrapper

import simplifiedfluid as sf

R, H, CENTRE = 0.4, 1.0, (0.5, 0.5)
CYLINDER = pack.inCylinder((CENTRE[0], CENTRE[1], 0.0), (CENTRE[0], CENTRE[1], H), R)


def latticeInCylinder(O, spacing=0.02, radius=0.006):
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    n = int(round(1 / spacing))
    for i in range(n):
        for j in range(n):
            for k in range(int(round(H / spacing))):
                x = ((i + 0.5) * spacing, (j + 0.5) * spacing, (k + 0.5) * spacing)
                if CYLINDER(x, 0):
                    O.bodies.append(utils.sphere(x, radius, material=mat))


def cylinderEngine(**kw):
    settings = dict(region=CYLINDER, fluidDensity=1000, fluidViscosity=1e-6, cellSizeRelative=0.1 / 0.012 * (1 - 1e-9))
    settings.update(kw)
    return sf.SimplifiedFluidEngine(**settings)


@pytest.mark.parametrize('samples', [2, 4, 8])
def test_effective_volume_of_a_cylinder_region(O, samples):
    O.bodies.append(utils.sphere((0.5, 0.5, 0.5), 0.006))
    fluid = cylinderEngine(volumeCorrection=True, volumeSamples=samples)
    O.engines = [wrapper.ForceResetter(), fluid]
    O.step()
    h = np.array(fluid.cellSize)
    assert np.allclose(h, 0.1, rtol=1e-12)
    volume = math.pi * R * R * H
    error = abs(np.sum(fluid.effectiveVolume) - volume)
    bound = 2 * math.pi * R * H * np.linalg.norm(h / samples)  # side surface x sub-cell diagonal
    assert error < bound
    assert np.all((fluid.effectiveVolume >= 0) & (fluid.effectiveVolume <= math.prod(h) * (1 + 1e-12)))
    return error


def test_effective_volume_converges_with_the_samples(O):
    errors = []
    for samples in (2, 8):
        O.reset()
        errors.append(test_effective_volume_of_a_cylinder_region(O, samples))
    assert errors[1] < errors[0]


def test_volume_fraction_is_flat_up_to_the_wall(O):
    latticeInCylinder(O)
    bulk = 4 / 3 * math.pi * 0.006 ** 3 / 0.02 ** 3
    ratios = {}
    for correction in (True, False):
        fluid = cylinderEngine(volumeCorrection=correction)
        O.engines = [wrapper.ForceResetter(), fluid]
        O.step()
        lam = fluid.volumeFraction
        if correction:  # the masks come from the corrected run's effective volumes and the geometry
            veff = fluid.effectiveVolume / math.prod(fluid.cellSize)
            corners = np.array(fluid.gridOrigin)[:2] + 0.1 * np.stack(np.meshgrid(np.arange(9), np.arange(9), indexing='ij'), -1)
            cornerIn = np.hypot(corners[..., 0] - CENTRE[0], corners[..., 1] - CENTRE[1]) < R
            columnIn = cornerIn[:-1, :-1] & cornerIn[1:, :-1] & cornerIn[:-1, 1:] & cornerIn[1:, 1:]
            whole = np.repeat(columnIn[:, :, None], lam.shape[2], axis=2)
            wall = (veff > 0.25) & ~whole
        assert np.allclose(lam[whole], bulk, rtol=1e-9)  # whole cells hold the lattice exactly
        ratios[correction] = lam[wall] / bulk
    assert abs(np.mean(ratios[True]) - 1) < 0.05 and np.max(np.abs(ratios[True] - 1)) < 0.3
    # without the correction the wall cells look dilute, several times further from the bulk
    assert np.mean(ratios[False]) < 0.9
    assert abs(np.mean(ratios[True]) - 1) < abs(np.mean(ratios[False]) - 1) / 3


def test_closed_mesh_interior_leaves_the_effective_volume(O):
    O.bodies.append(utils.sphere((0.15, 0.15, 0.15), 0.006))
    box = O.bodies.append(geom.facetBox((0.5, 0.5, 0.5), (0.2, 0.2, 0.2)))  # on 0.1 m cell faces
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (1, 1, 1)), fluidDensity=1000, fluidViscosity=1e-6, sourceMesh=box,
                                     volumeCorrection=True, cellSizeRelative=0.1 / 0.012 * (1 - 1e-9))
    O.engines = [wrapper.ForceResetter(), fluid]
    O.step()
    assert np.sum(fluid.effectiveVolume) == pytest.approx(1 - 0.4 ** 3, rel=1e-12)
    assert np.all(fluid.effectiveVolume[3:7, 3:7, 3:7] == 0)
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-12
