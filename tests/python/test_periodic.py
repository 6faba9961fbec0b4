"""Periodic cells (O.periodic): YADE keeps unwrapped positions, so a sphere that crossed the boundary
lies beyond the cell; the engine wraps it into the region's period. Spheres crossing keep their
drag, a scene is the same with spheres moved by whole periods, a region='cell' follows a deforming
cell, and what the engine cannot do (a sheared cell, a region longer than the period) is refused."""
import random

import numpy as np
import pytest

from yade import geom, utils, wrapper
from yade.minieigenHP import Matrix3

import simplifiedfluid as sf

from scenes import forcesOf, standardEngines

CELL = (0.02, 0.02, 0.12)


def periodicCell(O, size=CELL):
    O.periodic = True
    O.cell.hSize = Matrix3(size[0], 0, 0, 0, size[1], 0, 0, 0, size[2])
    O.dt = 1e-4


def spheres(O, n, seed=1, box=((0, 0, 0.005), (0.02, 0.02, 0.095)), speed=0.02, drift=(0, 0, 0), shifts=None):
    """n glass spheres of 1 mm at random in box, with random velocities plus drift; shifts[k]: whole
    periods (kx, ky, kz) to move sphere k by (its unwrapped position then lies beyond the cell)."""
    rng = random.Random(seed)
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    ids = []
    for k in range(n):
        centre = [rng.uniform(box[0][a], box[1][a]) for a in range(3)]
        if shifts is not None:
            centre = [centre[a] + shifts[k][a] * CELL[a] for a in range(3)]
        b = utils.sphere(centre, 0.0005, material=mat)
        b.state.vel = tuple(rng.uniform(-speed, speed) + drift[a] for a in range(3))
        ids.append(O.bodies.append(b))
    return ids


def fluidEngine(**kw):
    settings = dict(region=((0, 0, 0), (0.02, 0.02, 0.1)), fluidDensity=1000.0, fluidViscosity=1e-6, cellSizeRelative=4,
                    dragLaw='DiFelice', inflowVelocity=0.005)
    settings.update(kw)
    return sf.SimplifiedFluidEngine(**settings)


@pytest.mark.parametrize('bridge', ['auto', 'python'])
def test_spheres_that_cross_the_boundary_keep_their_drag(O, bridge):
    """300 spheres drifting in x at 0.05 m/s through a laterally periodic cell: before, every sphere that
    crossed lay outside the region by its unwrapped position and got no drag, and kept its velocity."""
    periodicCell(O, (0.02, 0.02, 0.1))
    ids = spheres(O, 300, drift=(0.05, 0, 0), box=((0, 0, 0.01), (0.02, 0.02, 0.09)))
    fluid = fluidEngine(region='cell', dragIntegration='implicit', inflowVelocity=0.0, bridge=bridge, dragLaw='SchillerNaumann')
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    for _ in range(1000):
        O.step()
        assert fluid.plotData()['outsideRegion'] == 0
    forces = forcesOf(O, ids)
    assert np.all(np.linalg.norm(forces, axis=1) > 0)  # every sphere has drag at the last step
    crossed = [i for i in ids if not 0 <= O.bodies[i].state.pos[0] < 0.02]
    assert len(crossed) > 30  # the test means something: many crossed the boundary
    assert max(abs(O.bodies[i].state.vel[0]) for i in crossed) < 0.05  # their drift is braked by the drag
    assert fluid.stepMode == ('native' if bridge == 'auto' else 'python')
    assert fluid.periodicAxes == (True, True, True)


