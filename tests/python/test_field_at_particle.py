"""What a bead sees of the fields (doc/model.md sections 2 and 5): hat binning and smoothing conserve
the particle volume; with hat binning and trilinear interpolation the fluid's force on the particles
is the pressure drop times the area to round-off; bad values are refused when set."""
import math

import numpy as np
import pytest

import simplifiedfluid as sf
from scenes import cloudEngine, forcesOf, randomCloud, standardEngines

BOX = ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39))


def binnedVolume(fluid):
    h = fluid.cellSize
    return float(np.sum(fluid.volumeFraction) * h[0] * h[1] * h[2])


@pytest.mark.parametrize('settings', [dict(volumeFractionMethod='hat'), dict(smoothing=2),
                                      dict(volumeFractionMethod='hat', smoothing=1)])
def test_hat_binning_and_smoothing_keep_the_particle_volume(O, settings):
    ids = randomCloud(O, 400, BOX, seed=4)
    fluid = cloudEngine(volumeFractionMax=0.99, **settings)
    O.engines = standardEngines(fluid, integrate=False)
    O.step()
    volume = sum(4 / 3 * math.pi * O.bodies[i].shape.radius ** 3 for i in ids)
    assert fluid.clippedCells == 0
    assert binnedVolume(fluid) == pytest.approx(volume, rel=1e-12)
    centroid = cloudEngine(volumeFractionMax=0.99)
    O.engines = standardEngines(centroid, integrate=False)
    O.step()
    assert np.abs(centroid.volumeFraction - fluid.volumeFraction).max() > 1e-3  # it did spread


@pytest.mark.parametrize('bridge', ['native', 'python'])
def test_with_hat_weights_the_fluid_force_is_the_pressure_drop_times_the_area(O, bridge):
    """Without gravity the particles' drag and pressure forces together are what the levels' pressure
    gradient takes from the fluid, when the drag and the particle volume go to the levels with the
    same hat weights as the pressure gradient comes back (a random cloud fed from below)."""
    ids = randomCloud(O, 400, BOX, seed=6, speed=0.01)
    fluid = cloudEngine(bridge=bridge, dragLaw='DiFelice', buoyancy='pressureGradient', inflowVelocity=0.02,
                        volumeFractionMethod='hat', fieldInterpolation='trilinear', volumeFractionMax=0.99)
    O.engines = standardEngines(fluid, gravity=(0, 0, 0))  # the forces are those of the step, before the move
    O.step()
    onParticles = sum(fluid.fluidForce(i)[2] for i in ids)
    side = 0.2
    drop = -np.sum(fluid.pressureGradient) * fluid.cellSize[2] * side * side
    assert onParticles > 0
    assert onParticles == pytest.approx(drop, rel=1e-10)


@pytest.mark.parametrize('name,value,words', [('fieldInterpolation', 'linear', "did you mean 'trilinear'"),
                                              ('voidFractionRefinement', 3, "accepted values are 'auto' or one of 1, 2, got 3"),
                                              ('voidFractionRefinement', 'Auto', "accepted values are 'auto' or one of 1, 2, got 'Auto' \\(did you mean 'auto'\\?\\)"),
                                              ('smoothing', -1, '>= 0'),
                                              ('volumeFractionMethod', 'hut', "did you mean 'hat'")])
def test_bad_values_are_refused_when_set(name, value, words):
    fluid = sf.SimplifiedFluidEngine()
    with pytest.raises(ValueError, match=words):
        setattr(fluid, name, value)


def test_a_finer_void_fraction_needs_a_law_that_reads_it():
    with pytest.raises(ValueError, match=r"voidFractionRefinement: only the laws that read the void fraction \(DiFelice, BVK, Gidaspow\)"):
        sf.SimplifiedFluidEngine(voidFractionRefinement=2)  # SchillerNaumann, the default law
    fluid = sf.SimplifiedFluidEngine(dragLaw='BVK', voidFractionRefinement=2)
    with pytest.raises(ValueError, match="and dragLaw is 'constCd'"):
        fluid.set(dragLaw='constCd', Cd=0.44)
    assert fluid.dragLaw == 'BVK'  # the refused change left the engine as it was


def test_a_finer_void_fraction_needs_the_interpolated_one():
    with pytest.raises(ValueError, match='voidFractionRefinement: 2 refines the interpolated void fraction'):
        sf.SimplifiedFluidEngine(dragLaw='DiFelice', voidfractionCorrection=False, voidFractionRefinement=2)
    sf.SimplifiedFluidEngine(dragLaw='DiFelice', voidfractionCorrection=False, voidFractionRefinement=2 - 1)


def test_auto_fields_are_continuous_for_the_laws_of_beds_and_the_cells_own_otherwise(O):
    """'auto' (the default of fieldInterpolation and voidFractionRefinement): ('trilinear', 2) for a
    law that reads the void fraction with voidfractionCorrection, the refinement with the
    interpolated velocity and cells of 2 largest diameters or more alone; ('cell', 1) otherwise and
    in the reference command; a value set is kept. The step uses what fieldsInUse says: a DiFelice
    cloud at 'auto' gets the forces of the explicit settings, bitwise, and not those of the cells'."""
    continuous, cells = {'fieldInterpolation': 'trilinear', 'voidFractionRefinement': 2}, {'fieldInterpolation': 'cell', 'voidFractionRefinement': 1}
    assert sf.SimplifiedFluidEngine().fieldsInUse == cells  # SchillerNaumann
    fluid = sf.SimplifiedFluidEngine(dragLaw='DiFelice')
    assert (fluid.fieldInterpolation, fluid.voidFractionRefinement, fluid.fieldsInUse) == ('auto', 'auto', continuous)
    fluid.voidfractionCorrection = False
    assert fluid.fieldsInUse == cells
    assert sf.SimplifiedFluidEngine(dragLaw='BVK', fieldInterpolation='cell').fieldsInUse == cells  # the finer field reads the interpolated flux
    assert sf.SimplifiedFluidEngine(dragLaw='BVK', cellSizeRelative=1.5).fieldsInUse == {**continuous, 'voidFractionRefinement': 1}
    assert sf.SimplifiedFluidEngine(dragLaw='BVK', referenceDiameter=1e-3).fieldsInUse == {**continuous, 'voidFractionRefinement': 1}
    with pytest.raises(ValueError, match=r"voidFractionRefinement: 2 reads the fluid flux interpolated between the cell centres, and "
                                         r"fieldInterpolation='cell' asks for the cell's own velocity"):
        sf.SimplifiedFluidEngine(dragLaw='BVK', fieldInterpolation='cell', voidFractionRefinement=2)
    assert sf.SimplifiedFluidEngine(dragLaw='Zastawny', fieldInterpolation='trilinear').fieldsInUse == {**cells, 'fieldInterpolation': 'trilinear'}
    command = sf.enable_simplified_fluid_model('id water DiFelice fluid_viscosity 1e-6 fluid_density 1000 region box',
                                               regions={'box': ((0, 0, 0), (0.2, 0.2, 0.4))})
    assert command.fieldsInUse == cells
    ids = randomCloud(O, 300, BOX, seed=7)
    forces = {}
    for name, settings in (('auto', {}), ('continuous', continuous), ('cells', cells)):
        fluid = cloudEngine(dragLaw='DiFelice', inflowVelocity=0.02, **settings)
        O.engines = standardEngines(fluid, integrate=False)
        O.step()
        forces[name] = forcesOf(O, ids)
    assert np.array_equal(forces['auto'], forces['continuous'])
    assert np.abs(forces['auto'] - forces['cells']).max() > 1e-3 * np.abs(forces['cells']).max()
