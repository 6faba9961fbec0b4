"""The engine's attributes: name, default, unit and doc, the check applied when one is set, and what a
change makes stale.

This table is the single source of the engine's defaults (doc/model.md section 9), of the errors for
bad values and of the attribute docs that ``help(SimplifiedFluidEngine)`` shows. The drag laws' own
attributes take their defaults, checks and help from the laws' declarations in the core (lawParameters()),
and dragLaw's help names each law with its description (dragLawDescriptions()).
The model's settings are built from the current values whole and applied at once (configureModel).

What is stale is one ordered level (LEVELS): settings < group < grid < field. A change at one level
makes that level and every later one stale; the step redoes them in that order. 'settings' makes a
new bridge; 'group' reads the group from the scene; 'grid' sizes the grid; 'field' updates the field
at once, not on its schedule. Every change configures the model again.
"""
import keyword
import math
from numbers import Integral, Real
from typing import Any, Callable

from . import _simplifiedfluid
from .combinations import VOID_FRACTION_LAWS, closestName
from .region import normaliseRegion

__all__ = ['Attribute', 'ATTRIBUTES', 'referenceTable', 'isPythonName', 'LEVELS', 'LEVEL_OF', 'configureModel', 'MAX_CELLS', 'DIRECTIONS', 'BUOYANCY_MODES', 'BRIDGE_MODES', 'DRAG_INTEGRATIONS', 'ZASTAWNY_SHAPES', 'VOLUME_FRACTION_METHODS', 'FLOW_MODELS', 'DRAG_LAWS', 'FLOW_MODEL_TRAITS', 'PRESSURE_SOLVERS', 'MESH_ROLES']

DIRECTIONS = ('x', 'y', 'z')
BUOYANCY_MODES = ('none', 'hydrostatic', 'pressureGradient')
# The words of the settings the core names by words, from its vocabularies (pkg/core/Vocabulary.hpp).
_WORDS = {setting: tuple(words) for setting, words in _simplifiedfluid.vocabularies().items()}
VOLUME_FRACTION_METHODS = _WORDS['volumeFractionMethod']
FIELD_INTERPOLATIONS = _WORDS['fieldInterpolation']
BRIDGE_MODES = ('auto', 'native', 'python')
DRAG_INTEGRATIONS = _WORDS['dragIntegration']
FLOW_MODELS = _WORDS['flowModel']
DRAG_LAWS = _WORDS['dragLaw']
# What each flow model declares of itself (FlowModel.hpp): whether it solves a system, what an unbalanced level means.
FLOW_MODEL_TRAITS = _simplifiedfluid.flowModelTraits()
PRESSURE_SOLVERS = _WORDS['pressureSolver']
MESH_ROLES = _WORDS['meshRole']
# Published coefficient sets a0..a8 (doc/model.md section 6), as the core holds them.
ZASTAWNY_SHAPES = {name: tuple(a) for name, a in _simplifiedfluid.zastawnyShapes().items()}


LEVELS: tuple[str, ...] = ('settings', 'group', 'grid', 'field')
MAX_CELLS = 8_000_000  # the grid's cell limit
# The largest integer the C++ side takes (a C int: intervals, samples, masks, body ids).
INT_MAX = 2**31 - 1


class Attribute:
    """level: the first level a change makes stale. check(name, value) returns the checked value or
    raises ValueError; its `accepts` says in words what it accepts."""

    def __init__(self, name: str, default: Any, doc: str, check: Callable[[str, Any], Any], level: str = 'field') -> None:
        if level not in LEVELS:
            raise ValueError(f"{name}: level {level!r} is not one of {LEVELS}")
        self.name: str = name
        self.default: Any = default
        self.doc: str = doc
        self.check: Callable[[str, Any], Any] = check
        self.level: str = level

    @property
    def unit(self):
        """The unit the doc gives in (its first) brackets, '-' for none: a doc writes ranges and filters otherwise."""
        start, end = self.doc.find('['), self.doc.find(']')
        return self.doc[start + 1:end] if 0 <= start < end else '-'

    @property
    def accepts(self):
        return self.check.accepts

    @property
    def stale(self):
        """What a change makes stale, in order."""
        return LEVELS[LEVELS.index(self.level):]

    def describe(self):
        """The attribute in one line, as help(SimplifiedFluidEngine) shows it."""
        return f"{self.name} (default {self.default!r}; {self.accepts}; a change redoes: {', '.join(self.stale)}): {self.doc}"