@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
@pytest.mark.parametrize('method', ['centroid', 'overlap'])
@pytest.mark.parametrize('mesh', [None, 'open', 'closed'])
def test_spheres_and_meshes_moved_by_whole_periods_give_the_same_forces(O, flowModel, method, mesh):
    """The region spans the cell laterally (periodic grid axes) and is shorter than it along z."""
    n = 200
    rng = random.Random(7)
    shifts = [(rng.choice([0, 0, 1, -1, 2]), rng.choice([0, 1, -1]), rng.choice([0, 0, 1, -2])) for _ in range(n)]
    results = []
    for moved in (None, shifts):
        O.reset()
        periodicCell(O)
        ids = spheres(O, n, shifts=moved)
        meshIds = None
        if mesh is not None:
            offset = np.array([1, -1, 0]) * CELL if moved is not None else np.zeros(3)
            if mesh == 'open':
                corners = [np.array(p) + offset for p in ((0.004, 0.004, 0.05), (0.014, 0.004, 0.05), (0.004, 0.014, 0.05))]
                meshIds = [O.bodies.append(utils.facet([tuple(c) for c in corners]))]
            else:
                meshIds = O.bodies.append(geom.facetBox(tuple(np.array((0.01, 0.01, 0.06)) + offset), (0.003, 0.003, 0.003), wire=False))
            for i in meshIds:
                O.bodies[i].state.vel = (0, 0, -0.01)
        fluid = fluidEngine(flowModel=flowModel, volumeFractionMethod=method, sourceMesh=meshIds, mask=1 if meshIds else 0)
        O.engines = standardEngines(fluid, integrate=False)
        O.step()
        results.append((forcesOf(O, ids), fluid.fluidVelocity.copy(), fluid.volumeFraction.copy()))
        assert fluid.periodicAxes == (True, True, False), (moved is None, fluid.region, tuple(O.cell.hSize[a, a] for a in range(3)), fluid.gridShape)
    (fa, ua, la), (fb, ub, lb) = results
    scale = np.abs(fa).max()
    assert scale > 0 and np.abs(fa - fb).max() <= 1e-12 * scale
    assert np.allclose(ua, ub, rtol=0, atol=1e-12 * max(np.abs(ua).max(), 1e-30)) and np.allclose(la, lb, rtol=0, atol=1e-12)


def test_a_periodic_flow_direction_balances_every_level_in_the_level_model(O):
    periodicCell(O, (0.02, 0.02, 0.1))
    spheres(O, 300, box=((0, 0, 0), (0.02, 0.02, 0.1)))
    fluid = fluidEngine(region='cell', inflowVelocity=0.01)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.run(5, True)
    assert fluid.periodicAxes == (True, True, True)
    assert np.abs(fluid.levelResiduals()).max() < 1e-10
    profile = fluid.profile()
    # each level carries U A less the particles' flux: the superficial flux is the same at every level
    assert np.all(np.isfinite(profile['fluidVelocity']))


def test_the_pressure_model_with_a_periodic_flow_direction_does_what_the_guide_says(O):
    periodicCell(O, (0.02, 0.02, 0.1))
    spheres(O, 100, box=((0, 0, 0), (0.02, 0.02, 0.1)))
    try:
        fluid = fluidEngine(region='cell', inflowVelocity=0.01, flowModel='pressure')
        O.engines = standardEngines(fluid, gravity=(0, 0, 0))
        O.step()
    except (RuntimeError, ValueError) as error:
        assert "the region spans the periodic cell along direction 'z'" in str(error)
        return
    residuals = np.abs(fluid.levelResiduals())
    assert residuals.max() < 1e-8  # every level carries inflowVelocity times its area


def test_a_region_cell_follows_a_cell_that_stretches(O):
    periodicCell(O, (0.02, 0.02, 0.1))
    ids = spheres(O, 200, speed=0.0, box=((0, 0, 0), (0.02, 0.02, 0.1)))
    fluid = fluidEngine(region='cell', inflowVelocity=0.0, fieldUpdateInterval=5)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))  # NewtonIntegrator moves the cell by velGrad
    O.cell.velGrad = Matrix3(0.5, 0, 0, 0, 0, 0, 0, 0, -0.2)
    sphereVolume = sum(4 / 3 * np.pi * O.bodies[i].shape.radius ** 3 for i in ids)
    for _ in range(4):
        O.run(50, True)  # each run ends past a field update
        size = tuple(O.cell.hSize[a, a] for a in range(3))
        grid = np.array(fluid.cellSize) * np.array(fluid.gridShape)
        # the grid took the size of the last update, at most 5 steps of 0.5 x 1e-4 ago
        assert np.allclose(grid, size, rtol=3e-4, atol=0) and not np.allclose(grid, (0.02, 0.02, 0.1), rtol=1e-3)
        volume = np.sum(fluid.volumeFraction) * np.prod(np.array(fluid.cellSize))
        assert volume == pytest.approx(sphereVolume, rel=1e-12)  # every sphere counted, in the cell's grid
    assert O.cell.hSize[0, 0] > 0.02 * (1 + 0.5 * 200 * 1e-4 * 0.9)  # the cell did stretch


