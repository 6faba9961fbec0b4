"""The reference DEM code's command in YADE:

    enable_simplified_fluid_model [id ID] [particle_group GROUP] STYLE style_values [region REGION] [field keywords]

parsed word by word with the reference code's syntax and defaults into a configured SimplifiedFluidEngine.
Every keyword maps onto one engine attribute (COMMAND_KEYWORDS, doc/command-reference.md).
"""
import math
from typing import Any, Optional

from . import _simplifiedfluid
from .combinations import closestName
from .attributes import ATTRIBUTES, isPythonName

__all__ = ['enable_simplified_fluid_model', 'SimplifiedFluidCommandError', 'COMMAND_KEYWORDS', 'STYLES']

COMMAND_NAME = 'enable_simplified_fluid_model'
DEFAULT_VOLUME_FRACTION_MAX = next(a.default for a in ATTRIBUTES if a.name == 'volumeFractionMax')
_CHECKS = {a.name: a.check for a in ATTRIBUTES}


class SimplifiedFluidCommandError(ValueError):
    """A malformed command; the message names the word, its position and what was expected."""


# The reference code's styles, by the law each names. A law it does not have is a style of the law's
# own name: this project's extension.
REFERENCE_STYLES = {'SchillerNaumann': 'Schiller_Naumann', 'DiFelice': 'DiFelice', 'Zastawny': 'Zastawny', 'constCd': 'const_Cd'}
# Each law's parameters that have no default and must be given: obligatory words of its style, each a number.
_REQUIRED = {law: tuple(name for name, default, accepted, _ in parameters if default is None and not accepted['optional'])
             for law, parameters in _simplifiedfluid.lawParameters().items()}
# style -> (dragLaw, obligatory words), for every registered law; the obligatory words follow the
# style in any order.
STYLES = {REFERENCE_STYLES.get(law, law): (law, _REQUIRED[law] + ('fluid_viscosity', 'fluid_density'))
          for law in _simplifiedfluid.dragLawNames()}
EXTENSION_STYLES = tuple(style for style, (law, _) in STYLES.items() if law not in REFERENCE_STYLES)
STYLE_ATTRIBUTES = {'fluid_viscosity': 'fluidViscosity', 'fluid_density': 'fluidDensity',
                    **{word: word for words in _REQUIRED.values() for word in words}}

# keyword -> (engine attribute, kind of value). Kinds: 'number', 'integer', 'direction', 'yesno',
# 'label', 'group', 'region', 'mesh', 'buoyancy'.
COMMAND_KEYWORDS = {
    'id': ('label', 'label'),
    'particle_group': ('mask', 'group'),
    'region': ('region', 'region'),
    'cell_size_relative': ('cellSizeRelative', 'number'),
    'direction': ('direction', 'direction'),
    'resistance_ratio': ('resistanceRatio', 'number'),
    'volumefraction_threshold': ('volumeFractionThreshold', 'number'),
    'enable_voidfraction_correction': ('voidfractionCorrection', 'yesno'),
    'enable_volume_correction': ('volumeCorrection', 'yesno'),
    'attenuate': ('attenuate', 'number'),
    'nbins_comm': ('ghostBins', 'integer'),
    'verbosity_level': ('verbosity', 'integer'),
    'field_update_timestep': ('fieldUpdateInterval', 'integer'),
    'source_mesh': ('sourceMesh', 'mesh'),
    'reference_diameter': ('referenceDiameter', 'number'),  # this project's extension
    'buoyancy': ('buoyancy', 'buoyancy'),  # this project's extension
}
EXTENSION_KEYWORDS = ('reference_diameter', 'buoyancy')  # keywords the reference code does not have
# the command's buoyancy words -> the attribute's values
BUOYANCY_WORDS = {'none': 'none', 'hydrostatic': 'hydrostatic', 'pressure_gradient': 'pressureGradient'}
_BEFORE_STYLE = ('id', 'particle_group')
_KIND_EXPECTED = {'number': 'a number', 'integer': 'an integer', 'direction': 'x, y or z', 'yesno': 'yes or no',
                  'label': 'a command-ID', 'group': 'a group-ID', 'region': 'a region-ID', 'mesh': 'a mesh-ID',
                  'buoyancy': 'none, hydrostatic or pressure_gradient'}


