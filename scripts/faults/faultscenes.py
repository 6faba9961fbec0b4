"""Seeded random scenes with faults injected between steps, and the checks each step must pass
(scripts/fault_suite.py runs them, chunk by chunk, each chunk in its own yade process).

A scene: polydisperse spheres, sometimes a clump, sometimes a closed or open facet mesh as
sourceMesh, sometimes a periodic cell (periodic across, or along every axis, the region spanning
it or given as 'cell'), and an engine with random settings (every drag law, buoyancy form, binning,
integration, bridge and direction). Between steps: erased and added bodies; NaN, huge and zero
states; valid and invalid attribute changes, and changes of law parameters, clips and intervals that
may not fit the settings they meet; save and load; dt changes; the engine taken out of O.engines
and put back; O.reset; in periodic scenes the cell resized, stretched or sheared.

After every step that did not raise: every force is finite, and the engine added force only to
group spheres with a finite state inside the region's box, where fluidForce(id) equals the force
in O.forces. An exception must be one the engine documents: a ValueError naming the attribute
when a bad value is set, or an error from the step that starts with SimplifiedFluidError or
ValueError and says what to change. A step that refuses a setting (a ValueError naming an
attribute) is a fault: what was accepted when it was set must not be refused later, except where
the scene decides (the inflow mask, evaluated at the grid's points, and a region never given).
"""
import math
import random
import warnings

from yade import geom, utils, wrapper
from yade.minieigenHP import Matrix3

import simplifiedfluid as sf

LAWS = tuple(sf.dragLawNames())
BUOYANCY = ('none', 'hydrostatic', 'pressureGradient')
STEPS = 12
# What a step may raise, as the start of YADE's RuntimeError message or of the error itself.
DOCUMENTED = ('SimplifiedFluidError', 'ValueError')
ATTRIBUTE_NAMES = {a.name for a in sf.ATTRIBUTES}
# Step errors about a setting that only the scene can decide (the inflow mask's points, a region
# never given, the periodic cell's size).
SCENE_DECIDES = ('inflowMask: expected a number in [0, 1] at every point', 'region: required',
                 'is longer than the periodic cell')
# Changes that may or may not fit the engine's other settings: each is accepted, or refused when set.
COMBINATIONS = [('Cd', 0.5), ('symmetryAxis', (0, 0, 1)), ('zastawnyCoefficients', 'ellipsoid5:2'), ('dragLaw', 'constCd'),
                ('dragLaw', 'Zastawny'), ('dragLaw', 'SchillerNaumann'), ('volumeFractionThreshold', 0.95),
                ('volumeFractionMax', 0.4), ('fieldUpdateInterval', 10**12), ('flowModel', 'pressure'), ('flowModel', 'level'),
                ('inflowMask', lambda p: 1.0), ('mask', 2), ('ids', [0, 1, 2]), ('meshSamples', 2**40)]


class FaultFound(AssertionError):
    pass


def _settings(rng, box):
    law = rng.choice(LAWS)
    s = dict(region=box, fluidDensity=rng.choice([0.0, 1.2, 1000.0]), fluidViscosity=rng.choice([0.0, 1e-6, 1e-3]),
             dragLaw=law, buoyancy=rng.choice(BUOYANCY), dragIntegration=rng.choice(['explicit', 'implicit']),
             volumeFractionMethod=rng.choice(['centroid', 'overlap']), bridge=rng.choice(['auto', 'auto', 'python']),
             direction=rng.choice('xyz'), fieldUpdateInterval=rng.choice([1, 1, 2, 5]), verbosity=rng.choice([0, 1, 2]),
             cellSizeRelative=rng.choice([1.0, 2.0, 5.0]), inflowVelocity=rng.choice([0.0, 0.0, 0.01]))
    for name, default, accepted, _ in sf.lawParameters()[law]:  # what the law needs given (constCd's Cd)
        if default is None and not accepted['optional']:
            numbers = [max(accepted['lower'], 0.0) + rng.choice([0.44, 1.0]) for _ in range(accepted['count'])]
            s[name] = numbers[0] if accepted['count'] == 1 else numbers
    if law == 'Zastawny' and rng.random() < 0.5:
        s['symmetryAxis'] = (0, 0, 1)
    if rng.random() < 0.2:
        s['volumeFractionThreshold'] = 0.5
    return s


