"""Faults a scene can hold that must never crash YADE or stop the run: unusable facets in the source
mesh, facets that become NaN, and bodies listed twice."""
import glob
import json
import os
import subprocess
import sys
import textwrap
import warnings

import numpy as np
import pytest
from yade import geom, utils, wrapper

import simplifiedfluid as sf

from scenes import forcesOf, randomCloud, stillEngines

REGION = ((0, 0, 0), (1, 1, 2))
BOX_CENTRE, BOX_HALF = (0.5, 0.5, 0.75), (0.2, 0.2, 0.25)  # on the faces of 0.1 m cells: volume 0.08
BAD_FACETS = {
    'twoCoincidentVertices': '[(0.5, 0.5, 1.5), (0.5, 0.5, 1.5), (0.55, 0.5, 1.5)]',
    'tinyAndFarAway': '[(1e7, 0.5, 0.5), (1e7 + 0.003, 0.5, 0.5), (1e7, 0.503, 0.5)]',
}


def runAlone(body):
    """Runs `body` in a process of its own (a crash there is a failed test here, not the end of the
    suite) and returns what it printed after 'RESULT '."""
    script = textwrap.dedent('''
        import json, sys, warnings
        sys.path[:0] = {paths!r}
        from yade import geom, utils, wrapper
        import simplifiedfluid as sf
        O = wrapper.Omega()
    ''').format(paths=[os.environ['SFE_PYTHONPATH']] + glob.glob('/usr/lib/*-linux-gnu/yade-double/py')) + textwrap.dedent(body)
    out = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, f'exit status {out.returncode}\n{out.stdout[-2000:]}\n{out.stderr[-4000:]}'
    line = next(l for l in out.stdout.splitlines() if l.startswith('RESULT '))
    return json.loads(line[len('RESULT '):])


@pytest.mark.parametrize('kind', sorted(BAD_FACETS))
def test_an_unusable_facet_is_left_out_and_named(kind):
    """A closed box and one facet the measurement cannot use: the facet is left out and named, the
    box is measured as the closed box it is, and the verbosity rule holds (2 raises, 1 warns once,
    0 counts). Before, this facet killed YADE inside CGAL (exit status 139)."""
    result = runAlone(f'''
        results = {{}}
        for verbosity in (0, 1, 2):
            O.reset()
            box = O.bodies.append(geom.facetBox({BOX_CENTRE!r}, {BOX_HALF!r}))
            bad = O.bodies.append(utils.facet({BAD_FACETS[kind]}))
            fluid = sf.SimplifiedFluidEngine(region={REGION!r}, fluidDensity=1000, fluidViscosity=1e-6, referenceDiameter=0.1,
                                             cellSizeRelative=1, sourceMesh=box + [bad], verbosity=verbosity)
            O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
            O.dt = 1e-4
            error = None
            with warnings.catch_warnings(record=True) as caught:
                warnings.simplefilter('always')
                try:
                    O.run(3, True)
                except RuntimeError as e:
                    error = str(e)
            results[verbosity] = dict(bad=bad, error=error, warnings=[str(w.message) for w in caught if 'sourceMesh' in str(w.message)],
                                      report=fluid.meshReport, counts=fluid.assertionCounts, iter=O.iter)
        print('RESULT ' + json.dumps(results))
    ''')
    for verbosity in ('0', '1', '2'):
        r = result[verbosity]
        named = f"facets {r['bad']} have coincident or collinear vertices"
        if verbosity == '2':
            assert r['error'] and named in r['error'] and r['iter'] == 0  # the first step stops there
            continue
        assert r['error'] is None and r['iter'] == 3
        assert r['report']['closed'] and r['report']['volume'] == pytest.approx(0.08, rel=1e-9)
        assert r['report']['degenerateTriangles'] == [12]  # the box's 12 triangles come first
        assert r['counts']['degenerateFacet'] >= 1
        assert [w for w in r['warnings'] if named in w] == ([] if verbosity == '0' else [r['warnings'][0]])