class _Words:
    def __init__(self, command):
        self.words = command.split()
        if self.words and self.words[0] == COMMAND_NAME:
            self.words = self.words[1:]
        self.position = 0

    def fail(self, position, found, expected):
        word = f"word {position + 1} {found!r}" if found is not None else f"after word {position} (end of command)"
        raise SimplifiedFluidCommandError(f"{COMMAND_NAME}: {word}: expected {expected}")

    def peek(self):
        return self.words[self.position] if self.position < len(self.words) else None

    def take(self, expected):
        word = self.peek()
        if word is None:
            self.fail(self.position, None, expected)
        self.position += 1
        return word


def _value(words, keyword, kind, regions, meshes, groups):
    at = words.position
    word = words.take(f"{_KIND_EXPECTED[kind]} after '{keyword}'")
    if kind in ('number', 'integer'):
        try:
            value = float(word) if kind == 'number' else int(word)
        except ValueError:
            words.fail(at, word, f"{_KIND_EXPECTED[kind]} after '{keyword}'")
        if kind == 'number' and not math.isfinite(value):
            words.fail(at, word, f"a finite number after '{keyword}'")
        if keyword == 'nbins_comm' and value < 2:
            words.fail(at, word, "an integer >= 2 after 'nbins_comm' (the minimum, and default, is 2)")
        if keyword == 'verbosity_level' and value not in (0, 1, 2):
            words.fail(at, word, "0, 1 or 2 after 'verbosity_level'")
        if keyword == 'field_update_timestep' and value < 1:
            words.fail(at, word, "an integer >= 1 after 'field_update_timestep'")
        return value
    if kind == 'direction':
        if word not in ('x', 'y', 'z'):
            words.fail(at, word, "x, y or z after 'direction'")
        return word
    if kind == 'yesno':
        if word not in ('yes', 'no'):
            words.fail(at, word, f"yes or no after '{keyword}'")
        return word == 'yes'
    if kind == 'buoyancy':
        if word not in BUOYANCY_WORDS:
            spelling = next((f"; {word!r} is the attribute's spelling, the command's is {w}" for w, v in BUOYANCY_WORDS.items()
                             if v == word and v != w), '')
            words.fail(at, word, f"none, hydrostatic or pressure_gradient after 'buoyancy'{spelling}")
        return BUOYANCY_WORDS[word]
    if kind == 'label':
        if not isPythonName(word):
            words.fail(at, word, "a command-ID that is a Python name (letters, digits and _, not starting with a digit, not a "
                       "Python keyword): it becomes the engine's YADE label")
        return word
    table, what = {'group': (groups, 'group'), 'region': (regions, 'region'), 'mesh': (meshes, 'mesh')}[kind]
    if kind == 'group' and word == 'all':
        return 0  # every sphere
    if kind == 'region' and word == 'cell' and word not in table:
        return 'cell'  # the whole periodic cell (this project's extension)
    if word not in table:
        known = ', '.join(sorted(table)) or 'none given'
        extra = {'group': ', all', 'region': ', cell'}.get(kind, '')
        words.fail(at, word, f"a known {what}-ID (known: {known}{extra})")
    return table[word]


MOVING_REGION_KEYS = ('box', 'predicate', 'velocity', 'offset')


def _regionAttributes(name, value):
    """{'region': ..., 'regionMotion': ...} of a region given in `regions`: a box or predicate, or a
    moving region {'box' or 'predicate': ..., 'velocity': (vx, vy, vz) or 'offset': f(t)}."""
    if not isinstance(value, dict):
        return {'region': value}
    unknown = sorted(set(value) - set(MOVING_REGION_KEYS))
    shapes = [k for k in ('box', 'predicate') if k in value]
    motions = [k for k in ('velocity', 'offset') if k in value]
    if unknown or len(shapes) != 1 or len(motions) > 1:
        problem = f"unknown key {unknown[0]!r}" if unknown else 'give exactly one of box, predicate' if len(shapes) != 1 \
            else 'give at most one of velocity, offset'
        raise SimplifiedFluidCommandError(f"{COMMAND_NAME}: region {name!r}: {problem}; a moving region is a dict with 'box' "
                                          "((xmin,ymin,zmin),(xmax,ymax,zmax)) or 'predicate' (a yade.pack predicate), and "
                                          "'velocity' (vx, vy, vz) [m/s] or 'offset' (a callable of time giving the offset [m])")
    if 'offset' in value and not callable(value['offset']):
        raise SimplifiedFluidCommandError(f"{COMMAND_NAME}: region {name!r}: 'offset' must be a callable f(t) giving the offset [m], "
                                          f"got {value['offset']!r}")
    return {'region': value[shapes[0]], 'regionMotion': value[motions[0]] if motions else None}


