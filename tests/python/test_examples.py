"""The example scripts in scripts/examples/, run small under `yade -n -x` as a user would run them,
with their RESULT lines checked against the physics they demonstrate."""
import math
import os
import subprocess
import xml.etree.ElementTree as ET

import pytest

from simplifiedfluid.analytic import hinderedSettlingVelocity, richardsonZakiRowe, terminalSlip
from simplifiedfluid.output.vtk import readImageData

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))
PNG_SIGNATURE = b'\x89PNG\r\n\x1a\n'


def runExample(name, *args, stderr=None, timeout=300):
    """Runs scripts/examples/<name> and returns its RESULT lines: {key: [list of the fields after
    the key, numbers as float] per line}, in order. stderr: a list that gets the run's stderr."""
    env = dict(os.environ, PYTHONPATH=os.environ['SFE_PYTHONPATH'])
    command = ['yade', '-n', '-x', os.path.join('scripts', 'examples', name)] + [str(a) for a in args]
    out = subprocess.run(command, cwd=REPO, capture_output=True, text=True, env=env, timeout=timeout)
    assert out.returncode == 0, out.stdout + out.stderr
    if stderr is not None:
        stderr.append(out.stderr)
    results = {}
    for line in out.stdout.splitlines():
        if line.startswith('RESULT '):
            key, *fields = line.split('(')[0].split()[1:]  # the text in parentheses only names the units
            results.setdefault(key, []).append([_number(f) for f in fields])
    assert results, out.stdout + out.stderr
    return results


def _number(text):
    try:
        return float(text)
    except ValueError:
        return text


def guideSection(title):
    """The text of the section '### <title>' of doc/user-guide.md, up to the next heading, with every
    run of white space (line breaks too) as one blank."""
    with open(os.path.join(REPO, 'doc', 'user-guide.md')) as f:
        text = f.read()
    start = text.index(f'\n### {title}\n')
    end = text.find('\n#', start + 1)
    return ' '.join(text[start:end if end >= 0 else None].split())


def assertQuoted(section, *figures):
    """Each figure, formatted from a RESULT line as the guide quotes it, is in the guide's section."""
    missing = [f for f in figures if f not in section]
    assert missing == [], f"the guide does not quote the run's {missing}:\n{section}"


# Richardson-Zaki is a correlation (the engine's own hindered-settling test allows the bulk 10%),
# and the front, read from the level volume fractions, moves in steps of one lattice spacing: 15%
# in all (the measured errors are 1-3%). At phi = 0.3 this still fails a wrong hindrance: with
# hydrostatic instead of pressure-gradient buoyancy the front sinks 24% too fast.
@pytest.mark.parametrize('phi, steps', [(0.1, 300), (0.3, 400)])
def test_settling_column_front_sinks_at_the_richardson_zaki_speed(phi, steps):
    r = runExample('settling_column.py', '--particles', 1024, '--steps', steps, '--phi', phi)
    fronts = [height for _, height in r['front']]
    assert len(fronts) == 5 and all(a > b for a, b in zip(fronts, fronts[1:])), fronts  # the front sinks
    speed, predicted = r['frontSpeed'][0][0], r['richardsonZaki'][0][0]
    d = 4e-4  # the script's glass bead in water
    uT = terminalSlip('DiFelice', d, 2500.0, 1000.0, 1e-6, 9.81, buoyancy=True)
    assert predicted == pytest.approx(richardsonZakiRowe(uT, d, phi, 1e-6), rel=1e-5)
    assert speed == pytest.approx(predicted, rel=0.15)
    (t0, h0), (t1, h1) = r['front'][0], r['front'][-1]
    assert (h0 - h1) / (t1 - t0) == pytest.approx(speed, rel=0.15)  # the printed heights agree with the fit


