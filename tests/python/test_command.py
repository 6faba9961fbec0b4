"""The reference command, enable_simplified_fluid_model, parsed into a SimplifiedFluidEngine."""
import re
import warnings

import numpy as np
import pytest
from yade import geom, pack, utils, wrapper

import simplifiedfluid as sf
from simplifiedfluid.command import COMMAND_KEYWORDS, EXTENSION_STYLES, REFERENCE_FIELDS, STYLES, parseCommand

from scenes import randomCloud, standardEngines

WATER = ((0, 0, 0), (0.2, 0.2, 0.4))
REGIONS, MESHES, GROUPS = {'water': WATER}, {'myMesh': [1, 2, 3]}, {'grains': 0b10, 'few': [4, 5, 6]}
PAGE_EXAMPLE = ('enable_simplified_fluid_model particle_group all Schiller_Naumann fluid_viscosity 0.0002 '
                'fluid_density 1000 region water source_mesh myMesh')


def build(command, **kw):
    return sf.enable_simplified_fluid_model(command, regions=REGIONS, meshes=MESHES, groups=GROUPS, **kw)


def test_page_example_gives_the_documented_defaults_and_the_given_values():
    e = build(PAGE_EXAMPLE)
    assert (e.dragLaw, e.fluidViscosity, e.fluidDensity, e.mask, e.sourceMesh) == ('SchillerNaumann', 2e-4, 1000, 0, (1, 2, 3))
    assert (e.region.lower, e.region.upper) == WATER
    defaults = sf.SimplifiedFluidEngine()
    for name in ('cellSizeRelative', 'direction', 'resistanceRatio', 'volumeFractionThreshold', 'voidfractionCorrection',
                 'volumeCorrection', 'attenuate', 'ghostBins', 'verbosity', 'fieldUpdateInterval', 'label'):
        assert getattr(e, name) == getattr(defaults, name), name
    assert (e.cellSizeRelative, e.direction, e.resistanceRatio, e.volumeFractionThreshold, e.attenuate) == (5, 'z', 10, 1, 1)
    assert (e.voidfractionCorrection, e.volumeCorrection, e.ghostBins, e.verbosity, e.fieldUpdateInterval) == (True, False, 2, 2, 1)


ROUND_TRIP = {
    'id': ('fluid1', 'label', 'fluid1'),
    'particle_group': ('grains', 'mask', 0b10),
    'region': ('water', 'region', None),
    'cell_size_relative': ('3.5', 'cellSizeRelative', 3.5),
    'direction': ('x', 'direction', 'x'),
    'resistance_ratio': ('4', 'resistanceRatio', 4.0),
    'volumefraction_threshold': ('0.6', 'volumeFractionThreshold', 0.6),
    'enable_voidfraction_correction': ('no', 'voidfractionCorrection', False),
    'enable_volume_correction': ('yes', 'volumeCorrection', True),
    'attenuate': ('0.5', 'attenuate', 0.5),
    'nbins_comm': ('3', 'ghostBins', 3),
    'verbosity_level': ('1', 'verbosity', 1),
    'field_update_timestep': ('7', 'fieldUpdateInterval', 7),
    'source_mesh': ('myMesh', 'sourceMesh', (1, 2, 3)),
    'reference_diameter': ('0.004', 'referenceDiameter', 0.004),
    'buoyancy': ('pressure_gradient', 'buoyancy', 'pressureGradient'),
}


def test_every_keyword_has_a_round_trip_case():
    assert set(ROUND_TRIP) == set(COMMAND_KEYWORDS)


@pytest.mark.parametrize('keyword', sorted(ROUND_TRIP))
def test_every_keyword_round_trips(keyword):
    word, attribute, expected = ROUND_TRIP[keyword]
    before = f'{keyword} {word} ' if keyword in ('id', 'particle_group') else ''
    after = f' {keyword} {word}' if keyword not in ('id', 'particle_group', 'region') else ''
    e = build(f'{before}DiFelice fluid_viscosity 1e-6 fluid_density 1000 region water{after}')
    assert getattr(e, attribute) == (expected if expected is not None else e.region)
    assert COMMAND_KEYWORDS[keyword][0] == attribute


