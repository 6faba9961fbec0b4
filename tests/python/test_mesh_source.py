"""The mesh source term: closed facet boxes and cylinders, open plates, moved by YADE engines."""
import math

import numpy as np
import pytest
from yade import geom, utils, wrapper

import simplifiedfluid as sf

from scenes import randomCloud

REGION = ((0, 0, 0), (1, 1, 2))
BOX_LO, BOX_HI = (0.3, 0.3, 0.5), (0.7, 0.7, 1.0)  # on the faces of 0.1 m cells
SPEED = 0.1


def meshEngine(ids, **kw):
    settings = dict(region=REGION, fluidDensity=1000, fluidViscosity=1e-6, referenceDiameter=0.1, cellSizeRelative=1,
                    sourceMesh=ids)
    settings.update(kw)
    return sf.SimplifiedFluidEngine(**settings)


def alignedBox(O):
    centre = tuple((a + b) / 2 for a, b in zip(BOX_LO, BOX_HI))
    extents = tuple((b - a) / 2 for a, b in zip(BOX_LO, BOX_HI))
    return O.bodies.append(geom.facetBox(centre, extents))


def mover(ids, how):
    if how == 'TranslationEngine':
        return wrapper.TranslationEngine(ids=ids, velocity=SPEED, translationAxis=(0, 0, 1))
    for i in ids:
        wrapper.Omega().bodies[i].state.vel = (0, 0, SPEED)
    return wrapper.PyRunner(command='pass', iterPeriod=1)  # velocities were set by the script


def levelFluidFlux(fluid):
    A = fluid.cellSize[0] * fluid.cellSize[1]
    eps = np.maximum(0, 1 - fluid.volumeFraction - fluid.meshFraction)
    return A * np.sum(eps * fluid.fluidVelocity, axis=(0, 1))


