"""The periodic cell as the engine reads it (O.periodic, O.cell). YADE keeps unwrapped positions:
a body that crossed the boundary keeps moving beyond the cell. The model wraps every position into
the region's own period (doc/model.md, periodic cells); this module says what the period is.

Only cells whose base vectors lie along x, y and z are supported: an off-diagonal O.cell.hSize (a
skewed cell) or O.cell.velGrad (a sheared one) is refused, since the levels and the wrap are taken
along the axes. A diagonal velGrad stretches or compresses the cell: the period then changes at
every step, and the engine reads it at every field update.
"""
from .errors import SimplifiedFluidError

__all__ = ['PeriodicCell', 'readCell', 'sameSize']

# Relative to the cell's largest length: an off-diagonal term below it is round-off.
SKEW_TOLERANCE = 1e-12
# Relative: two cell lengths closer than this are the same period.
SIZE_TOLERANCE = 1e-9


class PeriodicCell:
    """size: the cell's lengths along x, y, z [m]; deforming: a diagonal velGrad changes them."""

    def __init__(self, size, deforming):
        self.size, self.deforming = size, deforming


def _offDiagonal(matrix):
    return max(abs(matrix[i, j]) for i in range(3) for j in range(3) if i != j)


def readCell(O):
    """The scene's periodic cell, or None when the scene is not periodic."""
    if not O.periodic:
        return None
    cell = O.cell
    # A velGrad set by the script waits in nextVelGrad until NewtonIntegrator takes it at the next step.
    hSize, gradients = cell.hSize, (cell.velGrad, cell.nextVelGrad)
    size = tuple(float(hSize[a, a]) for a in range(3))
    scale = max(abs(L) for L in size)
    if _offDiagonal(hSize) > SKEW_TOLERANCE * scale:
        raise SimplifiedFluidError(f"O.cell.hSize {tuple(tuple(hSize[i, j] for j in range(3)) for i in range(3))} is skewed "
                                   "(off-diagonal terms): SimplifiedFluidEngine supports periodic cells whose base vectors lie "
                                   "along x, y and z only")
    for velGrad in gradients:
        if _offDiagonal(velGrad) > 0:
            raise SimplifiedFluidError(f"O.cell.velGrad {tuple(tuple(velGrad[i, j] for j in range(3)) for i in range(3))} shears "
                                       "the cell (off-diagonal terms): SimplifiedFluidEngine supports periodic cells stretched or "
                                       "compressed along x, y and z only (a diagonal velGrad)")
    return PeriodicCell(size, any(g[a, a] != 0 for g in gradients for a in range(3)))


def sameSize(a, b):
    """Whether two cell sizes (or a cell size and a region's extent) are the same period."""
    return a is not None and b is not None and all(abs(x - y) <= SIZE_TOLERANCE * max(abs(x), abs(y)) for x, y in zip(a, b))
