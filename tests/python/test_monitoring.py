"""engine.plotData() and engine.profile(): the keys, the shapes, and the values against the fields,
computed here level by level; the pressure drop of a fixed bed against the force on its spheres;
and yade.plot drawing them headless (matplotlib's Agg)."""
import math
import warnings

import numpy as np
import pytest
from yade import utils, wrapper

import simplifiedfluid as sf

from scenes import randomCloud, standardEngines

KEYS = {'meanFluidVelocity', 'maxLevelResidual', 'groupSize', 'clippedCells', 'unsolvedCells', 'unsolvedLevels', 'outsideRegion'}
PRESSURE_KEYS = KEYS | {'pressureDrop'}  # pressureDrop only with buoyancy='pressureGradient'


def cloud(O, direction='z', **kw):
    ids = randomCloud(O, 600, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.1, seed=9)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000, fluidViscosity=1e-6, cellSizeRelative=3,
                                     direction=direction, **kw)
    O.engines = standardEngines(fluid)
    O.dt = 1e-4
    O.run(5, True)
    return ids, fluid


@pytest.mark.parametrize('direction,flowModel', [('z', 'level'), ('x', 'level'), ('x', 'pressure')])
def test_profile_is_the_level_means_of_the_fields(O, direction, flowModel):
    ids, fluid = cloud(O, direction, buoyancy='pressureGradient', inflowVelocity=0.003, flowModel=flowModel)
    p = fluid.profile()
    axis = 'xyz'.index(direction)
    levels = fluid.gridShape[axis]
    assert sorted(p) == ['coordinate', 'fluidVelocity', 'pressureGradient', 'volumeFraction']
    assert all(a.shape == (levels,) for a in p.values())
    h = fluid.cellSize[axis]
    assert np.allclose(p['coordinate'], [fluid.gridOrigin[axis] + (k + 0.5) * h for k in range(levels)], rtol=1e-14, atol=0)
    V, lam, sigma, u = fluid.effectiveVolume, fluid.volumeFraction, fluid.meshFraction, fluid.fluidVelocity
    if flowModel == 'pressure':
        assert u.shape == tuple(fluid.gridShape) + (3,)
        u = u[..., axis]  # the profile reads the component along direction
    for k in range(levels):
        cells = [slice(None)] * 3
        cells[axis] = k
        Vk, lk, uk = V[tuple(cells)], lam[tuple(cells)], u[tuple(cells)]
        epsV = np.clip(1 - lk - sigma[tuple(cells)], 0, None) * Vk
        assert p['volumeFraction'][k] == pytest.approx((lk * Vk).sum() / Vk.sum(), rel=1e-12, abs=1e-15)
        assert p['fluidVelocity'][k] == pytest.approx((epsV * uk).sum() / epsV.sum(), rel=1e-12, abs=1e-15)
    assert np.array_equal(p['pressureGradient'], fluid.pressureGradient)
    assert p['volumeFraction'].max() > 0.01 and np.ptp(p['fluidVelocity']) > 0


def test_plot_data_keys_and_values(O):
    ids, fluid = cloud(O)
    data = fluid.plotData()
    assert set(data) == KEYS
    assert data['groupSize'] == len(ids) and data['clippedCells'] == fluid.clippedCells == 0
    assert 'pressureDrop' not in data and 'pressureGradient' not in fluid.profile()  # none without buoyancy='pressureGradient'
    assert data['unsolvedCells'] == data['unsolvedLevels'] == 0
    assert data['maxLevelResidual'] == np.abs(fluid.levelResiduals()).max() and data['maxLevelResidual'] < 1e-12
    epsV = (1 - fluid.volumeFraction - fluid.meshFraction) * fluid.effectiveVolume
    assert data['meanFluidVelocity'] == pytest.approx((epsV * fluid.fluidVelocity).sum() / epsV.sum(), rel=1e-12)
    # a closed vessel: the fluid's net flux balances the particles' in every level, so its mean is
    # minus the particles' volume flux over the fluid's volume
    lamV = fluid.volumeFraction * fluid.effectiveVolume
    vbar = fluid.particleVelocity[..., 2]
    assert data['meanFluidVelocity'] == pytest.approx(-(lamV * vbar).sum() / epsV.sum(), rel=1e-9)
    assert set(fluid.plotData(prefix='water_')) == {'water_' + k for k in KEYS}


def test_pressure_drop_of_a_fixed_bed_carries_the_force_on_it(O):
    """A fixed lattice with upward inflow, under gravity: the pressure drop beyond hydrostatic times
    the area equals the fluid's force on the spheres less their hydrostatic buoyancy, to round-off."""
    d, n = 2e-3, (6, 6, 20)
    mat = O.materials.append(wrapper.FrictMat(density=2500))
    O.bodies.append([utils.sphere(((i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d), d / 2, material=mat, fixed=True)
                     for i in range(n[0]) for j in range(n[1]) for k in range(n[2])])
    size = tuple(c * d for c in n)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), size), dragLaw='DiFelice', fluidDensity=1000, fluidViscosity=1e-6,
                                     inflowVelocity=0.01, buoyancy='pressureGradient', volumeFractionMethod='overlap', cellSizeRelative=2)
    O.engines = standardEngines(fluid)
    O.dt = 1e-5
    O.run(2, True)
    drop = fluid.plotData()['pressureDrop']
    onSpheres = sum(O.forces.f(b.id)[2] for b in O.bodies)
    archimedes = 1000 * 9.81 * len(O.bodies) * math.pi * d ** 3 / 6
    assert drop * size[0] * size[1] == pytest.approx(onSpheres - archimedes, rel=1e-10)
    assert drop > 0 and onSpheres > archimedes