def test_the_styles_are_the_reference_codes_and_one_for_each_other_law():
    reference = {'Schiller_Naumann': 'SchillerNaumann', 'DiFelice': 'DiFelice', 'Zastawny': 'Zastawny', 'const_Cd': 'constCd'}
    assert {style: law for style, (law, _) in STYLES.items() if style in reference} == reference
    assert STYLES['const_Cd'][1] == ('Cd', 'fluid_viscosity', 'fluid_density')
    assert STYLES['DiFelice'][1] == ('fluid_viscosity', 'fluid_density')
    assert sorted(law for law, _ in STYLES.values()) == sorted(sf.dragLawNames())
    assert EXTENSION_STYLES == tuple(style for style in STYLES if style not in reference)
    assert {'BVK', 'Gidaspow'} <= set(EXTENSION_STYLES)


# The reference code's four styles, and each law it does not have as a style of the law's own name.
@pytest.mark.parametrize('style, law', [('Schiller_Naumann', 'SchillerNaumann'), ('DiFelice', 'DiFelice'),
                                        ('Zastawny', 'Zastawny'), ('const_Cd Cd 0.47', 'constCd')]
                         + [(law, law) for law in sf.dragLawNames() if law not in ('SchillerNaumann', 'DiFelice', 'Zastawny', 'constCd')])
def test_styles(style, law):
    e = build(f'{style} fluid_viscosity 1e-6 fluid_density 998 region water')
    assert (e.dragLaw, e.fluidViscosity, e.fluidDensity) == (law, 1e-6, 998)
    assert e.Cd == (0.47 if law == 'constCd' else None)


@pytest.mark.parametrize('style', ['DiFelice fluid_density 998 fluid_viscosity 1e-6',
                                   'const_Cd fluid_viscosity 1e-6 Cd 0.47 fluid_density 998',
                                   'const_Cd fluid_density 998 fluid_viscosity 1e-6 Cd 0.47'])
def test_the_obligatory_words_come_in_any_order(style):
    e = build(f'{style} region water')
    assert (e.fluidViscosity, e.fluidDensity) == (1e-6, 998)
    assert e.Cd == (0.47 if style.startswith('const_Cd') else None)


@pytest.mark.parametrize('word, value', [('none', 'none'), ('hydrostatic', 'hydrostatic'),
                                         ('pressure_gradient', 'pressureGradient')])
def test_buoyancy_from_the_command(word, value):
    e = build(f'DiFelice fluid_viscosity 1e-6 fluid_density 1000 region water buoyancy {word}')
    assert e.buoyancy == value


def test_the_default_buoyancy_of_the_command_is_the_reference_codes():
    assert build('DiFelice fluid_viscosity 1e-6 fluid_density 1000 region water').buoyancy == 'none'


@pytest.mark.parametrize('attribute, commandSpelling, attributeSpelling', [
    ('dragLaw', 'Schiller_Naumann', 'SchillerNaumann'), ('dragLaw', 'const_Cd', 'constCd'),
    ('buoyancy', 'pressure_gradient', 'pressureGradient')])
def test_the_attribute_refuses_the_commands_spelling_and_names_its_own(attribute, commandSpelling, attributeSpelling):
    with pytest.raises(ValueError, match=f"{attribute}: unknown '{commandSpelling}' \\(did you mean '{attributeSpelling}'\\?\\)"):
        sf.SimplifiedFluidEngine(**{attribute: commandSpelling})


def test_a_group_given_by_ids():
    assert build('particle_group few DiFelice fluid_viscosity 1e-6 fluid_density 1 region water').ids == (4, 5, 6)