def test_a_facet_that_becomes_nan_is_left_out_and_named(O):
    """NewtonIntegrator moves a facet whose velocity is NaN to NaN vertices; a facet with three
    coincident vertices has NaN vertices from the start. Both are left out and named once, and the
    run goes on with the rest of the mesh."""
    box = O.bodies.append(geom.facetBox(BOX_CENTRE, BOX_HALF))
    moving = O.bodies.append(utils.facet([(0.1, 0.1, 1.6), (0.3, 0.1, 1.6), (0.1, 0.3, 1.6)]))
    point = O.bodies.append(utils.facet([(0.5, 0.5, 1.8)] * 3))
    spheres = randomCloud(O, 30, ((0.05, 0.05, 1.1), (0.95, 0.95, 1.9)))
    fluid = sf.SimplifiedFluidEngine(region=REGION, fluidDensity=1000, fluidViscosity=1e-6, cellSizeRelative=1,
                                     referenceDiameter=0.1, sourceMesh=box + [moving, point], verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81))]
    O.dt = 1e-4
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.run(2, True)
        O.bodies[moving].state.vel = (float('nan'), 0, 0)
        O.run(4, True)
    messages = [str(w.message) for w in caught if 'NaN or infinite vertex' in str(w.message)]
    assert len(messages) == 1 and str(point) in messages[0]
    assert sorted(fluid.meshReport['nonFiniteTriangles']) == [12, 13]  # both, once the mover is NaN
    assert fluid.meshReport['closed'] and fluid.meshReport['volume'] == pytest.approx(0.08, rel=1e-9)
    assert np.isfinite(fluid.meshVelocity).all() and np.isfinite(fluid.fluidVelocity).all()
    assert all(np.isfinite(O.forces.f(i, True)).all() for i in spheres)
    assert O.iter == 6


@pytest.mark.parametrize('name', ['ids', 'sourceMesh'])
def test_a_body_listed_twice_is_refused(O, name):
    with pytest.raises(ValueError, match=f'{name}: body 0 is listed twice; list each body once'):
        sf.SimplifiedFluidEngine(**{name: [0, 2, 0, 1]})
    fluid = sf.SimplifiedFluidEngine()
    with pytest.raises(ValueError, match=f'{name}: body 3 is listed twice'):
        setattr(fluid, name, [3, 3])
    assert getattr(fluid, name) is None


def test_the_command_refuses_a_group_listed_twice(O):
    with pytest.raises(ValueError, match='ids: body 1 is listed twice'):
        sf.enable_simplified_fluid_model('particle_group grains Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water',
                                         regions={'water': ((0, 0, 0), (1, 1, 1))}, groups={'grains': [1, 2, 1]})


def reloadedScene(O, tmp_path):
    """A cloud and an engine labelled 'reloadedFluid', stepped, saved and loaded: (ids, one step's forces)."""
    ids = randomCloud(O, 60, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000.0, fluidViscosity=1e-6, cellSizeRelative=2,
                                     label='reloadedFluid')
    O.engines = stillEngines(fluid)
    O.run(3, True)
    forces = forcesOf(O, ids)
    path = str(tmp_path / 'scene.yade.gz')
    O.save(path)
    O.load(path)
    return ids, forces


def test_a_loaded_engine_is_the_engine_before_any_step(O, tmp_path):
    """O.load puts the engine rebuilt from the saved PyRunner in its place at once: O.engines[k], the
    label, typedEngine and isinstance give it before any step, with its settings, and a setting
    changed before the first step takes effect there."""
    import builtins
    from yade import utils
    ids, expected = reloadedScene(O, tmp_path)
    engine = O.engines[1]
    assert type(engine) is sf.SimplifiedFluidEngine and builtins.reloadedFluid is engine
    assert utils.typedEngine('SimplifiedFluidEngine') is engine and sf.engineOf(engine) is engine
    assert (engine.fluidDensity, engine.cellSizeRelative, len(O.engines)) == (1000.0, 2.0, 3)
    engine.fluidDensity = 2000.0  # load, change a setting, go on
    O.step()
    assert engine.stepMode == 'native'
    assert np.allclose(forcesOf(O, ids), 2 * expected, rtol=1e-12, atol=0)  # the drag is proportional to rho_f
    assert isinstance(O.engines[1], sf.SimplifiedFluidEngine) and len(O.engines) == 3