def test_yade_plot_draws_them_headless(O, tmp_path):
    import matplotlib
    matplotlib.use('Agg')
    from yade import plot
    ids, fluid = cloud(O, buoyancy='pressureGradient')
    plot.reset()
    for _ in range(5):
        O.run(2, True)
        plot.addData(t=O.time, **fluid.plotData())
    assert set(plot.data) == PRESSURE_KEYS | {'t'} and all(len(v) == 5 for v in plot.data.values())
    plot.plots = {'t': ('meanFluidVelocity', None, 'pressureDrop')}
    figure = plot.plot(noShow=True, subPlots=True)
    path = tmp_path / 'plot.png'
    figure.savefig(path)
    assert path.stat().st_size > 5000


def _blockedLayer(O, flowModel, verbosity):
    """A dense layer that closes every cell of levels 2 and 3 (volumeFractionThreshold=0.25) under an
    inflow: no balance solves them."""
    from yade import pack
    O.bodies.append(pack.regularHexa(pack.inAlignedBox((0, 0, 0.02), (0.05, 0.05, 0.04)), 0.0025, 0))
    for b in O.bodies:
        b.state.vel = (0.001 * b.id % 0.003, 0, 0.01 + 0.2 * b.state.pos[0] * b.state.pos[1])  # not uniform over a cell
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.05, 0.05, 0.06)), fluidDensity=1000, fluidViscosity=1e-6, cellSizeRelative=2,
                                     volumeFractionThreshold=0.25, inflowVelocity=0.001, flowModel=flowModel, verbosity=verbosity)
    return fluid, (2, 3)


def _meshFilledLevels(O, flowModel, verbosity):
    """A closed facet box moving up that fills levels 5 to 9 of the region wholly."""
    from yade import geom
    ids = O.bodies.append(geom.facetBox((0.5, 0.5, 0.75), (0.5, 0.5, 0.25)))
    for i in ids:
        O.bodies[i].state.vel = (0, 0, 0.1)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (1, 1, 2)), fluidDensity=1000, fluidViscosity=1e-6, referenceDiameter=0.1,
                                     cellSizeRelative=1, sourceMesh=ids, inflowVelocity=0.01, flowModel=flowModel, verbosity=verbosity)
    return fluid, tuple(range(5, 10))


@pytest.mark.parametrize('scene', ['layer', 'mesh'])
@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
@pytest.mark.parametrize('verbosity', [0, 1])
def test_a_blocked_level_gives_no_nan_anywhere(O, tmp_path, scene, flowModel, verbosity):
    """Levels no balance can solve: their cells move with their particles (each cell the volume-weighted
    mean of its spheres) or with the mesh that fills them, every output and force is finite, and the
    cells and levels are counted; verbosity 1 warns through the unbalancedLevel assertion."""
    from simplifiedfluid.output.vtk import readImageData
    fluid, blocked = (_blockedLayer if scene == 'layer' else _meshFilledLevels)(O, flowModel, verbosity)
    O.engines = [wrapper.ForceResetter(), fluid]
    O.dt = 1e-5
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(2, True)
    unbalanced = [w for w in caught if 'unbalancedLevel' in str(w.message) or 'levels' in str(w.message)]
    assert bool(unbalanced) == (verbosity == 1)
    assert fluid.assertionCounts['unbalancedLevel'] > 0
    u = fluid.fluidVelocity
    assert np.isfinite(u).all()
    uz = u[..., 2] if flowModel == 'pressure' else u
    if scene == 'layer':
        h = fluid.cellSize
        sums = {}
        for b in O.bodies:
            cell = tuple(int(b.state.pos[a] / h[a]) for a in range(3))
            V = b.shape.radius ** 3
            s = sums.setdefault(cell, [0.0, np.zeros(3)])
            s[0] += V
            s[1] += V * np.array(b.state.vel)
        for (i, j, k), (V, momentum) in sums.items():
            assert k in blocked
            mean = momentum / V
            if flowModel == 'pressure':
                assert np.abs(u[i, j, k] - mean).max() <= 1e-12 * np.abs(mean).max()
            assert uz[i, j, k] == pytest.approx(mean[2], rel=1e-12)
        assert fluid.unsolvedLevels >= len(blocked)
    else:
        assert np.allclose(uz[:, :, list(blocked)], 0.1, rtol=1e-12, atol=0)  # the mesh's velocity
        assert fluid.unsolvedLevels >= len(blocked) and fluid.unsolvedCells >= len(blocked) * fluid.gridShape[0] * fluid.gridShape[1]
    profile, data = fluid.profile(), fluid.plotData()
    assert set(profile) == {'coordinate', 'volumeFraction', 'fluidVelocity'}
    assert all(np.isfinite(a).all() for a in profile.values())
    assert all(math.isfinite(v) for v in data.values()) and set(data) == KEYS
    assert (data['unsolvedCells'], data['unsolvedLevels']) == (fluid.unsolvedCells, fluid.unsolvedLevels)
    if scene == 'mesh':
        assert np.allclose(profile['fluidVelocity'][list(blocked)], 0.1, rtol=1e-12, atol=0)  # no fluid there: the cells' mean
    path = str(tmp_path / 'blocked.vti')
    fluid.writeVTK(path)
    arrays = readImageData(path)[3]
    assert arrays and all(np.isfinite(a).all() for a in arrays.values())
    forces = np.array([tuple(fluid.dragForce(b.id)) for b in O.bodies])
    assert np.isfinite(forces).all()