def _sphere(rng, box, material):
    (x0, y0, z0), (x1, y1, z1) = box
    r = rng.uniform(0.002, 0.008)
    b = utils.sphere((rng.uniform(x0, x1), rng.uniform(y0, y1), rng.uniform(z0, z1)), r, material=material)
    b.state.vel = tuple(rng.uniform(-0.1, 0.1) for _ in range(3))
    return b


def buildScene(rng, O):
    """A fresh scene; returns (engine, the settings it was made with)."""
    O.reset()
    O.dt = rng.choice([1e-5, 1e-4, 1e-3])
    material = O.materials.append(wrapper.FrictMat(density=rng.choice([1000, 2500, 8000])))
    box = ((0.0, 0.0, 0.0), (0.1, 0.1, 0.2))
    for _ in range(rng.randint(0, 120)):
        O.bodies.append(_sphere(rng, box, material))
    if rng.random() < 0.3:
        c = (0.05, 0.05, 0.1)
        O.bodies.appendClumped([utils.sphere(c, 0.004, material=material), utils.sphere((c[0] + 0.006, c[1], c[2]), 0.004, material=material)])
    settings = _settings(rng, box)
    if rng.random() < 0.25:  # periodic across (the region spans the cell there), or along every axis
        O.periodic = True
        O.cell.hSize = Matrix3(0.1, 0, 0, 0, 0.1, 0, 0, 0, rng.choice([0.2, 0.25]))
        if O.cell.hSize[2, 2] == 0.2 and rng.random() < 0.5:
            settings['region'] = 'cell'
    mesh = rng.random()
    if mesh < 0.15:
        settings['sourceMesh'] = O.bodies.append(geom.facetBox((0.05, 0.05, 0.05), (0.02, 0.02, 0.02), wire=False))
    elif mesh < 0.3:
        settings['sourceMesh'] = O.bodies.append([utils.facet([(0.02, 0.02, 0.03), (0.08, 0.02, 0.03), (0.02, 0.08, 0.03)])])
    if settings.get('sourceMesh') and rng.random() < 0.5:
        for i in settings['sourceMesh']:
            O.bodies[i].state.vel = (0, 0, rng.choice([0.01, -0.01]))
    if len([b for b in O.bodies if isinstance(b.shape, wrapper.Sphere)]) == 0:
        settings['referenceDiameter'] = 0.01
    engine = sf.SimplifiedFluidEngine(**settings, label='faultFluid')
    O.engines = [wrapper.ForceResetter(), engine, wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0.1)]
    return engine, settings


def _spheres(O):
    return [b for b in O.bodies if b is not None and isinstance(b.shape, wrapper.Sphere)]


