"""The part of each grid cell inside a predicate region (volumeCorrection).

Method: the predicate is evaluated at every grid node. A cell whose 8 corners agree is taken as
wholly inside or outside (a region thinner than a cell between its corners is missed: say so in
the docs); every other cell is sampled at s x s x s sub-cell centres. Only sub-cells that the
region's surface crosses can be misclassified, so the summed volume is within about
surface area x sub-cell diagonal of the region's volume (doc/user-guide.md). The region moves
rigidly with its grid, so this runs once per grid build.
"""
import itertools

import numpy as np
from yade.minieigenHP import Vector3

__all__ = ['regionFractions']


def regionFractions(predicate, lower, cellSize, shape, samples):
    """numpy (nx, ny, nz) of the fraction of each cell inside predicate, in the region's frame."""
    lower, h = np.asarray(lower, float), np.asarray(cellSize, float)
    nx, ny, nz = shape
    inside = lambda x: bool(predicate(Vector3(*x), 0.0))
    nodes = np.zeros((nx + 1, ny + 1, nz + 1), dtype=bool)
    for i, j, k in itertools.product(range(nx + 1), range(ny + 1), range(nz + 1)):
        nodes[i, j, k] = inside(lower + h * (i, j, k))
    corners = [nodes[a:a + nx, b:b + ny, c:c + nz] for a, b, c in itertools.product((0, 1), repeat=3)]
    allIn, anyIn = np.logical_and.reduce(corners), np.logical_or.reduce(corners)
    fraction = allIn.astype(float)
    offsets = (np.array(list(itertools.product(range(samples), repeat=3))) + 0.5) / samples
    for i, j, k in zip(*np.nonzero(anyIn & ~allIn)):
        base = lower + h * (i, j, k)
        fraction[i, j, k] = np.mean([inside(base + h * o) for o in offsets])
    return fraction