def parseCommand(command, regions=None, meshes=None, groups=None):
    """The engine attributes a command sets, as a dict (no engine is built)."""
    regions, meshes, groups = regions or {}, meshes or {}, groups or {}
    words = _Words(command)
    attributes, seen = {}, {}

    def keyword(name):
        if name in seen:
            words.fail(words.position - 1, name, f"each keyword once ('{name}' is already word {seen[name] + 1})")
        seen[name] = words.position - 1
        attribute, kind = COMMAND_KEYWORDS[name]
        value = _value(words, name, kind, regions, meshes, groups)
        if attribute == 'mask' and not isinstance(value, int):  # a group given as ids
            attribute = 'ids'
        if attribute == 'region':
            attributes.update(_regionAttributes(words.words[words.position - 1], value))
        else:
            attributes[attribute] = value

    while words.peek() in _BEFORE_STYLE:
        keyword(words.take(''))
    at = words.position
    style = words.take(f"a style: {', '.join(STYLES)}")
    if style not in STYLES:
        spelling = next((f"; {style!r} is the attribute's spelling, the command's is {name}" for name, (law, _) in STYLES.items()
                         if law == style), '') or closestName(style, STYLES)
        words.fail(at, style, f"a style ({', '.join(STYLES)})" + (" or a command keyword (id, particle_group)" if at == 0 else '')
                   + spelling)
    dragLaw, obligatory = STYLES[style]
    attributes['dragLaw'] = dragLaw
    given = {}  # the style's obligatory words, in any order, each once
    while len(given) < len(obligatory):
        at = words.position
        word = words.peek()
        if word in given:
            words.fail(at, word, f"each obligatory word once ('{word}' is already word {given[word] + 1})")
        if word not in obligatory:
            missing = [w for w in obligatory if w not in given]
            what = (f"the obligatory word '{missing[0]}'" if len(missing) == 1 else
                    f"the obligatory words {', '.join(repr(w) for w in missing)} (in any order)")
            others = [name for name, (_, needed) in STYLES.items() if word in needed]
            words.fail(at, word, f"{what} of style {style}" + (f"; only {', '.join(others)} takes '{word}'" if others else ''))
        given[words.take('')] = at
        attribute, valueAt = STYLE_ATTRIBUTES[word], words.position
        value = _value(words, word, 'number', regions, meshes, groups)
        try:  # the attribute's own range, refused here with the word's place
            _CHECKS[attribute](attribute, value)
        except ValueError as error:
            words.fail(valueAt, words.words[valueAt], f"a value that {attribute} accepts after '{word}' ({error})")
        attributes[attribute] = value
    while words.peek() is not None:
        at = words.position
        name = words.take('')
        if name in _BEFORE_STYLE or name in STYLES or name not in COMMAND_KEYWORDS:
            valid = ', '.join(k for k in COMMAND_KEYWORDS if k not in _BEFORE_STYLE)
            place = ' (it goes before the style)' if name in _BEFORE_STYLE else ''
            words.fail(at, name, f"a field keyword{place}: {valid}" + _attributeHint(name))
        keyword(name)
    if 'region' not in attributes:
        words.fail(len(words.words), None, "the mandatory keyword 'region' and a region-ID")
    return attributes


def _attributeHint(word):
    """For a word the command does not have but the engine has as an attribute (symmetry_axis, or
    symmetryAxis): where to set it."""
    head, *rest = word.split('_')
    name = head + ''.join(part[:1].upper() + part[1:] for part in rest)
    if name not in _CHECKS or any(attribute == name for attribute, _ in COMMAND_KEYWORDS.values()):
        return ''
    return f"; the reference command has no word for {name}: set it on the engine the command returns (engine.{name} = ...)"


# The fields the reference code's particles see, which the command keeps for every law: the engine's
# 'auto' would make a bed's fields continuous (ModelSettings::resolved).
REFERENCE_FIELDS = {'fieldInterpolation': 'cell', 'voidFractionRefinement': 1}


