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


# A closed mesh around the fluid is its container (doc/model.md section 3): it sweeps as an open
# surface does, and its interior is fluid.
def lidOf(O, ids, top):
    """The facets of ids whose vertices all lie at height top."""
    return [i for i in ids if all(abs((O.bodies[i].state.pos + O.bodies[i].state.ori * v)[2] - top) < 1e-9
                                  for v in O.bodies[i].shape.vertices)]


def test_a_facet_box_around_the_region_holds_the_fluid(O):
    ids = O.bodies.append(geom.facetBox((0.5, 0.5, 1.0), (0.5, 0.5, 1.0)))  # the region's own box
    randomCloud(O, 300, ((0.02, 0.02, 0.02), (0.98, 0.98, 1.98)), radius=(0.005, 0.01), speed=0.05)
    fluid = meshEngine(ids, mask=1)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-4
    for _ in range(3):
        O.step()
    report = fluid.meshReport
    assert report['closed'] and report['container'] and not report['outsideGrid']
    assert report['volume'] == pytest.approx(2.0, rel=1e-12)
    # walls along d (to the round-off of the facets' world vertices), the lower and upper ones in the grid's faces
    assert np.max(fluid.meshFraction) < 1e-12
    assert np.all(np.isfinite(fluid.fluidVelocity))
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-10


def test_meshRole_solid_fills_the_region_and_the_error_names_the_mesh(O):
    ids = O.bodies.append(geom.facetBox((0.5, 0.5, 1.0), (0.5, 0.5, 1.0)))
    randomCloud(O, 300, ((0.02, 0.02, 0.02), (0.98, 0.98, 1.98)), radius=(0.005, 0.01), speed=0.05)
    fluid = meshEngine(ids, mask=1, meshRole='solid')
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    with pytest.raises(Exception, match=r"levels have no open cell carrying fluid.*the sourceMesh fills 2000 of their cells"):
        O.step()
    assert not fluid.meshReport['container'] and np.all(fluid.meshFraction == 1)


def test_a_container_lid_drives_each_level_as_an_open_plate_does(O):
    # the lid, mid-level 15, covers x < 0.75 of the region: the fluid passes beside it
    lo, hi, W = (-0.05, -0.05, -0.05), (0.75, 1.05, 1.55), 0.2
    centre, extents = tuple((a + b) / 2 for a, b in zip(lo, hi)), tuple((b - a) / 2 for a, b in zip(lo, hi))
    fluxes = {}
    for kind in ('container', 'plate'):
        O.reset()
        ids = O.bodies.append(geom.facetBox(centre, extents))
        lid = lidOf(O, ids, hi[2])
        assert len(lid) == 2
        if kind == 'plate':
            for i in set(ids) - set(lid):
                O.bodies.erase(i)
            ids = lid
        for i in lid:
            O.bodies[i].state.vel = (0, 0, -W)
        fluid = meshEngine(ids)
        O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
        O.step()
        assert fluid.meshReport['closed'] == fluid.meshReport['container'] == (kind == 'container')
        assert np.all(np.isfinite(fluid.fluidVelocity))
        fluxes[kind] = (levelFluidFlux(fluid), fluid.meshFraction, fluid.meshVelocity)
    (flux, sigma, w), (plateFlux, plateSigma, plateW) = fluxes['container'], fluxes['plate']
    assert np.allclose(sigma, plateSigma, rtol=0, atol=1e-12)
    assert np.allclose((sigma * w)[:, :, 15], (plateSigma * plateW)[:, :, 15], rtol=1e-12, atol=0)
    assert flux[15] == pytest.approx(0.75 * 1.0 * W, rel=1e-10)  # the swept flux returns beside the lid
    assert np.allclose(flux, plateFlux, rtol=1e-10, atol=1e-15)
    assert np.all(np.delete(flux, 15) == 0)