def _accepting(text):
    """Gives a check its `accepts` text."""
    def mark(check):
        check.accepts = text
        return check
    return mark


def _words(values):
    return 'one of ' + ', '.join(repr(v) for v in values)


def isPythonName(word):
    """Whether YADE can map `word` to a name, as it does every engine label."""
    return isinstance(word, str) and word.isidentifier() and not keyword.iskeyword(word)


def _choice(values):
    @_accepting(_words(values))
    def check(name, v):
        if v not in values:
            raise ValueError(f"{name}: unknown {v!r}{closestName(v, values)}; valid: {', '.join(map(str, values))}")
        return v
    return check


def _number(low=None, lowInclusive=True, allowNone=False, below=None):
    bounds = ([f"{'>=' if lowInclusive else '>'} {low:g}"] if low is not None else []) + ([f'below {below:g}'] if below is not None else [])
    words = 'a number' + (' ' + ' and '.join(bounds) if bounds else '') + (', or None' if allowNone else '')

    @_accepting(words)
    def check(name, v):
        if v is None and allowNone:
            return None
        if isinstance(v, bool) or not isinstance(v, Real) or not math.isfinite(v):
            raise ValueError(f"{name}: expected a finite number, got {v!r}")
        if low is not None and (v < low or (v == low and not lowInclusive)):
            raise ValueError(f"{name}: must be {'>=' if lowInclusive else '>'} {low}, got {v!r}")
        if below is not None and v >= below:
            raise ValueError(f"{name}: must be below {below}, got {v!r}")
        return float(v)
    return check


def _integer(low, allowed=None):
    @_accepting(_words(allowed) if allowed is not None else f'an integer from {low} to {INT_MAX}')
    def check(name, v):
        if isinstance(v, bool) or not isinstance(v, Integral):
            raise ValueError(f"{name}: expected an integer, got {v!r}")
        if v < low or v > INT_MAX or (allowed is not None and v not in allowed):
            accepted = ', '.join(map(str, allowed)) if allowed is not None else f'>= {low} and <= {INT_MAX}'
            raise ValueError(f"{name}: accepted values are {accepted}, got {v!r}")
        return int(v)
    return check


def _autoOr(check):
    """'auto', or what `check` accepts."""
    @_accepting(f"'auto' or {check.accepts}")
    def autoOr(name, v):
        if isinstance(v, str) and v == 'auto':
            return v
        try:
            return check(name, v)
        except ValueError:
            raise ValueError(f"{name}: accepted values are {autoOr.accepts}, got {v!r}{closestName(v, ('auto',))}") from None
    return autoOr


@_accepting('True or False')
def _boolean(name, v):
    if not isinstance(v, (bool, Integral)) or v not in (0, 1):
        raise ValueError(f"{name}: expected True or False, got {v!r}")
    return bool(v)


@_accepting('a non-empty string')
def _string(name, v):
    if not isinstance(v, str) or not v:
        raise ValueError(f"{name}: expected a non-empty string, got {v!r}")
    return v


@_accepting('None, or a list of distinct non-negative body ids')
def _ids(name, v):
    if v is None:
        return None
    try:
        ids = [int(i) for i in v]
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected a list of body ids or None, got {v!r}")
    if any(i < 0 or i > INT_MAX for i in ids) or any(float(i) != float(j) for i, j in zip(ids, v)):
        raise ValueError(f"{name}: body ids must be integers from 0 to {INT_MAX}, got {v!r}")
    if len(set(ids)) != len(ids):  # a body listed twice would get its force twice
        seen = set()
        first = next(i for i in ids if i in seen or seen.add(i))
        raise ValueError(f"{name}: body {first} is listed twice; list each body once")
    return tuple(ids)