def test_fluidised_bed_carries_its_weight_above_minimum_fluidisation():
    particles = 400
    r = runExample('fluidised_bed.py', '--particles', particles, '--steps', 3000, '--ratios', 0.5, 4)
    d, rhoP, rhoF, nu, g, width = 1e-3, 2500.0, 1000.0, 1e-6, 9.81, 8e-3
    Ar = g * d ** 3 * (rhoP / rhoF - 1) / nu ** 2
    assert r['Umf'][0][0] == pytest.approx((math.sqrt(33.7 ** 2 + 0.0408 * Ar) - 33.7) * nu / d, rel=1e-5)
    weight = particles * math.pi * d ** 3 / 6 * (rhoP - rhoF) * g / width ** 2
    assert r['weightPerArea'][0][0] == pytest.approx(weight, rel=1e-5)
    settledHeight, voidage, modelUmf = r['settled'][0]
    assert 0.35 < voidage < 0.6
    (Ufixed, hFixed, dropFixed, _), (Ufluid, hFluid, dropFluid, _) = r['stage']
    # DiFelice drag at the settled voidage fluidises the bed between the two stages
    assert Ufixed < modelUmf < Ufluid
    # fixed bed: the floor carries most of the weight (the drag carries about U / U_mf of it)
    assert 0 < dropFixed < 0.5 * weight
    # fluidised: the time-averaged fluid force is the buoyant weight, up to the bed's momentum change
    # over the averaging window and what the floor still carries (together 2% when written)
    assert dropFluid == pytest.approx(weight, rel=0.05)
    assert hFluid > 1.1 * hFixed  # the bed expands


BED_2400 = ('--particles', 2400, '--width', 10, '--settle-steps', 10000)


def test_an_expanded_bed_stays_homogeneous_and_follows_the_law():
    """At the default fields, continuous at the bead for DiFelice ('auto': fieldInterpolation='trilinear',
    voidFractionRefinement=2): 2 400 beads of 1 mm in water in a box 10 d wide, DiFelice drag, cells
    of 2 d, fed at 0.2 and 0.3 U_t for 4 s each. Measured: slabs a quarter of a cell thick from -7% to
    +17% and from -12% to +26% of the interior's mean solid fraction (the cells' own values,
    --cell-fields: -81% to +41% at 0.2 U_t), the densest just above the floor's cell; the voidage
    +0.7% and +1.2% from the law's uniform balance. The bounds leave a margin for another CPU's bed."""
    r = runExample('fluidised_bed.py', *BED_2400, '--terminal-ratios', 0.2, 0.3, '--steps', 100000, timeout=1500)
    for (least, most, mean), (bed, law) in zip(r['slabs'], r['voidage']):
        assert -0.32 < least < 0 < most < 0.32, (least, most, mean)
        assert bed == pytest.approx(law, rel=0.03)


def test_the_slab_profile_does_not_follow_the_grid():
    """The same bed at 0.3 U_t with the grid moved down by half a cell: the same band (measured -7%
    to +28%)."""
    r = runExample('fluidised_bed.py', *BED_2400, '--terminal-ratios', 0.3, '--steps', 100000, '--shift', 0.5, timeout=1500)
    (least, most, mean), = r['slabs']
    assert -0.32 < least < 0 < most < 0.32, (least, most, mean)


def test_gidaspow_fluidises_the_packed_bed_at_erguns_umf():
    """U_mf measured as in an experiment (the fixed bed's pressure drop at 0.6 and 0.9 of the law's
    balance, extrapolated to the weight) against Ergun's equation at the packing's voidage. Measured:
    0.976 of Ergun's (DiFelice's balance is 1.13 times Ergun's at this voidage, BVK's 0.92)."""
    r = runExample('fluidised_bed.py', *BED_2400, '--law', 'Gidaspow', '--umf', '--ratios', timeout=900)
    (measured, ergun, packing), = r['umf']
    assert 0.40 < packing < 0.48
    assert measured == pytest.approx(ergun, rel=0.05)


def test_a_bed_in_a_laterally_periodic_cell_fluidises_with_every_bead_dragged():
    """--periodic: no side walls, a laterally periodic cell on a floor of fixed beads; fed at 2 and 4
    times Wen and Yu's U_mf. Beads cross the side boundary and keep their drag."""
    particles = 400
    r = runExample('fluidised_bed.py', '--periodic', '--particles', particles, '--steps', 3000, '--ratios', 2, 4)
    weight = r['weightPerArea'][0][0]
    settledHeight, voidage, modelUmf = r['settled'][0]
    assert 0.35 < voidage < 0.6
    (U2, h2, drop2, _), (U4, h4, drop4, _) = r['stage']
    assert modelUmf < U2 < U4  # both stages above DiFelice's U_mf at the settled voidage
    for drop in (drop2, drop4):  # the fluid carries the buoyant weight, as between walls
        assert drop == pytest.approx(weight, rel=0.05)
    assert h4 > 1.15 * settledHeight  # the bed expands
    crossed, outside = r['periodic'][0]
    assert crossed > 0 and outside == 0  # beads crossed the side boundary, and none was left without drag


