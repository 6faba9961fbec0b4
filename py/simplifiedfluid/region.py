"""Regions: an axis-aligned box, any yade.pack predicate (aabb() and pred(x, pad)), or 'cell', the
whole periodic cell, whose box the engine takes from O.cell at each step that reads the scene."""
import math

__all__ = ['Region', 'normaliseRegion']


CELL = 'cell'


class Region:
    """lower, upper: the bounding box (None for 'cell' until the cell is read); predicate: None for a
    box (the box test is exact)."""

    def __init__(self, lower, upper, predicate=None, source=None):
        self.lower, self.upper, self.predicate, self.source = lower, upper, predicate, source

    @property
    def followsCell(self):
        """The whole periodic cell: the box is [0, L) on each axis of O.cell, taken anew when the cell changes."""
        return self.source == CELL

    def fitCell(self, size):
        """For region='cell': the box of a cell of lengths `size` (YADE's cell starts at the origin)."""
        self.lower, self.upper = (0.0, 0.0, 0.0), tuple(float(L) for L in size)

    def __repr__(self):
        return repr(self.source if self.source is not None else (self.lower, self.upper))


def _box(name, lower, upper):
    try:
        lo, hi = tuple(float(x) for x in lower), tuple(float(x) for x in upper)
    except (TypeError, ValueError):
        lo = hi = ()
    if len(lo) != 3 or len(hi) != 3 or not all(map(math.isfinite, lo + hi)):
        raise ValueError(f"{name}: expected ((xmin,ymin,zmin),(xmax,ymax,zmax)) of finite numbers, got {(lower, upper)!r}")
    if not all(h > l for l, h in zip(lo, hi)):
        raise ValueError(f"{name}: empty or inverted box: lower {lo} must be below upper {hi} on every axis")
    return lo, hi


def normaliseRegion(value, name='region'):
    if isinstance(value, Region):
        return value
    if value == CELL:
        return Region(None, None, None, CELL)
    if hasattr(value, 'aabb') and callable(value):
        lower, upper = value.aabb()
        lo, hi = _box(name, lower, upper)
        isBox = type(value).__name__ == 'inAlignedBox'
        return Region(lo, hi, None if isBox else value, value)
    try:
        lower, upper = value
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a box ((xmin,ymin,zmin),(xmax,ymax,zmax)), a yade.pack predicate or 'cell', "
                         f"got {value!r}")
    lo, hi = _box(name, lower, upper)
    return Region(lo, hi, None, (lo, hi))