@_accepting('None, a groupMask >= 1, or a list of distinct facet ids')
def _sourceMesh(name, v):
    if v is None:
        return None
    if isinstance(v, Integral) and not isinstance(v, bool):
        if not 1 <= v <= INT_MAX:
            raise ValueError(f"{name}: a groupMask must be from 1 to {INT_MAX}, got {v!r}")
        return int(v)
    return _ids(name, v)


@_accepting("a box ((xmin, ymin, zmin), (xmax, ymax, zmax)), a yade.pack predicate, or 'cell' (the whole periodic cell)")
def _region(name, v):
    return None if v is None else normaliseRegion(v)


@_accepting('None, a velocity (vx, vy, vz), or a callable f(t) giving the offset')
def _regionMotion(name, v):
    if v is None or callable(v):
        return v
    try:
        velocity = tuple(float(x) for x in v)
    except (TypeError, ValueError):
        velocity = ()
    if len(velocity) != 3 or not all(map(math.isfinite, velocity)):
        raise ValueError(f"{name}: expected None, a velocity (vx, vy, vz) [m/s] or a callable of time returning the offset, got {v!r}")
    return velocity


@_accepting('None, or a callable of a point (x, y, z) returning a number in [0, 1]')
def _inflowMask(name, v):
    if v is None or callable(v):
        return v
    raise ValueError(f"{name}: expected None or a callable f((x, y, z)) giving the part of the inflow in [0, 1] at a point "
                     f"of the lower face, got {v!r}")


def _lawParameterCheck(default, accepted):
    """The check of a drag law's parameter from the law's declaration: one number, one of its words or
    its numbers, or a vector; None (the value when another law is chosen) where the default is None."""
    count, words, label, allowNone = accepted['count'], tuple(accepted['words']), accepted['numbersName'], default is None
    if count == 1:
        low = accepted['lower'] if math.isfinite(accepted['lower']) else None
        return _number(low, lowInclusive=accepted['lowerInclusive'], allowNone=allowNone)
    vector = ('a non-zero vector' if accepted['nonZero'] else 'a vector')
    text = ', '.join(repr(w) for w in words) + f', or {count} numbers {label}' if words else \
        ('None, or ' if allowNone else '') + f'{vector} {label}'
    expected = f"one of {', '.join(words)} or {count} finite numbers {label}" if words else \
        ('None or ' if allowNone else '') + f'{vector} of {count} numbers'

    @_accepting(text)
    def check(name, v):
        if v is None and allowNone:
            return None
        if isinstance(v, str) and words:
            return _choice(words)(name, v)
        try:
            numbers = tuple(float(x) for x in v)
        except (TypeError, ValueError):
            numbers = ()
        if len(numbers) != count or not all(math.isfinite(x) and (x > accepted['lower'] or (x == accepted['lower'] and accepted['lowerInclusive']))
                                            for x in numbers) or (accepted['nonZero'] and not any(numbers)):
            raise ValueError(f"{name}: expected {expected}, got {v!r}")
        return numbers
    return check


# What 'auto' chooses of fieldInterpolation and voidFractionRefinement (ModelSettings::resolved).
_AUTOMATIC_FIELDS = (f"for the laws that read the void fraction ({', '.join(VOID_FRACTION_LAWS)}) with voidfractionCorrection "
                     "the fields continuous at the particle, so that an expanded bed does not gather into layers one cell "
                     "apart: 'trilinear', and with it 2 where the cells split in two hold the largest sphere (cellSizeRelative "
                     "2 or more, no referenceDiameter); for the other laws the cells' own ('cell' and 1, the reference's); "
                     "fieldsInUse says which")


# The attributes of the drag laws' own parameters, in the registry's order: each one's default, check
# and help text as its law declares it.
_LAW_ATTRIBUTES = [Attribute(name, default, f'{text} Input.', _lawParameterCheck(default, accepted))
                   for parameters in _simplifiedfluid.lawParameters().values() for name, default, accepted, text in parameters]
