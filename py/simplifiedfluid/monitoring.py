"""What a user plots of the engine while it runs: level profiles along `direction`, and a few
scalars for yade.plot (engine.profile() and engine.plotData()).

A level's means are taken over the cells this process owns (every cell in a serial run), weighted
by the cells' effective volumes V: the volume fraction by V, the fluid velocity by the fluid's
volume eps V, eps = max(0, 1 - lambda - sigma) (doc/model.md). Under yade.mpy the level sums are
summed over the ranks, so these are collectives, as levelResiduals() is: call them on every rank."""
import numpy as np

from .attributes import DIRECTIONS

__all__ = ['levelProfile', 'plotScalars']


def _levelSums(engine, axis, reducer):
    """(levels, 4): per level, the sums of V, lambda V and eps V, and of eps V u, over the owned cells."""
    fields = engine._outputFields()
    V = fields['effectiveVolume'] * engine.ownedCells
    lam = fields['volumeFraction']
    eps = np.maximum(0.0, 1.0 - lam - fields['meshFraction'])
    u = fields['fluidVelocity']
    u = u[..., axis] if u.ndim == 4 else u  # the pressure model's 3-vector: its component along direction
    per = np.stack([V, lam * V, eps * V, eps * V * u], axis=-1)
    sums = np.ascontiguousarray(np.moveaxis(per, axis, 0).reshape(per.shape[axis], -1, 4).sum(axis=1))
    if reducer is not None:
        reducer.sum(sums.reshape(-1))
    return sums


def _ratio(a, b):
    return np.divide(a, b, out=np.full_like(a, np.nan), where=b > 0)


def levelProfile(engine, reducer=None):
    """{'coordinate', 'volumeFraction', 'fluidVelocity', 'pressureGradient'}: numpy arrays, one value
    per level along direction: the level's centre [m], its mean volume fraction [-], its fluid
    velocity weighted by the fluid's volume [m/s], and dp/dd [Pa/m] (with
    buoyancy='pressureGradient', else NaN). A level holding no fluid has a NaN fluid velocity."""
    axis = DIRECTIONS.index(engine.direction)
    sums = _levelSums(engine, axis, reducer)
    levels = sums.shape[0]
    h = engine.cellSize[axis]
    gradient = np.asarray(engine.pressureGradient, dtype=float) if engine.buoyancy == 'pressureGradient' else np.full(levels, np.nan)
    return {'coordinate': engine.gridOrigin[axis] + (np.arange(levels) + 0.5) * h,
            'volumeFraction': _ratio(sums[:, 1], sums[:, 0]),
            'fluidVelocity': _ratio(sums[:, 3], sums[:, 2]),
            'pressureGradient': gradient}


def plotScalars(engine, gravity, reducer=None, prefix=''):
    """The scalars of plotData(): each key is prefix + name.
    - meanFluidVelocity: the fluid velocity along direction, weighted by the fluid's volume [m/s];
    - pressureDrop: the drop of the pressure less its hydrostatic part across the region along
      direction, -sum_k (dp/dd_k - rho_f g_d) h_d [Pa] (with buoyancy='pressureGradient', else NaN);
      in a fluidised bed it carries the bed's buoyant weight per area;
    - maxLevelResidual: the largest relative mass-balance residual of a level [-];
    - groupSize: the spheres in the group; clippedCells: the cells clipped at volumeFractionMax."""
    axis = DIRECTIONS.index(engine.direction)
    total = _levelSums(engine, axis, reducer).sum(axis=0)
    if engine.buoyancy == 'pressureGradient':
        hydrostatic = engine.fluidDensity * gravity[axis]
        drop = -float(np.sum(np.asarray(engine.pressureGradient) - hydrostatic)) * engine.cellSize[axis]
    else:
        drop = float('nan')
    residuals = np.abs(engine.levelResiduals())
    values = {'meanFluidVelocity': float(total[3] / total[2]) if total[2] > 0 else float('nan'),
              'pressureDrop': drop,
              'maxLevelResidual': float(residuals.max()) if residuals.size else 0.0,
              'groupSize': int(engine.groupSize),
              'clippedCells': int(engine.clippedCells)}
    return {prefix + k: v for k, v in values.items()}
