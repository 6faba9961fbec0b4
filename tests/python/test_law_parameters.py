"""The drag laws' own attributes are what the laws declare in the core (lawParameters()): the same
names, owners and defaults, checks that keep to the declared ranges, and a model that refuses, by
keyword, what the declaration refuses; and the help of dragLaw and flowModel built from what each law
and each model declares of itself."""
import math

import pytest

import simplifiedfluid as sf
from simplifiedfluid.attributes import configureModel
from simplifiedfluid.combinations import LAW_PARAMETERS
from simplifiedfluid.region import normaliseRegion
from simplifiedfluid.settings import ATTRIBUTE, DEFAULTS
from simplifiedfluid.stepper import FluidModel

EXPORT = sf.lawParameters()
DECLARED = [(law, name, default, accepted) for law, parameters in EXPORT.items() for name, default, accepted, _ in parameters]


def test_the_export_names_every_law_and_the_parameters_of_constCd_and_Zastawny():
    assert list(EXPORT) == sf.dragLawNames()
    assert [(law, name, default) for law, name, default, _ in DECLARED if law in ('Zastawny', 'constCd')] == \
        [('Zastawny', 'zastawnyCoefficients', 'ellipsoid5:4'), ('Zastawny', 'symmetryAxis', None), ('constCd', 'Cd', None)]
    assert EXPORT['SchillerNaumann'] == [] and EXPORT['DiFelice'] == []
    assert EXPORT['constCd'][0][2] == {'count': 1, 'lower': 0.0, 'lowerInclusive': False, 'nonZero': False, 'words': [],
                                       'optional': False, 'numbersName': ''}


def test_the_python_table_is_the_export():
    assert LAW_PARAMETERS == {name: law for law, name, _, _ in DECLARED}
    assert {name: ATTRIBUTE[name].default for _, name, _, _ in DECLARED} == {name: default for _, name, default, _ in DECLARED}
    assert ATTRIBUTE['Cd'].accepts == 'a number > 0, or None'
    assert ATTRIBUTE['zastawnyCoefficients'].accepts == "'ellipsoid5:4', 'ellipsoid5:2', or 9 numbers a0..a8"
    assert ATTRIBUTE['symmetryAxis'].accepts == 'None, or a non-zero vector (x, y, z)'
    assert {name: ATTRIBUTE[name].doc for _, name, _, _ in DECLARED} == \
        {name: f'{text} Input.' for parameters in EXPORT.values() for name, _, _, text in parameters}
    assert ATTRIBUTE['Cd'].doc == "Drag coefficient for 'constCd' [-]; required by that law. Input."


def test_flowModel_help_names_each_model_with_its_description():
    traits = sf.flowModelTraits()
    assert list(traits) == sf.flowModelNames()
    assert ATTRIBUTE['flowModel'].doc == 'How the flow field is found: ' + '; '.join(
        f"'{name}', {t['description']}" for name, t in traits.items()) + '. Input.'
    assert "'level', one dimension, each level's flux shared by its open cells (the reference model)" in ATTRIBUTE['flowModel'].doc


def test_dragLaw_help_names_each_law_with_its_description():
    descriptions = sf.dragLawDescriptions()
    assert list(descriptions) == sf.dragLawNames()
    assert ATTRIBUTE['dragLaw'].doc == 'Drag law [-]: ' + '; '.join(f"'{law}', {text}" for law, text in descriptions.items()) + '. Input.'
    assert "'Gidaspow', dense suspensions: Ergun below eps = 0.8, Wen-Yu above" in ATTRIBUTE['dragLaw'].doc
    assert ATTRIBUTE['voidfractionCorrection'].doc.startswith(
        f"Interpolate the void fraction trilinearly at the particle (the laws that read it: {', '.join(sf.voidFractionLawNames())})")


def _outside(accepted):
    """A value just outside the declared range, and one inside it."""
    count, low = accepted['count'], accepted['lower']
    inside = (low + 0.5 if math.isfinite(low) else 0.5,) * count
    if accepted['nonZero']:
        return (0.0,) * count, inside
    if math.isfinite(low) and not accepted['lowerInclusive']:
        return (low,) * count, inside
    return (1.0,) * (count + 1), inside


@pytest.mark.parametrize('law, name, default, accepted', DECLARED, ids=[d[1] for d in DECLARED])
def test_each_check_keeps_to_the_declared_range(law, name, default, accepted):
    check = ATTRIBUTE[name].check
    assert check(name, default) == (tuple(default) if isinstance(default, (list, tuple)) else default)
    outside, inside = _outside(accepted)
    value = inside[0] if accepted['count'] == 1 else inside
    assert check(name, value) == value
    with pytest.raises(ValueError, match=f'^{name}: '):
        check(name, outside[0] if accepted['count'] == 1 else outside)
    for word in accepted['words']:
        assert check(name, word) == word
    if accepted['words']:
        with pytest.raises(ValueError, match=f"^{name}: unknown 'sphere'"):
            check(name, 'sphere')


def _values(**changes):
    values = {**DEFAULTS, 'region': normaliseRegion(((0, 0, 0), (0.1, 0.1, 0.2))), **changes}
    return values


@pytest.mark.parametrize('law, name, default, accepted', DECLARED, ids=[d[1] for d in DECLARED])
def test_the_model_refuses_by_keyword_what_the_declaration_refuses(law, name, default, accepted):
    model = FluidModel()
    outside, inside = _outside(accepted)
    configureModel(model, _values(dragLaw=law, **{name: inside[0] if accepted['count'] == 1 else inside}))
    with pytest.raises(ValueError, match=f'^{name}: '):
        configureModel(model, _values(dragLaw=law, **{name: outside[0] if accepted['count'] == 1 else outside}))


def test_settings_are_taken_whole_or_not_at_all():
    model = FluidModel()
    configureModel(model, _values(dragLaw='constCd', Cd=0.5, dragIntegration='implicit'))
    assert model.implicitDrag() is True
    with pytest.raises(ValueError, match="^Cd: required; accepted: a number > 0$"):
        configureModel(model, _values(dragLaw='constCd', Cd=None, dragIntegration='explicit'))
    assert model.implicitDrag() is True  # the refused settings changed nothing
    with pytest.raises(ValueError, match="^settings: 'cellSizeRelative' is missing$"):
        model.apply({'dragLaw': 'SchillerNaumann', 'Cd': None})