# The dragLaw row's help: each law's name and what it is for.
_DRAG_LAW_HELP = 'Drag law [-]: ' + '; '.join(f"'{name}', {description}" for name, description in
                                              _simplifiedfluid.dragLawDescriptions().items()) + '. Input.'


def configureModel(model, v):
    """The model's settings from the current values `v`, taken whole (FluidModel.apply reads the
    engine's keywords, the drag law's own parameters and the region's box)."""
    region = v['region']
    model.apply({**v, 'lower': region.lower, 'upper': region.upper, 'axis': DIRECTIONS.index(v['direction']), 'maxCells': MAX_CELLS})


ATTRIBUTES: list[Attribute] = [
    Attribute('dragLaw', 'SchillerNaumann', _DRAG_LAW_HELP, _choice(DRAG_LAWS)),
    *_LAW_ATTRIBUTES,
    Attribute('fluidDensity', 0.0, "Fluid density rho_f [kg/m^3]. 0 gives zero drag (warned once). Input.", _number(0)),
    Attribute('fluidViscosity', 0.0, "Kinematic fluid viscosity nu = mu / rho_f [m^2/s] (water: 1e-6; HydroForceEngine's viscoDyn is "
              "the dynamic viscosity mu). 0 gives the law's inviscid limit (warned once). Input.", _number(0)),
    Attribute('attenuate', 1.0, "Factor applied to the drag force [-]. Input.", _number(0)),
    Attribute('mask', 0, "Group by body groupMask [-]: spheres with groupMask & mask != 0; 0 means every sphere. "
              "Give ids or mask, not both. Input.", _integer(0), level='group'),
    Attribute('ids', None, "Explicit list of sphere ids forming the group, or None to use mask. Input.", _ids, level='group'),
    Attribute('region', None, "Where the fluid is [m]: a box ((xmin,ymin,zmin),(xmax,ymax,zmax)), a yade.pack "
              "predicate, or 'cell': the whole periodic cell, following its size. The grid fills its bounding box; only "
              "particles whose centre is inside get drag (in a periodic scene, their position wrapped into the region's "
              "period). Along an axis where it spans the periodic cell, the grid itself is periodic. Required. Input.",
              _region, level='grid'),
    Attribute('sourceMesh', None, "Facet bodies whose motion along direction drives the flow: a list of ids, or an integer "
              "groupMask; None: no mesh source (and no mesh work). Closed meshes act by their interior, open ones "
              "by their projected area. Input.", _sourceMesh, level='group'),
    Attribute('meshRole', 'auto', "What a closed sourceMesh's interior is [-]: 'auto', a container holding the fluid when "
              "more than half of the grid's cell centres are inside it, a solid otherwise; 'solid'; 'container' (any mesh then "
              "sweeps by its projected area, as an open one does). Input.", _choice(MESH_ROLES)),
    Attribute('meshSamples', 4, "Sub-samples per axis of each cell a closed sourceMesh cuts (error ~ cell size / meshSamples) [-]. Input.",
              _integer(1)),
    Attribute('referenceDiameter', None, "Diameter D that sizes the cells [m]; None: the group's largest diameter (needed "
              "when the group is empty, e.g. a mesh moving through fluid alone). Input.",
              _number(0, lowInclusive=False, allowNone=True), level='grid'),
    Attribute('regionMotion', None, "How the region (and its grid, rigidly) moves: None, a constant velocity (vx, vy, vz) "
              "[m/s] from O.time = 0, or a callable f(t) returning the offset [m] at time t. Input.", _regionMotion),
    Attribute('cellSizeRelative', 5.0, "Requested cell size in largest particle diameters [-]; raised to 1 if smaller. Input.",
              _number(0, lowInclusive=False), level='grid'),
    Attribute('direction', 'z', "Direction d of the fluid velocity: 'x', 'y' or 'z'. Input.", _choice(DIRECTIONS), level='grid'),
    Attribute('resistanceRatio', 10.0, "Resistance gain of a cell per unit volume fraction, R = R0 (1 + lambda ratio) [-]. Input.",
              _number(0)),
    Attribute('volumeFractionThreshold', 1.0, "Volume fraction at or above which a cell moves with its particles [-]; "
              "1 or more: never. Input.", _number(0, lowInclusive=False)),
    Attribute('volumeFractionMax', 0.9, "Upper clip of the volume fraction before it enters any formula [-]; "
              "clipped cells are counted in clippedCells. Input.", _number(0, lowInclusive=False, below=1)),
    Attribute('volumeCorrection', False, "Use the effective cell volume: the part of each cell inside the region and outside "
              "a closed sourceMesh (computed when the grid is built and when the mesh moves). Input.", _boolean, level='grid'),
    Attribute('volumeSamples', 4, "Sub-samples per axis of each cell the region's surface cuts, for volumeCorrection [-]. Input.",
              _integer(1), level='grid'),
    Attribute('volumeFractionMethod', 'centroid', "'centroid': a particle counts in the cell of its centre; 'overlap': "
              "spread over the cells its sphere overlaps (volume conserved to round-off, slower); 'hat': spread over the 8 cells "
              "around its centre with trilinear weights (cloud-in-cell, continuous as it moves) [-]. Input.",
              _choice(VOLUME_FRACTION_METHODS)),
    Attribute('voidfractionCorrection', True, "Interpolate the void fraction trilinearly at the particle (the laws that read it: "
              f"{', '.join(VOID_FRACTION_LAWS)}); False: the cell's own, and the 'auto' fields are the cells' own values too. Input.",
              _boolean),
    Attribute('fieldInterpolation', 'auto', "What a particle sees of the fluid velocity and of the pressure gradient "
              "[-]: 'cell', the values of the cell holding its centre (the reference's); 'trilinear', interpolated between the "
              "cell centres around it, continuous as it crosses a face (the drag the pressure gradient balances is spread with "
              f"the same weights); 'auto', {_AUTOMATIC_FIELDS}. Input.", _choice(FIELD_INTERPOLATIONS)),
    Attribute('smoothing', 0, "Passes of the filter (1/4, 1/2, 1/4) along each axis over the binned particle volume and "
              "momentum (and the drag the pressure gradient balances) [-]: each pass spreads a cell's content over about one "
              "cell and removes the pattern that alternates from cell to cell; the totals are conserved to round-off. 0: none. "
              "Serial runs only (refused at yade.mpy's first step). Input.", _integer(0)),
    Attribute('voidFractionRefinement', 'auto', "The void fraction the laws that read it see [-]: 1, the cells' own; 2, also "
              "binned on the cells split in two along each axis, where a particle sees the others' part of it (its own at the "
              "cells' scale) and the interstitial velocity of its cell's fluid flux through it, so that a layer thinner than a "
              "cell is seen as dense as it is (the flow solve keeps the cells), for cells of two diameters or more, with "
              f"fieldInterpolation 'trilinear' or 'auto'; 'auto', {_AUTOMATIC_FIELDS}. Input.", _autoOr(_integer(1, allowed=(1, 2)))),
    Attribute('fieldUpdateInterval', 1, "Steps between two updates of the fluid field [-]: the field is rebuilt at the "
              "iterations that are multiples of it, and at once when there is none (first step, new group or settings, "
              "reloaded scene). Input.", _integer(1)),
    Attribute('inflowVelocity', 0.0, "Superficial inflow velocity U along direction [m/s]; 0 for a closed vessel. Input.",
              _number()),
    Attribute('flowModel', 'level', 'How the flow field is found: ' + '; '.join(f"'{name}', {t['description']}" for name, t in
                                                                          FLOW_MODEL_TRAITS.items()) + '. Input.', _choice(FLOW_MODELS)),
    Attribute('pressureSolver', 'auto', "flowModel='pressure': how its linear system is solved, all to the same tolerance "
              "[-]: 'IC', Eigen's conjugate gradient with an incomplete Cholesky factor, whose iterations grow with the grid; "
              "'GAMG', PETSc's with smoothed-aggregation multigrid, 'BoomerAMG', with hypre's, and 'GMG', with PETSc's "
              "geometric multigrid on the grid's cells halved, whose iterations hardly grow; 'auto', IC below 2 000 unknowns "
              "(where multigrid's setup costs more than it saves) and GMG from there. PETSc starts at the first solve that uses it. Input.", _choice(PRESSURE_SOLVERS)),
    Attribute('inflowMask', None, "flowModel='pressure': the part of inflowVelocity that enters at each point of the region's "
              "lower face, a callable f((x, y, z)) from 0 to 1 evaluated at the face's cell centres when the grid is "
              "built (a jet: 1 inside the nozzle, 0 elsewhere); None: the whole face [-]. Input.", _inflowMask, level='grid'),
    Attribute('buoyancy', 'none', "'none'; 'hydrostatic' (-rho_f V_p g, g from NewtonIntegrator); or 'pressureGradient' "
              "(-V_p dp/dd from each level's momentum balance, needed for hindered settling and fluidisation). Input.",
              _choice(BUOYANCY_MODES)),
    Attribute('dragIntegration', 'explicit', "'explicit': F = beta w, stable for O.dt below about 2 tau_p (warned once when "
              "O.dt > tau_p = m/beta); 'implicit': the exact exponential response over the step, stable for any O.dt, "
              "with the particle's other acceleration taken from its last step. Input.", _choice(DRAG_INTEGRATIONS)),
    Attribute('vtkPeriod', 0, "Write the fields every vtkPeriod steps to vtkPrefix<iter>.vti and vtkPrefix.pvd; 0: never. Input.",
              _integer(0)),
    Attribute('vtkPrefix', 'simplifiedFluid', "Path prefix of the VTK files written every vtkPeriod steps. Input.", _string),
    Attribute('followRecorder', True, "At each output of a VTKRecorder in O.engines, write the fields beside its files, as "
              "<fileName>fluid.<iter>.vti, and <fileName>series.pvd, one time series of the recorder's files and the fields "
              "for ParaView. Not under yade.mpy. Input.", _boolean),
    Attribute('ghostBins', 2, "Layers of cells kept and exchanged around a rank's subdomain under YADE's MPI mode "
              "(nbins_comm of the reference command) [-]: each rank keeps the cells of its own particles padded by ghostBins "
              "layers, stores only these, and exchanges the cells where the blocks overlap. A particle that leaves its "
              "rank's block between field updates sees its cell as empty, so keep ghostBins above the cells a "
              "particle crosses in fieldUpdateInterval steps. No effect in a serial run. Input.", _integer(1)),
    Attribute('verbosity', 2, "Model assertions: 2 raises an error, 1 warns, 0 is silent. Input.", _integer(0, (0, 1, 2))),
    Attribute('bridge', 'auto', "How the engine reaches YADE: 'native' (exported YADE functions), 'python' (public "
              "Python API) or 'auto' (native if available, else python with a warning). Input.", _choice(BRIDGE_MODES), level='settings'),
]


LEVEL_OF = {a.name: LEVELS.index(a.level) for a in ATTRIBUTES}


def referenceTable():
    """doc/attributes.md: every attribute with its unit, default, accepted values and what a change
    makes stale (scripts/make_references.py writes it; a test compares)."""
    lines = ['# The attributes of `SimplifiedFluidEngine`', '',
             'Generated by `scripts/make_references.py` from `py/simplifiedfluid/attributes.py`; a test checks',
             'that it is up to date. `help(SimplifiedFluidEngine)` shows the same text.', '',
             'A value is checked when it is set, and takes effect whole at the start of the next step. "Redoes"',
             'lists what the next step rebuilds: settings (the bridge to YADE), group (the group read from the',
             'scene), grid (the grid sized again), field (the field updated at once, not on its schedule).', '',
             '| attribute | unit | default | accepts | a change redoes | what it is |', '|---|---|---|---|---|---|']
    for a in ATTRIBUTES:
        cells = (f'`{a.name}`', a.unit, f'`{a.default!r}`', a.accepts, ', '.join(a.stale), a.doc)
        lines.append('| ' + ' | '.join(str(c).replace('|', '\\|') for c in cells) + ' |')
    return '\n'.join(lines) + '\n'
