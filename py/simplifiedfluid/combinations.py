"""The rules between settings: which attributes belong to which drag law or flow model, and which
pairs exclude each other. They are checked when a value is set, on the values the engine would
hold after the change, so that a step never refuses what was accepted.

A change is one call: a single attribute set, the constructor's keywords, or engine.set(...), whose
values are taken together, in any order. Changing dragLaw (or flowModel) clears what only the old
law (or model) reads and that the same change does not set; the engine says so.
"""
import difflib

from . import _simplifiedfluid

__all__ = ['LAW_PARAMETERS', 'MODEL_PARAMETERS', 'VOID_FRACTION_LAWS', 'resolveChange', 'closestName']

# The attributes only one drag law reads: the parameters each law declares (lawParameters()).
LAW_PARAMETERS = {name: law for law, parameters in _simplifiedfluid.lawParameters().items() for name, _, _, _ in parameters}
# The settings only one flow model reads, as each model declares them.
MODEL_PARAMETERS = {p: model for model, t in _simplifiedfluid.flowModelTraits().items() for p in t['parameters']}
# The laws whose coefficient reads the void fraction.
VOID_FRACTION_LAWS = tuple(_simplifiedfluid.voidFractionLawNames())
# Set together: one call that gives several values at once.
_TOGETHER = "give both in one call, e.g. engine.set({})"


def closestName(word, names):
    """' (did you mean X?)' for the name in `names` closest to `word`, or '' when none is close."""
    if not isinstance(word, str):
        return ''
    lowered = {n.lower(): n for n in map(str, names)}
    match = difflib.get_close_matches(word.lower().replace('_', ''), [n.replace('_', '') for n in lowered], n=1, cutoff=0.6)
    if not match:
        return ''
    name = next(n for k, n in lowered.items() if k.replace('_', '') == match[0])
    return f" (did you mean {name!r}?)"


def _owned(owners, selector, values, defaults):
    """The attributes of `owners` set away from their default while `selector` is not their owner."""
    return [name for name, owner in owners.items() if values[name] != defaults[name] and values[selector] != owner]


def resolveChange(current, changes, defaults):
    """The values after `changes` (name -> checked value) applied to `current` (every attribute's
    value, pending ones included). Returns (values, cleared): cleared maps each attribute the change
    resets to its default to the value it had. Raises ValueError naming the keyword at fault."""
    values = {**current, **changes}
    cleared = {}
    for selector, owners in (('dragLaw', LAW_PARAMETERS), ('flowModel', MODEL_PARAMETERS)):
        if selector in changes and changes[selector] != current[selector]:
            for name in _owned(owners, selector, values, defaults):
                if name not in changes:
                    cleared[name] = values[name]
                    values[name] = defaults[name]
        for name in _owned(owners, selector, values, defaults):
            owner = owners[name]
            together = _TOGETHER.format(f'{selector}={owner!r}, {name}=...')
            fix = together if name in changes else f"set {name}=None, or {together}"
            raise ValueError(f"{name}: only {selector}={owner!r} reads it, and {selector} is {values[selector]!r}; {fix}")
    if values['dragLaw'] == 'constCd' and values['Cd'] is None:
        raise ValueError("Cd: required when dragLaw='constCd' (a positive drag coefficient); "
                         + _TOGETHER.format("dragLaw='constCd', Cd=0.44"))
    threshold, clip = values['volumeFractionThreshold'], values['volumeFractionMax']
    if clip < threshold < 1:
        together = _TOGETHER.format(f"volumeFractionMax={threshold}, volumeFractionThreshold={threshold}")
        if 'volumeFractionMax' in changes and 'volumeFractionThreshold' not in changes:
            raise ValueError(f"volumeFractionMax: {clip} clips every volume fraction below volumeFractionThreshold={threshold}, "
                             f"which then can never be reached; raise it, or {together}")
        raise ValueError(f"volumeFractionThreshold: {threshold} can never be reached because volume fractions are clipped "
                         f"to volumeFractionMax={clip}; lower it, use 1 (never), or {together}")
    readers = VOID_FRACTION_LAWS
    if values['voidFractionRefinement'] == 2 and values['dragLaw'] not in readers:
        raise ValueError(f"voidFractionRefinement: only the laws that read the void fraction ({', '.join(readers)}) use it, "
                         f"and dragLaw is {values['dragLaw']!r}; set voidFractionRefinement='auto' (which chooses by the law) or 1, "
                         "or " + _TOGETHER.format("dragLaw='DiFelice', voidFractionRefinement=2"))
    if values['voidFractionRefinement'] == 2 and values['fieldInterpolation'] == 'cell':
        raise ValueError("voidFractionRefinement: 2 reads the fluid flux interpolated between the cell centres, and "
                         "fieldInterpolation='cell' asks for the cell's own velocity; set voidFractionRefinement=1, or "
                         + _TOGETHER.format("fieldInterpolation='trilinear', voidFractionRefinement=2"))
    if values['voidFractionRefinement'] == 2 and not values['voidfractionCorrection']:
        raise ValueError(f"voidFractionRefinement: {values['voidFractionRefinement']} refines the interpolated void fraction, "
                         "and voidfractionCorrection=False asks for the cell's own; set voidFractionRefinement=1, or "
                         + _TOGETHER.format("voidfractionCorrection=True, voidFractionRefinement=2"))
    if values['ids'] is not None and values['mask'] != 0:
        raise ValueError("ids, mask: give one of them; ids selects the group explicitly, mask by groupMask "
                         "(e.g. engine.set(ids=None, mask=1))")
    return values, cleared
