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

from scenes import randomCloud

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