MALFORMED = [
    ('', "end of command): expected a style"),
    ('Stokes fluid_viscosity 1 fluid_density 1 region water', "word 1 'Stokes': expected a style (Schiller_Naumann"),
    ('particle_group all Stokes fluid_viscosity 1 fluid_density 1 region water', "word 3 'Stokes': expected a style"),
    ('DiFelice region water', "word 2 'region': expected the obligatory words 'fluid_viscosity', 'fluid_density' (in any order) "
     "of style DiFelice"),
    ('DiFelice fluid_density 1 region water', "word 4 'region': expected the obligatory word 'fluid_viscosity' of style DiFelice"),
    ('DiFelice fluid_density 1 fluid_density 2 fluid_viscosity 1 region water',
     "word 4 'fluid_density': expected each obligatory word once ('fluid_density' is already word 2)"),
    ('DiFelice Cd 0.4 fluid_viscosity 1 fluid_density 1 region water', "word 2 'Cd': expected the obligatory words 'fluid_viscosity', "
     "'fluid_density' (in any order) of style DiFelice; only const_Cd takes 'Cd'"),
    ('Zastawny fluid_viscosity 1 fluid_density 1 region water symmetry_axis 0 0 1',
     "word 8 'symmetry_axis': expected a field keyword: region, cell_size_relative, direction"),
    ('Zastawny fluid_viscosity 1 fluid_density 1 region water symmetry_axis 0 0 1',
     "; the reference command has no word for symmetryAxis: set it on the engine the command returns (engine.symmetryAxis = ...)"),
    ('const_Cd Cd -1 fluid_viscosity 1 fluid_density 1 region water',
     "word 3 '-1': expected a value that Cd accepts after 'Cd' (Cd: must be > 0"),
    ('DiFelice fluid_viscosity 1 fluid_density -3 region water',
     "word 5 '-3': expected a value that fluidDensity accepts after 'fluid_density' (fluidDensity: must be >= 0"),
    ('DiFelice fluid_viscosity 1 region water', "word 4 'region': expected the obligatory word 'fluid_density'"),
    ('const_Cd fluid_viscosity 1 fluid_density 1 region water', "word 6 'region': expected the obligatory word 'Cd' of style const_Cd"),
    ('SchillerNaumann fluid_viscosity 1 fluid_density 1 region water',
     f"word 1 'SchillerNaumann': expected a style ({', '.join(STYLES)}) or a command keyword "
     "(id, particle_group); 'SchillerNaumann' is the attribute's spelling, the command's is Schiller_Naumann"),
    ('id a constCd Cd 1 fluid_viscosity 1 fluid_density 1 region water',
     f"word 3 'constCd': expected a style ({', '.join(STYLES)}); 'constCd' is the attribute's "
     "spelling, the command's is const_Cd"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water buoyancy pressureGradient',
     "word 9 'pressureGradient': expected none, hydrostatic or pressure_gradient after 'buoyancy'; 'pressureGradient' is the "
     "attribute's spelling, the command's is pressure_gradient"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water buoyancy archimedes',
     "word 9 'archimedes': expected none, hydrostatic or pressure_gradient after 'buoyancy'"),
    ('const_Cd Cd fluid_viscosity 1 fluid_density 1 region water', "word 3 'fluid_viscosity': expected a number after 'Cd'"),
    ('DiFelice fluid_viscosity', "after word 2 (end of command): expected a number after 'fluid_viscosity'"),
    ('DiFelice fluid_viscosity abc fluid_density 1 region water', "word 3 'abc': expected a number after 'fluid_viscosity'"),
    ('DiFelice fluid_viscosity 1 fluid_density nan region water', "word 5 'nan': expected a finite number"),
    ('DiFelice fluid_viscosity 1 fluid_density 1', "(end of command): expected the mandatory keyword 'region'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region', "after word 6 (end of command): expected a region-ID after 'region'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region sea', "word 7 'sea': expected a known region-ID (known: water, cell)"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water source_mesh other', "word 9 'other': expected a known mesh-ID (known: myMesh)"),
    ('particle_group sand DiFelice fluid_viscosity 1 fluid_density 1 region water', "word 2 'sand': expected a known group-ID (known: few, grains, all)"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water region water', "word 8 'region': expected each keyword once ('region' is already word 6)"),
    ('id a id b DiFelice fluid_viscosity 1 fluid_density 1 region water', "word 3 'id': expected each keyword once"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water nbins_comm 1', "word 9 '1': expected an integer >= 2 after 'nbins_comm'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water nbins_comm 2.5', "word 9 '2.5': expected an integer after 'nbins_comm'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water direction w', "word 9 'w': expected x, y or z after 'direction'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water enable_volume_correction maybe', "word 9 'maybe': expected yes or no"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water verbosity_level 3', "word 9 '3': expected 0, 1 or 2 after 'verbosity_level'"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water field_update_timestep 0', "word 9 '0': expected an integer >= 1"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water colour blue', "word 8 'colour': expected a field keyword: region, cell_size_relative"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water particle_group all', "word 8 'particle_group': expected a field keyword (it goes before the style)"),
    ('DiFelice fluid_viscosity -1 fluid_density 1 region water', "fluidViscosity: must be >= 0"),
    ('DiFelice fluid_viscosity 1 fluid_density 1 region water cell_size_relative 0', "cellSizeRelative: must be > 0"),
]


@pytest.mark.parametrize('command, message', MALFORMED, ids=[f'case{k}' for k in range(len(MALFORMED))])
def test_malformed_commands_raise_and_leave_the_engines_alone(O, command, message):
    O.engines = standardEngines(wrapper.PyRunner(command='pass'))
    before = [type(e) for e in O.engines]
    with pytest.raises(sf.SimplifiedFluidCommandError) as error:
        build(command, insert=True)
    assert message in str(error.value)
    assert str(error.value).count('\n') == 0  # one line
    assert [type(e) for e in O.engines] == before


def test_insert_puts_the_engine_just_before_newton(O):
    O.engines = standardEngines(wrapper.PyRunner(command='pass'))
    e = build(PAGE_EXAMPLE.replace(' source_mesh myMesh', ''), insert=True)
    assert O.engines[-2] is e and isinstance(O.engines[-1], wrapper.NewtonIntegrator)


def test_a_command_and_keyword_arguments_give_identical_drag(O):
    """The command keeps the reference's fields, the cells' own values: the engine given the same
    keywords and those fields gives the same drag to the last bit."""
    assert REFERENCE_FIELDS == {'fieldInterpolation': 'cell', 'voidFractionRefinement': 1}
    forces = []
    for how in ('command', 'keywords'):
        O.reset()
        ids = randomCloud(O, 300, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), seed=4, speed=0.05)
        if how == 'command':
            O.engines = standardEngines(wrapper.PyRunner(command='pass'))
            build('id water particle_group all DiFelice fluid_viscosity 1e-6 fluid_density 1000 region water '
                  'cell_size_relative 2 resistance_ratio 5 field_update_timestep 2', insert=True)
        else:
            O.engines = standardEngines(sf.SimplifiedFluidEngine(label='water', dragLaw='DiFelice', fluidViscosity=1e-6,
                                                                 fluidDensity=1000, region=WATER, cellSizeRelative=2,
                                                                 resistanceRatio=5, fieldUpdateInterval=2,
                                                                 **REFERENCE_FIELDS))
        O.dt = 1e-4
        history = []
        for _ in range(100):
            O.step()
            history.append([tuple(O.engines[-2].dragForce(i)) for i in ids])
        forces.append(np.array(history))
    assert np.any(forces[0] != 0)
    assert np.array_equal(forces[0], forces[1])


def test_the_reference_table_in_doc_is_up_to_date():
    import os
    from simplifiedfluid.command import referenceTable
    path = os.path.join(os.path.dirname(__file__), '..', '..', 'doc', 'command-reference.md')
    with open(path) as f:
        assert f.read() == referenceTable(), 'run scripts/make_references.py'


def test_every_engine_input_is_a_command_keyword_or_listed_beyond_the_reference():
    """doc/command-reference.md tells a user of the command what the engine adds: every input
    attribute is reached by a keyword, by a style's words (the law and its values), or has a row of
    the table beyond the reference code."""
    from simplifiedfluid.attributes import ATTRIBUTES
    from simplifiedfluid.command import BEYOND_THE_PAGE, COMMAND_KEYWORDS
    byKeyword = {attribute for attribute, _ in COMMAND_KEYWORDS.values()}
    byStyle = {'dragLaw', 'Cd', 'fluidDensity', 'fluidViscosity', 'ids'}
    listed = {name.strip() for row, _ in BEYOND_THE_PAGE for name in row.split(' (')[0].split(',')}
    assert listed - {a.name for a in ATTRIBUTES} == {'writeVTK'}  # a method; every other row names an attribute
    assert [a.name for a in ATTRIBUTES if a.name not in byKeyword | byStyle | listed] == []


@pytest.mark.parametrize('commandId', ['my-fluid', '1st', 'for', 'a.b'])
def test_an_id_that_cannot_be_a_label_is_refused_at_the_command(O, commandId):
    """The ID becomes the engine's YADE label, which YADE maps to a Python name: any other ID is a
    clear error at the command, never a SyntaxError later inside YADE."""
    with pytest.raises(sf.SimplifiedFluidCommandError, match=f"word 2 '{re.escape(commandId)}': expected a command-ID that is a Python name"):
        sf.enable_simplified_fluid_model(f'id {commandId} Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water',
                                         regions={'water': ((0, 0, 0), (1, 1, 1))})
    with pytest.raises(ValueError, match=f"label: '{re.escape(commandId)}' is not a Python name"):
        sf.SimplifiedFluidEngine(label=commandId)


def test_a_valid_id_names_the_engine(O):
    import builtins
    O.bodies.append(utils.sphere((0.5, 0.5, 0.5), 0.01))
    O.engines = [wrapper.ForceResetter(), wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
    fluid = sf.enable_simplified_fluid_model('id fluid_2 Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water',
                                             regions={'water': ((0, 0, 0), (1, 1, 1))}, insert=True)
    O.step()
    assert fluid.label == 'fluid_2' and builtins.fluid_2 is fluid


@pytest.mark.parametrize('threshold', [0.05, 0.5, 0.9, 0.95, 0.999, 1.0])
def test_any_threshold_up_to_1_works_from_the_command(O, threshold):
    """Above the default clip of 0.9 the command raises the clip to the threshold, so that a cell can
    reach it; the engine alone refuses a threshold its clip can never reach."""
    fluid = sf.enable_simplified_fluid_model(f'Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water '
                                             f'volumefraction_threshold {threshold}', regions={'water': ((0, 0, 0), (1, 1, 1))})
    assert fluid.volumeFractionThreshold == threshold
    assert fluid.volumeFractionMax == (threshold if 0.9 < threshold < 1 else 0.9)


@pytest.mark.parametrize('referenceDiameter', [None, 0.02])
def test_the_fluid_can_come_before_the_particles(O, referenceDiameter):
    """As in the reference code, the model is enabled before any particle is inserted. With a source
    mesh and no particle the engine waits (and says so once), or with reference_diameter moves the
    mesh's fluid at once; the grid follows the particles once they come."""
    box = O.bodies.append(geom.facetBox((0.1, 0.1, 0.1), (0.03, 0.03, 0.03), wire=False))
    for i in box:
        O.bodies[i].state.vel = (0, 0, 0.01)
    O.engines = [wrapper.ForceResetter(), wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-4
    extra = f' reference_diameter {referenceDiameter}' if referenceDiameter else ''
    fluid = sf.enable_simplified_fluid_model('Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water '
                                             f'source_mesh box verbosity_level 1{extra}', regions={'water': WATER},
                                             meshes={'box': box}, insert=True)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(3, True)
    waiting = [w for w in caught if 'has no particle yet' in str(w.message)]
    if referenceDiameter is None:
        assert len(waiting) == 1 and fluid.stepReasons['native'] == 0
        with pytest.raises(RuntimeError, match='grid is built'):
            fluid.gridShape
    else:
        assert waiting == [] and fluid.cellSize[0] == pytest.approx(0.02 * 5, rel=0.5)
        assert np.abs(fluid.fluidVelocity).max() > 0  # the rising box pushes the fluid
    ids = randomCloud(O, 30, ((0.01, 0.01, 0.2), (0.19, 0.19, 0.39)))
    O.run(3, True)
    assert len(fluid.gridShape) == 3 and fluid.groupSize == 30
    assert all(np.isfinite(fluid.dragForce(i)).all() for i in ids) and any(fluid.dragForce(i).norm() > 0 for i in ids)


MOVING = {'box': WATER, 'velocity': (0, 0, 0.5)}


@pytest.mark.parametrize('region, motion', [(MOVING, (0, 0, 0.5)),
                                            ({'box': WATER, 'offset': lambda t: (0, 0, 0.5 * t)}, lambda t: (0, 0, 0.5 * t)),
                                            ({'predicate': pack.inAlignedBox(*WATER),
                                              'velocity': (0, 0, 0.5)}, (0, 0, 0.5))],
                         ids=['velocity', 'offset', 'predicate'])
def test_a_moving_region_from_the_command_is_region_and_regionMotion(O, region, motion):
    """The reference code's regions may be dynamic: a dict in `regions` gives the region and its
    motion, with the same drag as the engine given region and regionMotion."""
    forces = []
    for how in ('command', 'keywords'):
        O.reset()
        ids = randomCloud(O, 200, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), seed=5, speed=0.05)
        if how == 'command':
            O.engines = standardEngines(wrapper.PyRunner(command='pass'))
            fluid = sf.enable_simplified_fluid_model('Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water',
                                                     regions={'water': region}, insert=True)
            assert fluid.regionMotion is not None
        else:
            fluid = sf.SimplifiedFluidEngine(fluidViscosity=1e-6, fluidDensity=1000, region=WATER, regionMotion=motion)
            O.engines = standardEngines(fluid)
        O.dt = 1e-3
        history = []
        for _ in range(60):  # the region rises 3 cm, past part of the cloud
            O.step()
            history.append([tuple(fluid.dragForce(i)) for i in ids])
        forces.append(np.array(history))
        assert fluid.gridOrigin[2] == pytest.approx(0.5 * (O.time - O.dt), rel=1e-9)  # the grid moved with it, to the last step
    assert np.any(forces[0][-1] == 0) and np.any(forces[0][-1] != 0)  # spheres below the risen region have no drag
    assert np.allclose(forces[0], forces[1], rtol=1e-12, atol=0)


@pytest.mark.parametrize('region, message', [
    ({'box': WATER, 'speed': 1}, "region 'water': unknown key 'speed'"),
    ({'velocity': (0, 0, 1)}, "region 'water': give exactly one of box, predicate"),
    ({'box': WATER, 'velocity': (0, 0, 1), 'offset': lambda t: (0, 0, t)}, "give at most one of velocity, offset"),
    ({'box': WATER, 'offset': (0, 0, 1)}, "'offset' must be a callable f(t)"),
    ({'box': WATER, 'velocity': (0, 1)}, "regionMotion: expected None, a velocity (vx, vy, vz)"),
])
def test_a_malformed_moving_region_is_refused_at_the_command(O, region, message):
    with pytest.raises(sf.SimplifiedFluidCommandError) as error:
        sf.enable_simplified_fluid_model('Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water',
                                         regions={'water': region})
    assert message in str(error.value) and str(error.value).count('\n') == 0


@pytest.mark.parametrize('case, message', [
    ('grid', "grid: 200 x 200 x 250 = 10000000 cells exceeds the limit of 8000000; raise cellSizeRelative (now 1)"),
    ('thin', "region: 0.005 m along x is less than the largest particle diameter, 0.01 m, so it holds no cell"),
    ('mesh', "sourceMesh: (4, 5) selects no facet in the scene; give the ids or the groupMask of Facet bodies"),
])
def test_what_the_first_step_would_refuse_is_refused_at_the_command(O, case, message):
    """With particles in the scene, a grid of too many cells, a region thinner than a particle and a
    mesh ID with no facet are errors of the command itself, in one line; O.engines is left as it
    was. With no body yet the same command is accepted (the fluid may come first)."""
    command = {'grid': 'Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region tank cell_size_relative 1',
               'thin': 'Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region slab',
               'mesh': 'Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water source_mesh spheres'}[case]
    regions = {'water': WATER, 'slab': ((0.1, 0, 0), (0.105, 0.2, 0.4)), 'tank': ((0, 0, 0), (2, 2, 2.5))}
    O.engines = standardEngines(wrapper.PyRunner(command='pass'))
    sf.enable_simplified_fluid_model(command, regions=regions, meshes={'spheres': [4, 5]})  # no body yet: accepted
    before = list(O.engines)
    for k in range(6):
        O.bodies.append(utils.sphere((0.1, 0.1, 0.05 + 0.05 * k), 0.005))
    with pytest.raises(sf.SimplifiedFluidCommandError) as error:
        sf.enable_simplified_fluid_model(command, regions=regions, meshes={'spheres': [4, 5]}, insert=True)
    text = str(error.value)
    assert text.startswith('enable_simplified_fluid_model: ') and message in text and '\n' not in text, text
    assert list(O.engines) == before


def test_the_checks_at_the_command_leave_the_first_step_as_it_was(O):
    """checkScene reads the scene but steps nothing: the run after a checked command gives the drag
    of a run whose engine was never checked."""
    forces = []
    for checked in (True, False):
        O.reset()
        ids = randomCloud(O, 200, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), seed=6, speed=0.05)
        O.engines = standardEngines(wrapper.PyRunner(command='pass'))
        fluid = build('DiFelice fluid_viscosity 1e-6 fluid_density 1000 region water', insert=True) if checked else \
            sf.SimplifiedFluidEngine(dragLaw='DiFelice', fluidViscosity=1e-6, fluidDensity=1000, region=WATER, **REFERENCE_FIELDS)
        if not checked:
            O.engines = standardEngines(fluid)
        assert np.array_equal(O.forces.f(ids[0]), (0, 0, 0))
        O.dt = 1e-4
        O.run(20, True)
        forces.append(np.array([tuple(fluid.dragForce(i)) for i in ids]))
    assert np.any(forces[0] != 0) and np.array_equal(forces[0], forces[1])


def test_a_misspelled_style_gets_the_nearest_name(O):
    with pytest.raises(sf.SimplifiedFluidCommandError, match=r"word 1 'Di_Felice': expected a style .*did you mean 'DiFelice'\?"):
        sf.enable_simplified_fluid_model('Di_Felice fluid_viscosity 1e-6 fluid_density 1000 region water', regions=REGIONS)
