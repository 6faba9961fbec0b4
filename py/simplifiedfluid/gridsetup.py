"""Sizing the grid over the region, and what goes with a new grid: the region's volume fractions,
the inflow mask, and the warnings of cells that do not suit the group's diameters."""
import numpy as np

from .attributes import DIRECTIONS, FLOW_MODEL_TRAITS, LEVELS
from .inflowmask import inflowMaskValues
from .volumecorrection import regionFractions

__all__ = ['buildGrid', 'SOLVED_CELLS_WARNING']

FIELD = LEVELS.index('field')
# Above this many cells a pressure-model grid is warned of: its solve then takes seconds per update.
SOLVED_CELLS_WARNING = 1_000_000


def buildGrid(stepper, mpi=None):
    """Sizes the grid; False when there is nothing to size it by (under MPI: on no rank)."""
    v, m = stepper.values, stepper.model
    groupDiameter = 0.0  # the model's own group's
    if mpi and not v['referenceDiameter']:  # D is the largest diameter of the whole group, on every rank
        largest = np.array([m.maxDiameter()])
        mpi.reducer.max(largest)
        if largest[0] <= 0:
            return False
        groupDiameter = float(largest[0])
    wasPeriodic = tuple(m.periodicAxes()) if m.hasGrid else (False,) * 3
    sizing = m.buildGrid(groupDiameter)
    lost = [DIRECTIONS[a] for a in range(3) if wasPeriodic[a] and not m.periodicAxes()[a]]
    if lost:
        stepper.reporter.warnOnce('periodicAxisLost', f"{stepper.name()}: the region no longer spans the periodic cell along "
                       f"{', '.join(lost)}, so the grid is no longer periodic there, and spheres beyond the region get no "
                       "drag (plotData()['outsideRegion'] counts them); use region='cell' to follow the cell")
    fractions = None
    if v['volumeCorrection'] and v['region'].predicate is not None:
        fractions = regionFractions(v['region'].predicate, v['region'].lower, m.cellSize(), m.gridShape(), v['volumeSamples'])
    m.setRegionFraction(fractions)
    mask = v['inflowMask']
    m.setInflowMask(None if mask is None else inflowMaskValues(mask, m.gridOrigin(), m.cellSize(), m.gridShape(),
                                                               DIRECTIONS.index(v['direction'])))
    cells = int(np.prod(m.gridShape()))
    if FLOW_MODEL_TRAITS[v['flowModel']]['solvesSystem'] and cells > SOLVED_CELLS_WARNING:
        closedForm = ' or '.join(repr(name) for name, t in FLOW_MODEL_TRAITS.items() if not t['solvesSystem'])
        stepper.reporter.warnOnce('largePressureGrid', f"flowModel={v['flowModel']!r} on {cells} cells: every field update solves a "
                       f"system of that size, seconds at 1e6 cells (doc/performance.md); raise cellSizeRelative or "
                       f"fieldUpdateInterval, or use flowModel={closedForm}")
    if sizing['raisedToDiameter']:
        stepper.reporter.warnOnce('cellRaised', f"cellSizeRelative={v['cellSizeRelative']} gives cells smaller than the "
                       f"largest diameter; raised to one diameter ({m.maxDiameter():g} m)")
    checkCellsAgainstDiameters(stepper)
    stepper.invalidate(FIELD)
    return True


def checkCellsAgainstDiameters(stepper):
    """Polydisperse groups: cells sized by a few large spheres are coarse for the rest, and cells
    below the largest sphere (a referenceDiameter) clip with centroid binning. Said once each."""
    v, m = stepper.values, stepper.model
    largest, median = m.maxDiameter(), stepper.scene.medianDiameter
    h, shape = min(m.cellSize()), ' x '.join(map(str, m.gridShape()))
    if not v['referenceDiameter'] and median > 0 and largest > 3 * median:
        stepper.reporter.warnOnce('polydisperse', f"the cells are sized by the group's largest diameter, {largest:g} m, {largest / median:.1f} "
                       f"times its median diameter {median:g} m: cellSizeRelative={v['cellSizeRelative']:g} gives cells of "
                       f"{h:g} m, a grid of {shape}; for finer cells set referenceDiameter, keeping cells of 2 to 3 largest "
                       "diameters with volumeFractionMethod='overlap' (the user guide, 'Choosing the cell size', says how)")
    if v['referenceDiameter'] and v['volumeFractionMethod'] == 'centroid' and largest > h:
        stepper.reporter.warnOnce('cellsBelowDiameter', f"the cells ({h:g} m) are smaller than the largest sphere ({largest:g} m): with "
                       "centroid binning a sphere's whole volume falls in the cell of its centre, which then clips at "
                       "volumeFractionMax, and in cells of about its own size a large sphere hinders its own settling; keep cells "
                       "of 2 to 3 largest diameters, with volumeFractionMethod='overlap'")
