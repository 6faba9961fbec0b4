"""The pressure model's inflowMask on the grid: the user's callable, evaluated at the centre of each
cell of the region's lower face (normal to direction), in the order the core reads it (levelCell
order: the first of the two other axes slowest)."""
import math

import numpy as np

__all__ = ['inflowMaskValues']


def inflowMaskValues(mask, origin, cellSize, shape, axis):
    """numpy (cells of a level,) of mask((x, y, z)), each checked to be a number in [0, 1]."""
    a, b = (axis + 1) % 3, (axis + 2) % 3
    values = np.empty(shape[a] * shape[b])
    for i in range(shape[a]):
        for j in range(shape[b]):
            point = [0.0, 0.0, 0.0]
            point[axis] = origin[axis]
            point[a] = origin[a] + (i + 0.5) * cellSize[a]
            point[b] = origin[b] + (j + 0.5) * cellSize[b]
            point = tuple(point)
            given = mask(point)
            try:
                value = float(given)
            except (TypeError, ValueError):
                value = math.nan
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"inflowMask: expected a number in [0, 1] at every point of the lower face; at {point} it "
                                 f"gave {given!r}")
            values[i * shape[b] + j] = value
    return values