def test_a_jet_fluidises_the_bed_above_it_first():
    """flowModel='pressure' with an inflowMask: water enters through a strip a sixth of the floor wide, at
    12 U_mf there (2 U_mf over the whole floor); the bed rises over the jet and stays put by the walls.
    The run has the defaults, whose heights the guide quotes."""
    r = runExample('jet_bed.py')
    (settledJet, settledWalls), (jet, walls) = r['height']
    assert abs(settledJet - settledWalls) < 0.05 * settledWalls  # a level bed before the water flows
    assert jet > 1.15 * settledJet  # measured: +36%
    assert abs(walls - settledWalls) < 0.03 * settledWalls  # measured: +1.4%
    mm = [f'{h * 1e3:.3f}' for h in (settledJet, jet, settledWalls, walls)]
    assertQuoted(guideSection('A jet through a bed (the pressure model)'), f'from {mm[0]} to {mm[1]} mm over the jet',
                 f'from {mm[2]} to {mm[3]} mm')
    iterations, residual = r['solve'][0]
    assert iterations > 0 and residual <= 1e-9
    assert r['maxLevelResidual'][0][0] < 1e-8  # every level carries the jet's flux


@pytest.mark.parametrize('flowModel', ['level', 'pressure'])
def test_piston_tank_plate_drives_the_flux_and_writes_vtk_and_png(tmp_path, flowModel):
    # 800 steps end with the plate rising (its velocity is -A w cos(w t)); 300 with it sinking
    steps = 300 if flowModel == 'level' else 800
    r = runExample('piston_tank.py', '--layers', 2, '--steps', steps, '--out', tmp_path, '--flow-model', flowModel)
    plate, fluid, beads = r['plateFlux'][0][0], r['fluidFlux'][0][0], r['beadFlux'][0][0]
    d = 2e-3
    plateArea, amplitude, omega = (6 * d) ** 2, 3 * d, 2 * math.pi * 5.0
    assert 0.1 * plateArea * amplitude * omega < abs(plate) <= plateArea * amplitude * omega * (1 + 1e-9)
    assert beads == 0  # the plate stays above the bed
    assert fluid == pytest.approx(-plate, rel=1e-6)
    assert abs(r['fluxResidual'][0][0]) < 1e-6
    if flowModel == 'pressure':
        # the water goes around the rising plate: outward above it, down past its edges, inward below it
        rising = r['plateVelocity'][0][0]
        assert rising > 0.05
        assert r['aboveLevelOutward'][0][0] > 0.02 * rising and r['belowLevelOutward'][0][0] < -0.02 * rising
        assert (tmp_path / 'slice.png').read_bytes()[:8] == PNG_SIGNATURE

    pvd = r['pvd'][0][0]
    assert pvd == str(tmp_path / 'piston.pvd')
    sets = ET.parse(pvd).getroot().find('Collection').findall('DataSet')
    assert len(sets) == 10  # vtkPeriod = steps / 10
    for dataset in sets:
        origin, spacing, shape, arrays = readImageData(str(tmp_path / dataset.get('file')))
        assert shape == (3, 3, 7) and spacing[2] == pytest.approx(60 * 1e-3 / 7, rel=1e-12)
        phi = arrays['volumeFraction']
        assert phi[:, :, 0].mean() > 0.1 and not phi[:, :, 2:].any()  # the bed on the floor, clear water above
        assert arrays['meshFraction'].sum() == pytest.approx(plateArea / (spacing[0] * spacing[1]), rel=1e-9)
        assert arrays['fluidVelocity'].shape == ((3, 3, 7, 3) if flowModel == 'pressure' else (3, 3, 7))
    png = r['png'][0][0]
    assert png == str(tmp_path / 'profiles.png')
    with open(png, 'rb') as f:
        head = f.read(24)
    assert head[:8] == PNG_SIGNATURE and head[12:16] == b'IHDR'
    width, height = int.from_bytes(head[16:20], 'big'), int.from_bytes(head[20:24], 'big')
    assert width > 100 and height > 100


def test_live_plot_writes_the_history_and_the_profile(tmp_path):
    """Headless, the live-plot example records plotData() every 25 steps with yade.plot and draws
    the history and the level profile to PNG files; the balance holds in every level."""
    out = tmp_path / 'not' / 'yet'  # the script makes its output folder
    results = runExample('live_plot.py', '--steps', 1500, '--out', out)
    assert results['samples'] == [[60.0]]
    assert results['maxLevelResidual'][0][0] < 1e-12
    assert results['pressureDrop'][0][0] > 0  # the beads still in the water hang on it
    for name in ('history.png', 'profile.png'):
        assert (out / name).read_bytes()[:8] == PNG_SIGNATURE, name