def enable_simplified_fluid_model(command: str, regions: Optional[dict] = None, meshes: Optional[dict] = None,
                                  groups: Optional[dict] = None, insert: bool = False) -> Any:
    """Builds a SimplifiedFluidEngine from a command line of the reference DEM code.

    regions, meshes, groups: dicts from the names used in the command to a region (box or
    yade.pack predicate, or a moving region: a dict with 'box' or 'predicate', and 'velocity'
    (vx, vy, vz) or 'offset', a callable of time giving the offset), a source mesh (facet ids or a groupMask) and a particle group (a
    groupMask or a list of ids); the group name 'all' means every sphere. With insert=True the
    engine is also put into O.engines just before NewtonIntegrator. A malformed command raises
    SimplifiedFluidCommandError and leaves O.engines as it was; so does, when the scene already has
    bodies, anything the engine's first step would refuse in it (engine.checkScene()): a grid of
    too many cells, a region thinner than a particle, a source mesh with no facet."""
    from yade import wrapper

    from .engine import SimplifiedFluidEngine, SimplifiedFluidError

    attributes: dict[str, Any] = {**REFERENCE_FIELDS, **parseCommand(command, regions, meshes, groups)}
    threshold = attributes.get('volumeFractionThreshold', 1.0)
    if DEFAULT_VOLUME_FRACTION_MAX < threshold < 1:
        attributes['volumeFractionMax'] = threshold  # the clip must let the threshold be reached
    O = wrapper.Omega()
    try:
        engine = SimplifiedFluidEngine(**attributes)
        if len(O.bodies):  # what the first step would refuse in this scene is refused here
            engine.checkScene()
    except (ValueError, SimplifiedFluidError) as error:
        raise SimplifiedFluidCommandError(f"{COMMAND_NAME}: {error}") from None
    if insert:
        engines = list(O.engines)
        newton = [k for k, e in enumerate(engines) if isinstance(e, wrapper.NewtonIntegrator)]
        if not newton:
            raise SimplifiedFluidCommandError(f"{COMMAND_NAME}: insert=True needs a NewtonIntegrator in O.engines to go before")
        O.engines = engines[:newton[0]] + [engine] + engines[newton[0]:]
    return engine


_TYPES = {'number': 'float', 'integer': 'int', 'direction': "'x', 'y' or 'z'", 'yesno': 'bool (yes/no)', 'label': 'str',
          'group': 'groupMask or ids', 'region': 'box, predicate or moving region (dict)', 'mesh': 'facet ids or groupMask',
          'buoyancy': "'none', 'hydrostatic' or 'pressureGradient' (command: none, hydrostatic, pressure_gradient)"}
BEYOND_THE_PAGE = [
    ('buoyancy (command: buoyancy)', "'none' (the reference code), 'hydrostatic' or 'pressureGradient' (needed for hindered "
     "settling and fluidisation): this project's extension, also a command keyword, whose values are none, hydrostatic and "
     "pressure_gradient"),
    ('inflowVelocity', 'superficial inflow through every level, for fluidised beds'),
    ('volumeFractionMethod', "'overlap' binning, volume-conserving to round-off"),
    ('regionMotion', 'a moving region as a velocity or a callable of time (the reference code: dynamic regions); from the command, a dict in `regions`'),
    ('volumeFractionMax', 'the clip of the volume fraction, counted in clippedCells'),
    ('zastawnyCoefficients, symmetryAxis', "Zastawny's coefficient set and the particle axis"),
    ('referenceDiameter (command: reference_diameter)', "the cell size without particles: this project's extension, also a "
     'command keyword; without it a group with no particle yet waits, and the grid is sized at the first step with particles'),
    ('flowModel, inflowMask', "the pressure model, a three-dimensional field from one potential solve (this project's "
     'extension), and the part of the floor a jet enters through; the command keeps the level model'),
    ('pressureSolver', "how the pressure model's system is solved: Eigen's IC, or PETSc's multigrid (GAMG, BoomerAMG, GMG)"),
    ('meshRole', "whether a closed sourceMesh's interior is a solid or a container holding the fluid"),
    ('fieldInterpolation, voidFractionRefinement, smoothing', 'fields continuous at the particle, for expanded beds: the '
     "fluid velocity interpolated, a finer void fraction, the binned fields smoothed; the engine's 'auto' chooses the first "
     "two for the laws that read the void fraction, and the command keeps the reference's ('cell' and 1)"),
    ('dragIntegration', "'implicit': the drag's exact response over the step, stable for any O.dt"),
    ('meshSamples, volumeSamples', 'sampling of meshes and regions'),
    ('followRecorder', "the fields join a VTKRecorder's output and a .pvd of both (the reference code: the fields in the "
     "simulation's .pvd); with no recorder and no vtkPeriod nothing is written"),
    ('vtkPeriod, vtkPrefix, writeVTK', 'VTK ImageData and a .pvd series of the fields alone'),
    ('bridge', "'native' or 'python' path to YADE"),
]