def _event(rng, O, engine, log):
    """One fault between steps; returns the engine in use afterwards (a reload rebuilds it)."""
    kinds = ['none', 'none', 'erase', 'add', 'nan', 'huge', 'zero', 'setValid', 'setInvalid', 'setCombination', 'saveLoad', 'dt',
             'removeEngine', 'reset']
    kind = rng.choice(kinds + (['resizeCell', 'resizeCell', 'stretchCell', 'stretchCell', 'shearCell'] if O.periodic else []))
    log.append(kind)
    spheres = _spheres(O)
    if kind == 'erase' and spheres:
        O.bodies.erase(rng.choice(spheres).id)
    elif kind == 'add':
        O.bodies.append(_sphere(rng, ((0.0, 0.0, 0.0), (0.1, 0.1, 0.2)), O.materials[0] if len(O.materials) else None))
    elif kind in ('nan', 'huge', 'zero') and spheres:
        b = rng.choice(spheres)
        value = {'nan': float('nan'), 'huge': 1e6, 'zero': 0.0}[kind]
        if rng.random() < 0.5:
            b.state.vel = (value, 0, 0)
        else:
            b.state.pos = (value, value, value) if kind != 'zero' else b.state.pos
    elif kind == 'setValid':
        name, value = rng.choice([('fluidDensity', 998.0), ('dragLaw', 'DiFelice'), ('fieldUpdateInterval', 3), ('buoyancy', 'hydrostatic'),
                                  ('region', ((0, 0, 0), (0.1, 0.1, 0.1))), ('mask', 1), ('cellSizeRelative', 3.0)])
        try:
            setattr(engine, name, value)
        except ValueError as e:  # valid alone, it may not fit what a combination event set before
            if str(e).split(':')[0] not in ATTRIBUTE_NAMES | {'ids, mask'}:
                raise FaultFound(f"{name}={value!r} was refused without naming the keyword: {e}")
    elif kind == 'setInvalid':
        name, value = rng.choice([('fluidDensity', -1.0), ('dragLaw', 'Stokes'), ('fieldUpdateInterval', 0), ('region', 'water'),
                                  ('ids', [0, 0]), ('verbosity', 7), ('fluidViscosity', float('nan'))])
        try:
            setattr(engine, name, value)
        except ValueError as e:
            if not str(e).startswith(name + ':'):
                raise FaultFound(f"a bad {name} was refused without naming it: {e}")
        else:
            raise FaultFound(f"{name}={value!r} was accepted")
    elif kind == 'setCombination':
        name, value = rng.choice(COMBINATIONS)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter('ignore')  # a law change clears the old law's parameters, and says so
                setattr(engine, name, value)
        except ValueError as e:
            if str(e).split(':')[0] not in ATTRIBUTE_NAMES | {'ids, mask'}:
                raise FaultFound(f"{name}={value!r} was refused without naming the keyword: {e}")
    elif kind == 'saveLoad':
        O.saveTmp('faults')
        O.loadTmp('faults')
    elif kind == 'dt':
        O.dt = O.dt * rng.choice([0.1, 10.0])
    elif kind == 'removeEngine':
        engines = O.engines
        entry = next((e for e in engines if sf.engineOf(e) is not None), None)
        if entry is not None:
            O.engines = [e for e in engines if e is not entry and sf.engineOf(e) is None]
            O.step()
            O.engines = engines  # the same object back
    elif kind == 'reset':
        O.reset()
    elif kind == 'resizeCell':
        axis, scale = rng.randrange(3), rng.choice([0.98, 1.05])
        O.cell.hSize = Matrix3(*(O.cell.hSize[i, j] * (scale if i == j == axis else 1) for i in range(3) for j in range(3)))
    elif kind == 'stretchCell':
        O.cell.velGrad = Matrix3(rng.choice([0.0, 0.5, -0.5]), 0, 0, 0, 0, 0, 0, 0, rng.choice([0.0, 0.2]))
    elif kind == 'shearCell':
        O.cell.velGrad = Matrix3(0, 0.1, 0, 0, 0, 0, 0, 0, 0)
    return kind


def _nonFinite(O):
    """The bodies whose position or velocity is not finite (as the engine reads them, before a step)."""
    return {b.id for b in O.bodies if b is not None and not (all(map(math.isfinite, b.state.pos)) and all(map(math.isfinite, b.state.vel)))}


def _checkForces(O, engine, nonFiniteBefore):
    """Every force is finite; the engine's forces went only where they should, and as it reports.
    A state may turn non-finite during the step (NewtonIntegrator, an explicit drag far above its
    stable time step): what counts is the state the engine read."""
    if engine is None:
        return
    region = engine.region
    group = set(int(i) for i in engine.groupIds)
    for b in O.bodies:
        if b is None:
            continue
        f = O.forces.f(b.id, True)
        if not all(math.isfinite(c) for c in f):
            raise FaultFound(f"body {b.id}: non-finite force {tuple(f)}")
        if f.norm() == 0 or b.isClump:  # NewtonIntegrator sums a clump's member forces onto the clump
            continue
        if b.id not in group:
            raise FaultFound(f"body {b.id} is not in the group and got a force {tuple(f)}")
        s = b.state
        if b.id in nonFiniteBefore:
            raise FaultFound(f"body {b.id} had a non-finite state and got a force")
        if not (all(map(math.isfinite, s.pos)) and all(map(math.isfinite, s.vel))):
            continue  # it diverged in this step, after the engine's force: no position to check
        margin = (s.vel.norm() * O.dt + 1e-12) * 1.01  # NewtonIntegrator moved it after the force
        if region is not None and region.lower is not None and not _inRegion(O, region, s.pos, margin):
            raise FaultFound(f"body {b.id} outside the region got a force")
        if engine.fluidForce(b.id) != f:
            raise FaultFound(f"body {b.id}: O.forces {tuple(f)} but fluidForce {tuple(engine.fluidForce(b.id))}")