def test_piston_tank_in_the_pressure_model_with_the_defaults_as_the_guide_quotes_it(tmp_path):
    """The default run ends with the plate sinking: the water goes outward under it, up past its
    edges and inward over it, with the figures the guide quotes. The output folder is made."""
    out = tmp_path / 'not' / 'yet'
    r = runExample('piston_tank.py', '--flow-model', 'pressure', '--out', out)
    plate, fluid = r['plateFlux'][0][0], r['fluidFlux'][0][0]
    assert fluid == pytest.approx(-plate, rel=1e-6)
    velocity, below, above = (r[k][0][0] for k in ('plateVelocity', 'belowLevelOutward', 'aboveLevelOutward'))
    assert velocity < -0.05  # sinking
    assert below > 0.02 * -velocity and above < -0.02 * -velocity
    assert (out / 'slice.png').read_bytes()[:8] == PNG_SIGNATURE and (out / 'piston.pvd').is_file()
    assertQuoted(guideSection('A piston in a tank (a moving mesh)'), f'sinks at {-velocity:.3f} m/s',
                 f'outward under it ({below:.4f} m/s', f'inward over it ({-above:.4f} m/s')


def test_showProfile_draws_the_engines_profile(O, tmp_path):
    """simplifiedfluid.plots.showProfile, under the Agg backend: one panel per profile() key, each
    line the profile against the level coordinate; no pressure gradient without its buoyancy."""
    import matplotlib
    matplotlib.use('Agg')
    import numpy as np
    from simplifiedfluid.plots import showProfile
    from scenes import cloudEngine, randomCloud, standardEngines
    randomCloud(O, 200, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.2)), seed=2)
    for buoyancy, keys in (('pressureGradient', ('volumeFraction', 'fluidVelocity', 'pressureGradient')),
                           ('hydrostatic', ('volumeFraction', 'fluidVelocity'))):
        fluid = cloudEngine(dragLaw='DiFelice', buoyancy=buoyancy)
        O.engines = standardEngines(fluid)
        O.dt = 1e-4
        O.run(5, True)
        profile = fluid.profile()
        path = tmp_path / f'{buoyancy}.png'
        figure = showProfile(fluid, path)
        assert path.read_bytes()[:8] == PNG_SIGNATURE
        assert len(figure.axes) == len(keys)
        for ax, key in zip(figure.axes, keys):
            (line,) = ax.get_lines()
            assert np.array_equal(line.get_xdata(), profile[key]) and np.array_equal(line.get_ydata(), profile['coordinate'])
        assert figure.axes[0].get_ylabel() == 'z [m]' and figure.axes[1].get_xlabel() == 'fluid velocity [m/s]'
        assert figure._suptitle.get_text() == f't = {O.time:.3f} s'
    with pytest.raises(ValueError, match="unknown key 'drag'"):
        showProfile(fluid, tmp_path / 'x.png', keys=('drag',))
    with pytest.raises(ValueError, match="pressureGradient needs buoyancy='pressureGradient'"):
        showProfile(fluid, tmp_path / 'x.png', keys=('pressureGradient',))


def test_importing_the_package_needs_no_matplotlib():
    import sys
    code = 'import sys, simplifiedfluid, simplifiedfluid.plots; print(sorted(m for m in sys.modules if m.startswith("matplotlib")))'
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True, timeout=120,
                         env=dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path)))
    assert out.returncode == 0 and out.stdout.strip().splitlines()[-1] == '[]', out.stdout + out.stderr


