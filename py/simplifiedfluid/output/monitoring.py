"""What a user plots of the engine while it runs: level profiles along `direction`, and a few
scalars for yade.plot (engine.profile() and engine.plotData()).

A level's means are taken over the cells this process owns (every cell in a serial run), weighted
by the cells' effective volumes V: the volume fraction by V, the fluid velocity by the fluid's
volume eps V, eps = max(0, 1 - lambda - sigma) (doc/model.md). A level with no such volume takes
the plain mean over its owned cells, and 0 with none, so that no value is NaN: every cell's fluid
velocity is defined (a cell no balance solves moves with what fills it). Under yade.mpy the level
sums are summed over the ranks, so these are collectives, as levelResiduals() is: call them on every
rank."""
import numpy as np

from ..attributes import DIRECTIONS

__all__ = ['levelProfile', 'plotScalars']


_SUMS = 7  # V, lambda V, eps V, eps V u, and the owned cells n, n lambda, n u


def _levelSums(engine, axis, reducer):
    """(levels, 7): per level, over the owned cells, the sums of V, lambda V, eps V and eps V u, and of
    1, lambda and u (the weights of a level with no effective or no fluid volume)."""
    fields = engine.fields()
    owned = np.asarray(engine.ownedCells, dtype=float)
    V = fields['effectiveVolume'] * owned
    lam = fields['volumeFraction']
    eps = np.maximum(0.0, 1.0 - lam - fields['meshFraction'])
    u = fields['fluidVelocity']
    u = u[..., axis] if u.ndim == 4 else u  # the pressure model's 3-vector: its component along direction
    per = np.stack([V, lam * V, eps * V, eps * V * u, owned, owned * lam, owned * u], axis=-1)
    sums = np.ascontiguousarray(np.moveaxis(per, axis, 0).reshape(per.shape[axis], -1, _SUMS).sum(axis=1))
    if reducer is not None:
        reducer.sum(sums.reshape(-1))
    return sums


def _mean(sums, value, weight, count, plain):
    """sums[value] / sums[weight] where the weight is positive, else the plain mean sums[plain] /
    sums[count], else 0: defined for every level."""
    plainMean = np.divide(sums[..., plain], sums[..., count], out=np.zeros_like(sums[..., plain]), where=sums[..., count] > 0)
    return np.divide(sums[..., value], sums[..., weight], out=plainMean, where=sums[..., weight] > 0)


def levelProfile(engine, reducer=None):
    """{'coordinate', 'volumeFraction', 'fluidVelocity'} and with buoyancy='pressureGradient'
    'pressureGradient': numpy arrays, one value per level along direction: the level's centre [m],
    its mean volume fraction [-], its fluid velocity weighted by the fluid's volume [m/s], and dp/dd
    [Pa/m]. Without buoyancy='pressureGradient' no pressure gradient is computed, and the key is left
    out rather than filled with NaN. A level holding no fluid (filled by a mesh, say) takes the plain
    mean of its cells' fluid velocities, which move with what fills them; no value is NaN."""
    axis = DIRECTIONS.index(engine.direction)
    sums = _levelSums(engine, axis, reducer)
    levels = sums.shape[0]
    h = engine.cellSize[axis]
    profile = {'coordinate': engine.gridOrigin[axis] + (np.arange(levels) + 0.5) * h,
               'volumeFraction': _mean(sums, 1, 0, 4, 5),
               'fluidVelocity': _mean(sums, 3, 2, 4, 6)}
    if engine.buoyancy == 'pressureGradient':
        profile['pressureGradient'] = np.asarray(engine.pressureGradient, dtype=float)
    return profile


def plotScalars(engine, gravity, reducer=None, prefix=''):
    """The scalars of plotData(): each key is prefix + name.
    - meanFluidVelocity: the fluid velocity along direction, weighted by the fluid's volume [m/s];
    - pressureDrop, with buoyancy='pressureGradient' only (no pressure gradient is computed
      otherwise, and the key is left out rather than NaN): the drop of the pressure less its
      hydrostatic part across the region along direction, -sum_k (dp/dd_k - rho_f g_d) h_d [Pa]; in
      a fluidised bed it carries the bed's buoyant weight per area;
    - maxLevelResidual: the largest relative mass-balance residual of a level [-];
    - groupSize: the spheres in the group; clippedCells: the cells clipped at volumeFractionMax;
    - unsolvedCells, unsolvedLevels: the cells and levels whose fluid velocity no balance gives,
      which move with what fills them (engine.unsolvedCells);
    - outsideRegion: the group spheres that got no drag at the last step because their centre lay
      outside the region (in a periodic scene, wrapped into the region's period first).
    With no fluid in the region, meanFluidVelocity is the plain mean over the cells: never NaN."""
    axis = DIRECTIONS.index(engine.direction)
    total = _levelSums(engine, axis, reducer).sum(axis=0)
    residuals = np.abs(engine.levelResiduals())
    values = {'meanFluidVelocity': float(_mean(total[None, :], 3, 2, 4, 6)[0])}
    if engine.buoyancy == 'pressureGradient':
        hydrostatic = engine.fluidDensity * gravity[axis]
        values['pressureDrop'] = 0.0 - float(np.sum(np.asarray(engine.pressureGradient) - hydrostatic)) * engine.cellSize[axis]
    values.update({'maxLevelResidual': float(residuals.max()) if residuals.size else 0.0,
                   'groupSize': int(engine.groupSize),
                   'clippedCells': int(engine.clippedCells),
                   'unsolvedCells': int(engine.unsolvedCells),
                   'unsolvedLevels': int(engine.unsolvedLevels),
                   'outsideRegion': int(engine.outsideRegion)})
    return {prefix + k: v for k, v in values.items()}