def _inRegion(O, region, pos, margin):
    """Whether pos lies in the region's box, within margin; in a periodic scene wrapped into the
    region's period first, as the engine does, where near the period's ends either side counts. A
    cell deforming by its velGrad is read at field updates only: far beyond the cell, a wrap by the
    period of the last update and one by today's differ by many times the change, so such a body
    is not judged."""
    deforming = O.periodic and any(g[i, i] for g in (O.cell.velGrad, O.cell.nextVelGrad) for i in range(3))
    for a in range(3):
        x, nearEnd = pos[a], False
        if O.periodic:
            period = O.cell.hSize[a, a]
            if deforming and not -period <= x < 2 * period:
                return True
            x = region.lower[a] + (x - region.lower[a]) % period
            nearEnd = min(x - region.lower[a], region.lower[a] + period - x) <= margin
        if not (region.lower[a] - margin <= x <= region.upper[a] + margin or nearEnd):
            return False
    return True


def fullSteps(engine):
    """How many steps of the engine entered its full step (every step but the native ones)."""
    return sum(n for reason, n in engine.stepReasons.items() if reason not in ('native', 'report'))


def documented(error):
    if isinstance(error, (ValueError, sf.SimplifiedFluidError)):
        return True
    text = str(error)  # a Python error re-raised by YADE: as the native step words it, or inside PyRunner's report
    return isinstance(error, RuntimeError) and (text.startswith(DOCUMENTED) or 'PyRunner error' in text and any(d in text for d in DOCUMENTED))


def lateSetting(error):
    """The attribute a step's error refuses, when only the settings decided it; None otherwise."""
    text = str(error)
    if not isinstance(error, ValueError):
        if not text.startswith('ValueError: '):
            return None
        text = text[len('ValueError: '):]
    name = text.split(':')[0]
    return name if name in ATTRIBUTE_NAMES and not any(p in text for p in SCENE_DECIDES) else None


def _kindOf(error):
    """The error's first words, without the numbers and the PyRunner frame: what kind it is."""
    text = str(error)
    if 'ERROR:' in text:
        text = text.split('ERROR:')[-1]
    line = next((l for l in text.strip().splitlines()[::-1] if l.strip()), '')
    return ' '.join(w for w in line.split()[:8] if not any(c.isdigit() for c in w))


def runScene(seed):
    """One scene of STEPS steps with a fault before each; returns a summary dict (raises FaultFound)."""
    rng = random.Random(seed)
    O = wrapper.Omega()
    engine, settings = buildScene(rng, O)
    log, errors = [], []
    for step in range(STEPS):
        kind = _event(rng, O, engine, log)
        if kind == 'reset':
            break
        nonFiniteBefore = _nonFinite(O)
        with warnings.catch_warnings():
            warnings.simplefilter('ignore')
            try:
                O.run(1, True) if rng.random() < 0.5 else O.step()
            except Exception as e:  # noqa: BLE001  (every exception is judged here)
                if not documented(e):
                    raise FaultFound(f"step {step} after {kind}: undocumented {type(e).__name__}: {e}") from e
                late = lateSetting(e)
                if late:
                    raise FaultFound(f"step {step} after {kind}: {late} was accepted when set and refused at the step: {e}") from e
                errors.append(_kindOf(e))
                continue
        current = next((sf.engineOf(e) for e in O.engines if sf.engineOf(e) is not None), None)
        if current is not None and fullSteps(current) > 0:
            _checkForces(O, current, nonFiniteBefore)
            engine = current  # a reload rebuilt it
    return {'seed': seed, 'events': log, 'errors': errors, 'law': settings['dragLaw'], 'bodies': len(O.bodies)}