def test_bidisperse_settling_cells_sized_by_the_large_beads_or_by_the_small_ones():
    """Small beads and beads 5 times larger settle in a closed vessel. Cells sized by the largest
    diameter (a) give both species' speeds but few levels; cells of one large diameter (b) make
    each large bead see its own volume, so it settles far too slowly; cells of 2.5 large diameters
    (c) give twice the levels of (a) with the speeds within about 1%."""
    stderr = []
    r = runExample('bidisperse_settling.py', '--cells', 1, stderr=stderr)
    d, D, rhoP, rhoF, nu, g = 5e-5, 2.5e-4, 2500.0, 1000.0, 1e-6, 9.81
    phiS, phiL = r['phi'][0]
    assert phiS == pytest.approx(0.12, rel=0.1) and phiL == pytest.approx(0.0168, rel=0.01)
    eps = 1 - phiS - phiL
    sS, sL = (terminalSlip('DiFelice', x, rhoP, rhoF, nu, eps * g, buoyancy=True, eps=eps) for x in (d, D))
    back = phiS * sS + phiL * sL  # the closed vessel's return flow
    grids = {choice: tuple(shape) for choice, *shape in r['grid']}
    assert grids == {'a': (1, 1, 6), 'b': (5, 5, 30), 'c': (2, 2, 12)}
    assert {c: h for c, h in r['cellSize']} == {'a': 25, 'b': 5, 'c': 12.5}
    assert {c: n for c, n in r['levelsAcross']} == {'a': 4, 'b': 20, 'c': 8}
    speeds = {}
    for species, reference in (('small', sS - back), ('large', sL - back)):
        for choice, speed, printed, error in r[species]:
            assert printed == pytest.approx(reference, rel=1e-4)
            assert error == pytest.approx((speed - reference) / reference, abs=1e-4)
            speeds[species, choice] = error
    # measured: (a) -0.3% and +0.2%, (c) +0.6% and -1.0%, (b) +18% and -34%
    assert abs(speeds['small', 'a']) < 0.02 and abs(speeds['large', 'a']) < 0.02
    assert abs(speeds['small', 'c']) < 0.03 and abs(speeds['large', 'c']) < 0.03
    assert speeds['large', 'b'] < -0.2 and speeds['small', 'b'] > 0.1
    for choice, diameters, levels in r['depletedZone']:
        assert levels == pytest.approx(diameters / {'a': 25, 'b': 5, 'c': 12.5}[choice], rel=0.01)
    assert r['depletedZone'][0][2] < 1  # (a): the layer the large beads have left is under one level
    # the polydisperse warning, from choice (a) only: before its Progress line, and once
    warning = "the cells are sized by the group's largest diameter"
    log = stderr[0]
    assert log.count(warning) == 1 and log.index(warning) < log.index('[bidisperse_settling 1/3]'), log
    assert 'a grid of 1 x 1 x 6' in log


def test_mpy_settling_on_two_workers_gives_the_serial_run(monkeypatch):
    """scripts/examples/mpy_settling.py: mp.mpirun on the master and 2 workers, with no OpenMPI
    variables (mpy spawns its workers itself, as root too), gives the serial run's bead velocities,
    and the mean settling velocity is the drag law's hindered settling velocity."""
    for name in [n for n in os.environ if n.startswith('OMPI_')]:
        monkeypatch.delenv(name)
    r = runExample('mpy_settling.py', '--steps', 200)
    distributed, serial, analytic = r['settling'][0]
    assert distributed == pytest.approx(serial, rel=1e-10)
    assert r['difference'][0][0] < 1e-10
    d, phi = 2e-4, 0.05  # the script's beads
    assert analytic == pytest.approx(hinderedSettlingVelocity('DiFelice', d, phi, 2500.0, 1000.0, 1e-6, 9.81), rel=1e-6)
    assert distributed == pytest.approx(analytic, rel=0.03)  # measured: 1.3% fast at the default 300 steps


def test_jet_bed_parameters_show_what_the_resistance_ratio_and_the_threshold_change():
    """scripts/examples/jet_bed_parameters.py, short: a higher resistanceRatio sends more of the jet
    through the loose, fluidised cells over it, with a lower pressure drop; a volumeFractionThreshold
    below the bed's packing closes cells, and the levels then no longer carry the inflow exactly."""
    r = runExample('jet_bed_parameters.py', '--steps', 1500, '--ratios', 0, 50, '--thresholds', 0.6)
    runs = {(name, value): fields for name, value, *fields in r['run']}
    assert len(r['settled']) == 1 and len(runs) == 3
    loose, tight = runs['resistanceRatio', 0], runs['resistanceRatio', 50]
    for hJet, hWalls, uJet, uWalls, drop, closed, unsolved, residual in (loose, tight):
        assert uJet > 3 * uWalls > 0 and hJet > hWalls  # the jet rises through the middle of the bed
        assert closed == unsolved == 0 and residual < 1e-8
    assert tight[2] > 1.02 * loose[2] and tight[4] < 0.98 * loose[4]  # measured: +4.5% and -3.7%
    closed, residual = runs['volumeFractionThreshold', 0.6][5], runs['volumeFractionThreshold', 0.6][7]
    assert closed > 0 and residual > 1e-4  # measured: 10 cells, 7.2e-3