@pytest.mark.parametrize('shift', [0.0, -0.15])
def test_a_closed_cylinder_beside_the_region_is_reported_closed(O, shift):
    # a 40-facet cylinder beyond the region's x = 0.2 (shift 0), then partly in it, flow along y
    randomCloud(O, 100, ((0.01, 0.01, 0.01), (0.19, 0.39, 0.19)))
    radius, height = 0.04, 0.1
    ids = O.bodies.append(geom.facetCylinder((0.3 + shift, 0.2, 0.1), radius, height, segmentsNumber=10, wallMask=7))
    assert len(ids) == 40
    for i in ids:
        O.bodies[i].state.vel = (0, 0.05, 0)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.4, 0.2)), direction='y', fluidDensity=1000,
                                     fluidViscosity=1e-6, cellSizeRelative=2, sourceMesh=ids, mask=1)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.dt = 1e-4
    prism = 5 * radius ** 2 * math.sin(2 * math.pi / 10) * height
    for _ in range(3):
        O.step()
        report = fluid.meshReport
        assert report['closed'] and report['volume'] == pytest.approx(prism, rel=1e-9) and report['area'] > 0
        assert report['outsideGrid'] == (shift == 0.0)
        assert (np.sum(fluid.meshFraction) > 0) == (shift != 0.0)


def test_a_mesh_not_yet_measured_says_so_and_is_not_called_open(O):
    """While the engine waits for particles (no referenceDiameter) the mesh is not measured: the
    report says measured False, not a closed mesh 'closed': False. The first step with particles
    measures it."""
    ids = O.bodies.append(geom.facetCylinder((0.1, 0.2, 0.1), 0.04, 0.1, segmentsNumber=10, wallMask=7))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.4, 0.2)), direction='y', fluidDensity=1000,
                                     fluidViscosity=1e-6, cellSizeRelative=2, sourceMesh=ids, mask=1, verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.dt = 1e-4
    with pytest.warns(sf.SimplifiedFluidWarning, match='the group has no particle yet'):
        O.step()
    assert fluid.meshReport['measured'] is False
    randomCloud(O, 20, ((0.01, 0.01, 0.01), (0.19, 0.39, 0.05)))
    O.step()
    report = fluid.meshReport
    assert report['measured'] and report['closed'] and report['volume'] > 0


# A plate or a lid spanning the section of a 20 x 20 x 40 mm region in 5 mm cells, moving down at
# LID_SPEED. Its projected pieces cover each cell to round-off (1 - sigma ~ 1e-16): the level has no
# open cell and is blocked, not solved with a velocity of (flux / round-off).
LID_REGION, LID_SPEED, LID_SECTION = ((0, 0, 0), (0.02, 0.02, 0.04)), -0.01, 0.02


def lidScene(O, kind, z, verbosity, box=True, width=LID_SECTION):
    """kind 'plate': two facets at height z spanning [0, width] x [0, 0.02]; 'lid': a 2 mm thick
    facetBox spanning the section, centred at z. box: inside a facetBox around the region."""
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    O.bodies.append(utils.sphere((0.01, 0.01, z - 0.002), 0.0005, material=mat))
    O.bodies.append(utils.sphere((0.01, 0.01, 0.005), 0.0005, material=mat))
    ids = O.bodies.append(geom.facetBox((0.01, 0.01, 0.02), (0.01, 0.01, 0.02), wallMask=63, material=mat)) if box else []
    if kind == 'plate':
        lid = O.bodies.append([utils.facet([(0, 0, z), (width, 0, z), (width, 0.02, z)], material=mat),
                               utils.facet([(0, 0, z), (width, 0.02, z), (0, 0.02, z)], material=mat)])
    else:
        lid = O.bodies.append(geom.facetBox((0.01, 0.01, z), (0.01, 0.01, 0.001), wallMask=63, material=mat))
    for i in lid:
        O.bodies[i].state.vel = (0, 0, LID_SPEED)
        O.bodies[i].state.blockedDOFs = 'xyzXYZ'
    fluid = sf.SimplifiedFluidEngine(region=LID_REGION, fluidDensity=1000, fluidViscosity=1e-6, referenceDiameter=0.001,
                                     sourceMesh=ids + lid, verbosity=verbosity)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
    O.dt = 1e-5
    return fluid


SPANNING = [('plate', 0.035, True), ('plate', 0.035, False), ('plate', 0.0325, True)] + \
           [('lid', z, True) for z in (0.033, 0.034, 0.0345, 0.035, 0.0355, 0.036)]