def test_a_scene_loaded_before_the_import_is_hosted_at_the_first_step(O, tmp_path):
    """A scene loaded where nothing hosts it (O.load as YADE's own, unwrapped) keeps the saved PyRunner
    until its command runs: the first step patches that PyRunner in place, never swapping it, so
    O.engines stays what the script makes it. Before, the swap made inside the first step came back
    after the script took the engine out (drag still applied), and doubled the drag when the script
    put it back."""
    ids, expected = reloadedScene(O, tmp_path)
    wrapper.Omega.load.__wrapped__(O, str(tmp_path / 'scene.yade.gz'))
    assert type(O.engines[1]) is wrapper.PyRunner
    O.step()
    runner = O.engines[1]
    engine = sf.engineOf(runner)
    assert type(runner) is wrapper.PyRunner and engine.stepMode == 'native'
    import builtins
    assert builtins.reloadedFluid is engine  # the label names the engine
    assert np.array_equal(forcesOf(O, ids), expected)
    O.engines = [e for e in O.engines if e.label != 'reloadedFluid']  # taken out before the next step
    O.run(3, True)
    assert len(O.engines) == 2 and not np.any(forcesOf(O, ids))
    O.engines = O.engines[:1] + [runner] + O.engines[1:]  # and put back
    O.run(3, True)
    assert len(O.engines) == 3
    assert np.array_equal(forcesOf(O, ids), expected)


def test_two_engines_on_the_same_bodies_are_refused(O, tmp_path):
    ids, _ = reloadedScene(O, tmp_path)
    second = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000.0, fluidViscosity=1e-6, label='second')
    O.engines = O.engines[:2] + [second] + O.engines[2:]
    with pytest.raises(RuntimeError, match=r"SimplifiedFluidEngine 'second': body 0 \(60 in all\) is also in the group of "
                                           r"SimplifiedFluidEngine 'reloadedFluid', and the two regions overlap"):
        O.step()
    second.region = ((0, 0, 0.5), (0.2, 0.2, 0.9))  # apart: each body in one region only
    O.run(2, True)
    assert O.iter >= 1


@pytest.mark.parametrize('savedAt', [10, 12])
def test_a_reload_between_field_updates_says_how_it_differs(O, savedAt):
    """Saved at an update iteration, the reloaded run continues bit for bit and says nothing. Saved
    between updates, the field is rebuilt from the state at the reload, not the one of the last
    update: the engine says so once and names the iteration from which the runs agree again."""
    ids = randomCloud(O, 200, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.2)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000.0, fluidViscosity=1e-6, cellSizeRelative=2,
                                     fieldUpdateInterval=5, verbosity=1)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
    O.dt = 1e-3
    O.run(savedAt, True)
    O.saveTmp('between')
    reference = []
    for _ in range(6):
        O.run(1, True)
        reference.append([tuple(O.forces.f(i, True)) for i in ids])
    reloaded = []
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter('always')
        O.loadTmp('between')  # the engine is rebuilt here, and says so here
        for _ in range(6):
            O.run(1, True)
            reloaded.append([tuple(O.forces.f(i, True)) for i in ids])
    said = [str(w.message) for w in caught if 'between two field updates' in str(w.message)]
    reference, reloaded = np.array(reference), np.array(reloaded)
    if savedAt % 5 == 0:
        assert said == [] and np.array_equal(reference, reloaded)
        return
    assert len(said) == 1 and f'at iteration {savedAt}' in said[0] and 'until the update at iteration 15' in said[0]
    assert not np.array_equal(reference[0], reloaded[0])  # the field of iteration 12, not of iteration 10


@pytest.mark.parametrize('when', ['first step', 'native step'])
@pytest.mark.parametrize('drive', ['step', 'run'])
def test_a_failed_step_leaves_no_force_behind(O, when, drive):
    """A step that raises after adding its forces takes them back. YADE does not advance the
    iteration of a failed step, and ForceResetter does not reset the container twice at one
    iteration: before, the next step applied the forces of every failed step once more."""
    ids = randomCloud(O, 20, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.001)
    fluid = sf.SimplifiedFluidEngine(region=((0, 0, 0), (0.2, 0.2, 0.4)), fluidDensity=1000.0, fluidViscosity=1e-6, cellSizeRelative=2,
                                     dragLaw='Zastawny', verbosity=2)
    O.engines = [wrapper.ForceResetter(), fluid, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]
    O.dt = 1e-4
    if when == 'native step':
        O.run(3, True)
        assert fluid.stepReasons['native'] == 2
    for i in ids:
        O.bodies[i].state.vel = (3.0, 0, 0)  # Re above 300: the step raises at verbosity 2
    for _ in range(3):
        with pytest.raises(RuntimeError, match='Zastawny'):
            O.step() if drive == 'step' else O.run(1, True)
    fluid.verbosity = 0
    O.step()
    for i in ids:
        assert O.forces.f(i, True) == fluid.fluidForce(i) and fluid.fluidForce(i).norm() > 0