@pytest.mark.parametrize('how', ['TranslationEngine', 'PyRunner'])
def test_closed_box_displaces_its_flux_through_every_level(O, how):
    ids = alignedBox(O)
    fluid = meshEngine(ids)
    O.engines = [wrapper.ForceResetter(), mover(ids, how), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.step()
    assert fluid.meshReport['closed']
    sigma = fluid.meshFraction
    assert set(np.unique(sigma)) == {0.0, 1.0}  # exact for a box on cell faces
    assert np.sum(sigma) * math.prod(fluid.cellSize) == pytest.approx(0.4 * 0.4 * 0.5, rel=1e-12)
    flux = levelFluidFlux(fluid)
    crossed = np.arange(5, 10)
    assert np.allclose(flux[crossed], -0.4 * 0.4 * SPEED, rtol=1e-10, atol=0)
    assert np.all(flux[np.setdiff1d(np.arange(20), crossed)] == 0)
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-12


def test_closed_box_with_particles_keeps_every_level_balanced(O):
    ids = alignedBox(O)
    cloud = randomCloud(O, 500, ((0.02, 0.02, 0.02), (0.98, 0.98, 1.98)), radius=(0.005, 0.01), speed=0.05)
    fluid = meshEngine(ids, mask=1)
    O.engines = [wrapper.ForceResetter(), mover(ids, 'TranslationEngine'), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.step()
    assert fluid.groupSize == len(cloud)
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-10
    # the fluid flux of each level returns the mesh's and the particles' displaced flux
    A = fluid.cellSize[0] * fluid.cellSize[1]
    particles = A * np.sum(fluid.volumeFraction * fluid.particleVelocity[..., 2], axis=(0, 1))
    mesh = A * np.sum(fluid.meshFraction * fluid.meshVelocity, axis=(0, 1))
    assert np.allclose(levelFluidFlux(fluid), -(particles + mesh), rtol=1e-10, atol=1e-15)


def test_open_plate_sweeps_its_projected_area(O):
    corners = [(0.3, 0.3, 0.75), (0.7, 0.3, 0.75), (0.7, 0.7, 0.75), (0.3, 0.7, 0.75)]
    ids = [O.bodies.append(utils.facet((corners[0], corners[1], corners[2]))),
           O.bodies.append(utils.facet((corners[0], corners[2], corners[3])))]
    fluid = meshEngine(ids)
    O.engines = [wrapper.ForceResetter(), mover(ids, 'TranslationEngine'), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.step()
    assert not fluid.meshReport['closed']
    assert fluid.meshReport['area'] == pytest.approx(0.16, rel=1e-12)
    sigma = fluid.meshFraction
    assert np.allclose(sigma[3:7, 3:7, 7], 1.0, rtol=1e-12) and np.sum(sigma) == pytest.approx(16, rel=1e-12)
    assert np.allclose(fluid.meshVelocity[3:7, 3:7, 7], SPEED, rtol=1e-12)
    flux = levelFluidFlux(fluid)
    assert flux[7] == pytest.approx(-0.16 * SPEED, rel=1e-10)
    assert np.all(np.delete(flux, 7) == 0)


@pytest.mark.parametrize('samples', [2, 4, 8])
def test_cylinder_mesh_volume_within_the_sampling_bound(O, samples):
    segments, radius, height = 48, 0.33, 1.1
    ids = O.bodies.append(geom.facetCylinder((0.5, 0.5, 1.0), radius, height, segmentsNumber=segments, wallMask=7))
    fluid = meshEngine(ids, meshSamples=samples)
    O.engines = [wrapper.ForceResetter(), fluid]
    O.step()
    report = fluid.meshReport
    assert report['closed']
    prism = segments / 2 * radius ** 2 * math.sin(2 * math.pi / segments) * height  # the faceted cylinder
    assert report['volume'] == pytest.approx(prism, rel=1e-9)
    sampled = np.sum(fluid.meshFraction) * math.prod(fluid.cellSize)
    subcell = max(fluid.cellSize) / samples
    bound = report['area'] * subcell  # only sub-cells the surface crosses can be misclassified
    assert abs(sampled - prism) < bound
    assert report['sampledCells'] > 0


def test_no_source_mesh_means_no_mesh_fields(O):
    randomCloud(O, 50, ((0.1, 0.1, 0.1), (0.9, 0.9, 1.9)))
    fluid = meshEngine(None)
    O.engines = [wrapper.ForceResetter(), fluid]
    O.step()
    assert np.all(fluid.meshFraction == 0) and fluid.meshReport['area'] == 0


def test_a_mesh_imported_from_stl(O, tmp_path):
    # the aligned box of the tests above, as an ASCII STL file with outward normals
    lo, hi = np.array(BOX_LO), np.array(BOX_HI)
    corner = lambda i, j, k: tuple(np.where([i, j, k], hi, lo))
    quads = [[(0, 0, 0), (0, 1, 0), (1, 1, 0), (1, 0, 0)], [(0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)],
             [(0, 0, 0), (1, 0, 0), (1, 0, 1), (0, 0, 1)], [(0, 1, 0), (0, 1, 1), (1, 1, 1), (1, 1, 0)],
             [(0, 0, 0), (0, 0, 1), (0, 1, 1), (0, 1, 0)], [(1, 0, 0), (1, 1, 0), (1, 1, 1), (1, 0, 1)]]
    lines = ['solid box']
    for q in quads:
        for tri in ((q[0], q[1], q[2]), (q[0], q[2], q[3])):
            lines += ['facet normal 0 0 0', 'outer loop'] + ['vertex %r %r %r' % corner(*v) for v in tri] + ['endloop', 'endfacet']
    path = tmp_path / 'box.stl'
    path.write_text('\n'.join(lines + ['endsolid box']) + '\n')
    from yade import ymport
    ids = O.bodies.append(ymport.stl(str(path)))
    assert len(ids) == 12
    fluid = meshEngine(ids)
    O.engines = [wrapper.ForceResetter(), mover(ids, 'TranslationEngine'), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.step()
    # STL stores single-precision coordinates, so the imported box is 0.08 m^3 to ~1e-7 only
    assert fluid.meshReport['closed'] and fluid.meshReport['volume'] == pytest.approx(0.08, rel=1e-6)
    assert np.sum(fluid.meshFraction) * math.prod(fluid.cellSize) == pytest.approx(0.08, rel=1e-12)  # sampled: exact
    assert np.allclose(levelFluidFlux(fluid)[5:10], -0.4 * 0.4 * SPEED, rtol=1e-6, atol=0)