@pytest.mark.parametrize('kind, z, box', SPANNING)
def test_a_plate_or_lid_spanning_the_section_blocks_its_level(O, kind, z, box):
    fluid = lidScene(O, kind, z, verbosity=2, box=box)
    with pytest.raises(Exception, match=r"levels have no open cell carrying fluid.*the sourceMesh spans the whole section "
                                        r"of these levels.*so no fluid can pass it: leave a gap") as caught:
        O.step()
    assert fluid.cellSize[2] == pytest.approx(0.005)
    assert 'meshRole' not in str(caught.value)  # a plate or a container's lid: the mesh role is not the fix


@pytest.mark.parametrize('kind, z, box', SPANNING)
def test_a_spanning_lid_at_verbosity_0_keeps_every_velocity_and_force_bounded(O, kind, z, box):
    fluid = lidScene(O, kind, z, verbosity=0, box=box)
    for _ in range(3):
        O.step()
    u = fluid.fluidVelocity
    assert np.all(np.isfinite(u)) and np.max(np.abs(u)) <= 10 * abs(LID_SPEED)  # no gap: nothing faster than the lid
    for i in (0, 1):
        force = fluid.dragForce(i)
        assert all(math.isfinite(c) for c in force)
        assert O.bodies[i].state.vel.norm() < 1  # three steps of gravity and a drag of that fluid
    assert fluid.assertionCounts['unbalancedLevel'] >= 1 and fluid.plotData()['unsolvedLevels'] >= 1


def test_a_spanning_lid_warns_at_verbosity_1(O):
    lidScene(O, 'lid', 0.035, verbosity=1)
    with pytest.warns(sf.SimplifiedFluidWarning, match='the sourceMesh spans the whole section'):
        O.step()


def test_a_plate_with_a_gap_passes_the_fluid_at_the_velocity_the_balance_gives(O):
    gap = 0.001  # the plate leaves 1 mm of the 20 mm section open along x
    fluid = lidScene(O, 'plate', 0.0325, verbosity=2, box=False, width=LID_SECTION - gap)
    for _ in range(3):
        O.step()
    u = fluid.fluidVelocity
    # the swept flux W (section - gap) back through the open strip (the cells x > 15 mm, sigma 0.8):
    # u = -W (section - gap) / gap, to the bead's part of the level's flux
    assert np.allclose(u[3, :, 6], -LID_SPEED * (LID_SECTION - gap) / gap, rtol=1e-6)
    assert np.max(np.abs(u)) <= 10 * abs(LID_SPEED) * LID_SECTION / gap
    assert np.max(np.abs(fluid.levelResiduals())) < 1e-10


def test_an_open_floor_in_the_grids_lower_face_leaves_its_level_open(O):
    """A floor of two facets lying in the region's lower face, given with a plate inside: the floor
    sweeps nothing (the fluid is on one side of it only), and the plate sweeps its level."""
    randomCloud(O, 30, ((0.002, 0.002, 0.002), (0.018, 0.018, 0.078)), radius=(0.0005, 0.0005))
    floor = [utils.facet([(0, 0, 0), (0.02, 0, 0), (0.02, 0.02, 0)]), utils.facet([(0, 0, 0), (0.02, 0.02, 0), (0, 0.02, 0)])]
    plate = [utils.facet([(0.002, 0.002, 0.041), (0.012, 0.002, 0.041), (0.002, 0.012, 0.041)])]
    ids = O.bodies.append(floor + plate)
    O.bodies[ids[2]].state.vel = (0, 0, -0.01)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.02, 0.02, 0.08)), fluidDensity=1000, fluidViscosity=1e-6,
                                     sourceMesh=ids, mask=1, referenceDiameter=0.001)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, 0))]
    O.dt = 1e-4
    O.step()  # before, the floor swept level 0 whole, which then had no open cell
    sigma = fluid.meshFraction
    assert not fluid.meshReport['closed'] and np.all(sigma[:, :, 0] == 0)
    assert sigma.sum() * 0.005 ** 2 == pytest.approx(0.5 * 0.01 ** 2, rel=1e-9)  # the plate's projected area
    assert np.all(np.isfinite(fluid.fluidVelocity)) and fluid.plotData()['unsolvedLevels'] == 0