def referenceTable():
    """doc/command-reference.md: every keyword, its engine attribute, type, default and meaning."""
    byName = {a.name: a for a in ATTRIBUTES}
    lines = ['# `enable_simplified_fluid_model` in YADE', '',
             'Generated by `scripts/make_references.py` from `py/simplifiedfluid/command.py` and',
             '`attributes.py`; a test checks that it is up to date.', '',
             '    simplifiedfluid.enable_simplified_fluid_model(command, regions={...}, meshes={...}, groups={...}, insert=False)',
             '', '## Styles', '', '| style | dragLaw | obligatory words |', '|---|---|---|']
    for style, (law, words) in STYLES.items():
        lines.append(f"| `{style}` | `{law}` | {', '.join(f'`{w}` value' for w in words)} |")
    lines += ['', f"{', '.join(f'`{name}`' for name in EXTENSION_STYLES)} are this project's extension, not styles of the reference code.",
              '', 'The obligatory words set `fluidViscosity` (kinematic, [m^2/s]), `fluidDensity` [kg/m^3] and `Cd` [-].',
              'They follow the style, each with its value, in any order: `const_Cd fluid_density 1000 Cd 0.47',
              'fluid_viscosity 1e-6` is `const_Cd Cd 0.47 fluid_viscosity 1e-6 fluid_density 1000`.', '',
              'The command spells the laws as the reference code does (`Schiller_Naumann`, `const_Cd`), the attribute',
              '`dragLaw` without the underscore (`SchillerNaumann`, `constCd`). Each place refuses the other\'s',
              'spelling and names its own; the same holds for `buoyancy pressure_gradient` and `buoyancy=\'pressureGradient\'`.', '',
              '## Keywords', '', '`id` and `particle_group` come before the style; every other keyword after the style\'s obligatory words,',
              'in any order.', '',
              '| keyword | attribute | type | default | what it does |', '|---|---|---|---|---|']
    for keyword, (attribute, kind) in COMMAND_KEYWORDS.items():
        if attribute == 'label':  # YADE's own engine attribute
            default, doc = "''", "The engine's YADE label: with it the engine is reachable as a global of that name."
        else:
            a = byName[attribute]
            default, doc = ("'all' (mask 0)" if attribute == 'mask' else repr(a.default)), a.doc
        if keyword in EXTENSION_KEYWORDS:
            doc = f"This project's extension, not a keyword of the reference code. {doc}"
        lines.append(f"| `{keyword}` | `{attribute}` | {_TYPES[kind]} | {default} | {doc} |")
    lines += ['', "`particle_group all` means every sphere. A group name from `groups` maps to `mask` (an integer)",
              "or to `ids` (a list). Region and mesh names are looked up in `regions` and `meshes`.", '',
              'A region may move, as the reference code\'s dynamic regions do: in `regions` it is then a dict',
              "with `'box'` (or `'predicate'`) and `'velocity'`, a constant velocity (vx, vy, vz) [m/s] from",
              "O.time = 0, or `'offset'`, a callable f(t) giving the offset [m] at time t. This sets `region` and",
              "`regionMotion`: for example `regions={'water': {'box': ((0, 0, 0), (1, 1, 1)), 'velocity': (0, 0, 0.1)}}`.", '',
              '## Where the YADE engine goes beyond the reference code', '', '| attribute | what |', '|---|---|']
    lines += [f'| `{name}` | {what} |' for name, what in BEYOND_THE_PAGE]
    lines += ['', 'The command-ID after `id` becomes the engine\'s YADE label, so it must be a Python name: letters,',
              'digits and `_`, not starting with a digit, not a Python keyword. Any other ID is refused at the command.', '',
              f'Volume fractions are clipped at `volumeFractionMax` ({DEFAULT_VOLUME_FRACTION_MAX}) before they enter any formula. A',
              f'`volumefraction_threshold` between {DEFAULT_VOLUME_FRACTION_MAX} and 1 raises the clip to the threshold, so that',
              'any threshold in (0, 1] can be reached; 1 means never.']
    return '\n'.join(lines) + '\n'