@pytest.mark.parametrize('skew', ['hSize', 'velGrad'])
def test_a_sheared_or_skewed_cell_is_refused_at_the_first_step(O, skew):
    """The cell is the scene's, not a setting: an engine made in a sheared cell is refused by its
    first step, not where a setting is set."""
    periodicCell(O)
    spheres(O, 10)
    if skew == 'hSize':
        O.cell.hSize = Matrix3(0.02, 0.005, 0, 0, 0.02, 0, 0, 0, 0.12)
    else:
        O.cell.velGrad = Matrix3(0, 0.1, 0, 0, 0, 0, 0, 0, 0)
    O.engines = standardEngines(fluidEngine())
    with pytest.raises(RuntimeError, match=rf"^SimplifiedFluidError: O.cell.{skew} .* (skewed|shears)"):
        O.step()


def test_a_region_longer_than_the_period_is_an_error_naming_the_axis(O):
    periodicCell(O, (0.02, 0.02, 0.12))
    spheres(O, 10)
    with pytest.raises(ValueError, match=r"^region: 0.03 m along x is longer than the periodic cell's 0.02 m"):
        fluidEngine(region=((0, 0, 0), (0.03, 0.02, 0.1)))


def test_region_cell_in_a_scene_that_is_not_periodic_is_an_error(O):
    spheres(O, 10)
    with pytest.raises(ValueError, match=r"^region: 'cell' is the whole periodic cell, and the scene is not periodic"):
        fluidEngine(region='cell')


def test_a_cell_resized_between_native_steps_is_read_at_the_next_step(O):
    """A native step cannot read the cell: a change of O.cell.hSize from Python sends the next step
    through Python, which takes the new period (and a region='cell' its new box) at once."""
    periodicCell(O, (0.02, 0.02, 0.1))
    spheres(O, 100, box=((0, 0, 0), (0.02, 0.02, 0.1)))
    fluid = fluidEngine(region='cell', inflowVelocity=0.0)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.run(5, True)
    assert fluid.stepMode == 'native'
    O.cell.hSize = Matrix3(0.03, 0, 0, 0, 0.02, 0, 0, 0, 0.1)
    O.step()
    assert np.allclose(np.array(fluid.cellSize) * np.array(fluid.gridShape), (0.03, 0.02, 0.1), rtol=1e-12, atol=0)
    assert fluid.plotData()['outsideRegion'] == 0
    box = fluidEngine(region=((0, 0, 0), (0.03, 0.02, 0.1)), inflowVelocity=0.0)
    O.engines = standardEngines(box, gravity=(0, 0, 0))
    O.run(3, True)
    O.cell.hSize = Matrix3(0.02, 0, 0, 0, 0.02, 0, 0, 0, 0.1)  # now the box is longer than the period
    with pytest.raises(RuntimeError, match=r"region: 0.03 m along x is longer than the periodic cell's 0.02 m"):
        O.step()


def test_the_command_takes_the_cell_as_a_region(O):
    periodicCell(O, (0.02, 0.02, 0.1))
    ids = spheres(O, 50, box=((0, 0, 0), (0.02, 0.02, 0.1)), drift=(0.05, 0, 0))
    fluid = sf.enable_simplified_fluid_model('id water DiFelice fluid_viscosity 1e-6 fluid_density 1000 region cell')
    assert fluid.region.followsCell
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.run(3, True)
    assert fluid.periodicAxes == (True, True, True) and np.all(np.linalg.norm(forcesOf(O, ids), axis=1) > 0)


def test_a_box_region_that_stops_spanning_a_grown_cell_is_warned_of(O):
    """Grown past the box, the cell leaves spheres beyond the region: they get no drag, and the
    engine says so once (before, the periodic axis went away without a word)."""
    periodicCell(O, (0.02, 0.02, 0.1))
    spheres(O, 50, box=((0, 0, 0), (0.02, 0.02, 0.1)))
    fluid = fluidEngine(region=((0, 0, 0), (0.02, 0.02, 0.1)), inflowVelocity=0.0, verbosity=1)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))
    O.run(3, True)
    assert fluid.periodicAxes == (True, True, True)
    O.cell.hSize = Matrix3(0.022, 0, 0, 0, 0.02, 0, 0, 0, 0.1)
    with pytest.warns(sf.SimplifiedFluidWarning, match=r"the region no longer spans the periodic cell along x"):
        O.step()
    assert fluid.periodicAxes == (False, True, True)
