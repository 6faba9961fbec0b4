"""SimplifiedFluidEngine: the YADE engine that applies drag from the simplified fluid model.

The engine is a PyRunner to YADE. When it is made it patches its own C++ object so that YADE's
loop calls the native step (pkg/python/NativeStep.hpp) in place of the command: a step with
nothing changed runs wholly in C++, and Python runs only for the full step (_step) when something
changed, and for the reports that need a warning or an error (_afterNativeStep). An error of a
step then reaches the user as the engine's own "SimplifiedFluidError: ..." or "ValueError: ...".
Without YADE's exported symbols (or when the patch is refused) every step runs the command
(stepMode 'python').
"""
import builtins
import contextlib
import math
import sys
import threading
import warnings
import weakref

import numpy as np

from yade import wrapper
from yade.minieigenHP import Vector3

from . import _simplifiedfluid
from .attributes import ATTRIBUTES, CONFIGURE_STEPS, DIRECTIONS, LEVEL_OF, LEVELS, isPythonName
from .bridges import NativeBridge, PythonBridge, nativeMissingSymbols
from .combinations import closestName, resolveChange
from .errors import SimplifiedFluidError, SimplifiedFluidWarning
from .distributed import mpiContext
from .persistence import UNSAVED, commandToken, engineCommand, newToken, savedSettings
from .volumecorrection import regionFractions
from .documentation import documentPath
from .outputs import OUTPUTS
from .inflowmask import inflowMaskValues
from .periodic import readCell, sameSize
from .placement import NO_INTEGRATOR, placementError
from .monitoring import levelProfile, plotScalars
from .recorderseries import RecorderSeries, nextPythonStep
from .vtkoutput import PvdCollection, writeImageData

__all__ = ['SimplifiedFluidEngine', 'SimplifiedFluidError', 'SimplifiedFluidWarning', 'engineOf']

SETTINGS, GROUP, GRID, FIELD = range(len(LEVELS))
FRESH = len(LEVELS)  # nothing stale
# While something reads gravity (buoyancy, implicit drag), a full step reads it again at least this
# often: native steps cannot read NewtonIntegrator's gravity.
GRAVITY_REREAD_STEPS = 100
# Above this many cells a pressure-model grid is warned of: its solve then takes seconds per update.
PRESSURE_CELLS_WARNING = 1_000_000
# Engines rebuilt for a reloaded scene's PyRunner, by the token in that PyRunner's command: engineOf
# finds them from O.engines. Weak: the stepper that patched the PyRunner keeps its engine alive.
_HOSTED = weakref.WeakValueDictionary()
# True while an engine is made to be hosted by a loaded scene's PyRunner inside a step: that
# PyRunner, not the engine's own object, is the one to patch.
_makingHosted = False
# Every engine made in this process, for what a change of the scene must reach (sceneChanged).
_ENGINES = weakref.WeakSet()


def sceneChanged():
    """A change of the scene a native step cannot see (the periodic cell): every engine's next step
    runs in Python and reads the scene again."""
    for engine in list(_ENGINES):
        engine._cellChanged = True
        engine._native.invalidate()


def _runEngine(token):
    """The PyRunner command, where the engine is not patched: find this engine in O.engines by its
    token and run its full step."""
    O = wrapper.Omega()
    engines = O.engines
    token = str(token)
    for engine in engines:
        if isinstance(engine, SimplifiedFluidEngine) and engine._token == token:
            # PeriodicEngine skips a step when O.iter did not grow since its last run (a new scene,
            # O.load of an earlier state); this engine must run at every step.
            wrapper.PyRunner.__setattr__(engine, 'iterLast', -1)
            engine._step()
            return
    _rebuildReloaded(O, engines, token)


def rebuiltEngine(runner, iteration, hosted=False):
    """The engine a loaded scene's PyRunner stands for (YADE saves the engine as that PyRunner and
    its command), with its settings, label and token; None for any other PyRunner. What could not
    be saved (a predicate, a callable) must be set again before the engine's first step."""
    global _makingHosted
    token = commandToken(runner.command)
    settings = savedSettings(runner.command, token) if token is not None else None
    if settings is None:
        return None
    unsaved = settings.pop(UNSAVED, ())
    _makingHosted = hosted
    try:
        engine = SimplifiedFluidEngine(**settings, label=runner.label, dead=runner.dead)
    finally:
        _makingHosted = False
    engine._token, engine._unsaved = token, tuple(unsaved)
    # Set on the PyRunner before the engine stood in its place (a load where nothing hosted it): the
    # user's change, taken now. It went into the Python wrapper it was set on, mostly the one YADE
    # maps the label to (each read of O.engines makes a wrapper of its own).
    labelled = getattr(builtins, runner.label, None) if runner.label else None
    wrappers = [w for w in (labelled, runner) if isinstance(w, wrapper.PyRunner) and w.command == runner.command]
    setOnRunner = {name: value for w in wrappers for name, value in getattr(w, '__dict__', {}).items() if name in _ATTRIBUTE}
    if setOnRunner:
        engine.set(**setOnRunner)
    engine._saveCommand()
    engine._warnIfBetweenUpdates(iteration, "the scene was loaded (O.load, or yade.mpy's copy to a worker)")
    return engine


def _rebuildReloaded(O, engines, token):
    """A loaded scene's PyRunner that runs inside a step, before any SimplifiedFluidEngine was put in
    its place (the scene was loaded before this package was imported, and the step's command
    imported it): rebuild the engine and run this step with it. With the native bridge the engine
    patches that PyRunner in place, so O.engines stays what the script makes it. Otherwise the engine
    takes the PyRunner's place in O.engines, from the next step on (YADE defers engine changes made
    inside a step)."""
    for k, runner in enumerate(engines):
        if not isinstance(runner, wrapper.PyRunner) or commandToken(runner.command) != token:
            continue
        engine = rebuiltEngine(runner, O.iter, hosted=True)
        if engine is None:
            continue
        if not engine._hostIn(runner):
            engines[k] = engine
            O.engines = engines
        engine._step()
        return
    raise SimplifiedFluidError('SimplifiedFluidEngine: the engine that owns this command is no longer in O.engines; '
                               'create a new SimplifiedFluidEngine')


def _boxesOverlap(a, b):
    """Whether the bounding boxes of two regions overlap (regions not yet set are taken to)."""
    if a is None or b is None or a.lower is None or b.lower is None:
        return True
    return all(a.lower[i] < b.upper[i] and b.lower[i] < a.upper[i] for i in range(3))


def engineOf(entry):
    """The SimplifiedFluidEngine behind an entry of O.engines: the entry itself, or, for the PyRunner
    of a reloaded scene, the engine rebuilt from it at its first step; None for any other engine."""
    if isinstance(entry, SimplifiedFluidEngine):
        return entry
    if isinstance(entry, wrapper.PyRunner):
        token = commandToken(entry.command)
        engine = _HOSTED.get(token) if token is not None else None
        if engine is not None and engine._host is not None and engine._host.command == entry.command:
            return engine
    return None


def _someIds(ids, shown=10):
    """'3, 7, 12' or, for a long list, its first ids and how many more."""
    text = ', '.join(map(str, ids[:shown]))
    return text if len(ids) <= shown else f"{text} and {len(ids) - shown} more"


_NAMES = tuple(a.name for a in ATTRIBUTES)
_ATTRIBUTE = {a.name: a for a in ATTRIBUTES}
_DEFAULTS = {a.name: a.default for a in ATTRIBUTES}
_YADE_KEYWORDS = ('label', 'dead')
# What YADE's Engine offers that a user may set on this engine besides its attributes.
_YADE_SETTABLE = _YADE_KEYWORDS + ('execTime', 'execCount', 'ompThreads', 'timingDeltas')
# PyRunner's own knobs: the engine runs at every step with a command of its own, so they would do nothing.
_RUNNER_KNOBS = ('command', 'iterPeriod', 'virtPeriod', 'realPeriod', 'nDo', 'nDone', 'initRun', 'iterLast', 'virtLast',
                 'realLast', 'updateGlobals', 'ignoreErrors')


def _unknownName(name):
    if name in _RUNNER_KNOBS:
        return (f"{name}: a PyRunner's {name} does not apply to SimplifiedFluidEngine, which runs at every step with a "
                "command of its own; the field is rebuilt every fieldUpdateInterval steps")
    return f"SimplifiedFluidEngine has no attribute {name!r}{closestName(name, _NAMES + _YADE_SETTABLE)}"


def _attributeProperty(attribute):
    """Set from any thread: a change of one attribute (SimplifiedFluidEngine.set)."""
    name = attribute.name

    def get(self):
        with self._lock:
            return self._pending[name][0] if name in self._pending else self._values[name]

    def set(self, value):
        self._change({name: value}, stacklevel=4)  # the warnings point at the user's assignment
    return property(get, set, doc=attribute.doc)


def _classDoc():
    lines = [
        f"Drag on particles from a simplified, one-dimensional fluid field ({documentPath('model.md')}).",
        "",
        "Put it in O.engines after ForceResetter and before NewtonIntegrator (its first step refuses other places), e.g.",
        "    SimplifiedFluidEngine(region=((0,0,0),(1,1,1)), fluidDensity=1000, fluidViscosity=1e-6, label='fluid')",
        "",
        "Every step it bins the group's spheres on a regular grid over the region (every fieldUpdateInterval",
        "steps), solves the mass balance of each level along `direction` for the fluid velocity (or, with",
        "flowModel='pressure', of each cell in three dimensions), and adds",
        "F = attenuate * 1/2 rho_f C_d (pi r^2) |w| w, w = u_f - v_p, to every group sphere inside the region.",
        "",
        "Attributes (set in the constructor or later; checked when set):",
    ]
    for a in ATTRIBUTES:
        lines.append('  ' + a.describe())
    lines += [
        "",
        "Outputs and methods (name (kind; shape; [unit]): meaning; the fields after the first step):",
    ]
    lines += ['  ' + o.describe() for o in OUTPUTS]
    lines += ["", f"The attributes and outputs as tables: {documentPath('attributes.md')}."]
    return "\n".join(lines)


class _PredicateTest:
    """A yade.pack predicate region on the particles inside its box (StepRequest.regionTest)."""

    def __init__(self, predicate, offset):
        self.predicate, self.offset = predicate, np.asarray(offset)

    def __call__(self, positions, inRegion):
        keep = np.ones(len(inRegion), dtype=np.uint8)
        shifted = positions - self.offset  # the predicate stands where the region was at O.time = 0
        for k in np.flatnonzero(inRegion).tolist():
            keep[k] = bool(self.predicate(Vector3(*shifted[k]), 0.0))
        return keep


def _output(name, read, doc):
    """A read-only output of the model, read while no native step runs (from any thread)."""
    def get(self):
        with self._native.reading():
            return read(self._grid(name))
    return property(get, doc=doc)


class SimplifiedFluidEngine(wrapper.PyRunner):
    __doc__ = _classDoc()

    def __init__(self, **kw):
        unknown = [k for k in kw if k not in _NAMES + _YADE_KEYWORDS]
        if unknown and unknown[0] in _RUNNER_KNOBS:
            raise TypeError(_unknownName(unknown[0]))
        if unknown:
            raise TypeError(f"SimplifiedFluidEngine: unknown attribute {unknown[0]!r}{closestName(unknown[0], _NAMES + _YADE_KEYWORDS)}; "
                            f"valid: {', '.join(_NAMES + _YADE_KEYWORDS)}")
        label = kw.get('label', '')
        if label and not isPythonName(label):
            raise ValueError(f"label: {label!r} is not a Python name (letters, digits and _, not starting with a digit, not a "
                             "Python keyword); YADE maps every engine label to a name")
        wrapper.PyRunner.__init__(self, **{k: kw.pop(k) for k in _YADE_KEYWORDS if k in kw})
        runner = wrapper.PyRunner.__setattr__
        runner(self, 'iterPeriod', 1)
        runner(self, 'initRun', True)
        # The command imports what it runs, so YADE need not copy the caller's locals into __main__
        # before each run (PyRunner('pass') measured 22 against 30 us a step at N = 1e3).
        runner(self, 'updateGlobals', False)
        self._lock = threading.Lock()  # guards _pending and _given against the stepping thread
        self._values = {a.name: a.default for a in ATTRIBUTES}  # read by the step only
        self._pending = {}  # name -> (checked value, value as given): set since the last step
        self._given = {}
        self._native = _simplifiedfluid.NativeStepper(self)
        self._host = None  # the reloaded scene's PyRunner that YADE calls in this engine's place
        self._token = newToken()
        self._unsaved = ()  # settings a loaded scene could not keep, to be set again before the first step
        self._saveCommand()
        self._patchRefusal = None  # why YADE's loop cannot call the native step; None: not refused (or not tried)
        self._model = _simplifiedfluid.FluidModel()
        self._bridge = None
        self._staleFrom = SETTINGS  # the first stale level (LEVELS); FRESH: nothing
        self._bodyCount = self._lastIter = None
        self._sortedIds = np.zeros(0, dtype=np.int32)
        self._medianDiameter = 0.0
        self._meshIds = self._meshFacetIds = []
        self._warned = set()
        self._assertions = {}
        self._offOwnBlock = 0  # under yade.mpy: the most spheres off this rank's block at a step since the last field update
        self._pvd = None
        self._series = {}  # VTKRecorder.fileName -> RecorderSeries
        self._offsetStale = True
        self._gravityFree = False  # True: the model holds no gravity term and nothing needs one
        self._mpi = self._groupRank = None  # the MPI context (yade.mpy) and the rank the group was made for
        self._cell = self._period = None  # the periodic cell of the last full step, and the period the model wraps into
        self._cellChanged = False  # the cell was changed from Python since the last full step
        self._ownIds = None  # under yade.mpy: mpy's list of this rank's bodies when the group was read
        self.set(**kw)
        self._applyPending()
        _ENGINES.add(self)
        # Patched now, so that every step, the first included, enters through the native action and its
        # errors read as the engine's own.
        if not nativeMissingSymbols and not _makingHosted:
            self._patchRefusal = self._native.patchEngine(NativeBridge().impl) or None

    def set(self, **changes):
        """Sets several attributes in one change, in any order, e.g. engine.set(dragLaw='constCd', Cd=0.5).
        Every value and their combination are checked now, and nothing is set if one is refused
        (ValueError naming the keyword). A new dragLaw or flowModel clears what only the old one
        reads and the change does not set, and warns of it. The change takes effect whole at the
        start of the next step; it may be made from any thread, also during O.run()."""
        try:
            self._change(changes, stacklevel=3)
        except (ValueError, AttributeError) as refusal:  # the user's call is the place to show, not the checks inside
            raise refusal.with_traceback(None) from None

    def _change(self, changes, stacklevel):
        for name in changes:
            if name not in _ATTRIBUTE:
                raise AttributeError(_unknownName(name))
        checked = {name: _ATTRIBUTE[name].check(name, value) for name, value in changes.items()}
        with self._lock:
            current = {**self._values, **{name: pending[0] for name, pending in self._pending.items()}}
            values, cleared = resolveChange(current, checked, _DEFAULTS)
            for name, value in changes.items():
                self._pending[name] = (checked[name], value)
                self._given[name] = value
            for name in cleared:
                self._pending[name] = (_DEFAULTS[name], _DEFAULTS[name])
                self._given.pop(name, None)
            self._unsaved = tuple(n for n in self._unsaved if n not in changes)
            self._saveCommand()
        self._native.invalidate()
        if cleared and values['verbosity'] >= 1:
            selector = 'dragLaw' if 'dragLaw' in changes else 'flowModel'
            warnings.warn(f"{selector}={values[selector]!r} does not read {', '.join(f'{n}={v!r}' for n, v in cleared.items())}; "
                          f"cleared to the default", SimplifiedFluidWarning, stacklevel=stacklevel)

    def __setattr__(self, name, value):
        if name.startswith('_'):
            wrapper.PyRunner.__setattr__(self, name, value)
            return
        if name in _ATTRIBUTE or name in _YADE_SETTABLE:
            if name == 'label' and value and not isPythonName(value):
                raise ValueError(f"label: {value!r} is not a Python name (letters, digits and _, not starting with a digit, "
                                 "not a Python keyword); YADE maps every engine label to a name")
            try:
                wrapper.PyRunner.__setattr__(self, name, value)
            except (ValueError, AttributeError) as refusal:
                raise refusal.with_traceback(None) from None
            return
        raise AttributeError(_unknownName(name))

    def updateAttrs(self, attributes):
        """YADE's updateAttrs: this engine's attributes in one change (set), YADE's own as YADE sets them."""
        ours = {k: v for k, v in attributes.items() if k in _ATTRIBUTE}
        for name, value in attributes.items():
            if name not in ours:
                setattr(self, name, value)
        if ours:
            self.set(**ours)

    def dict(self):
        """YADE's dict(): YADE's own attributes, without the PyRunner's knobs, and this engine's."""
        mine = {k: v for k, v in wrapper.PyRunner.dict(self).items() if k not in _RUNNER_KNOBS}
        with self._lock:
            mine.update({name: self._pending[name][0] if name in self._pending else self._values[name] for name in _NAMES})
        return mine

    def __getattr__(self, name):  # only for names that are not found
        raise AttributeError(_unknownName(name) if not name.startswith('_') else
                             f"'SimplifiedFluidEngine' object has no attribute {name!r}")

    # ---- the PyRunner YADE calls ---------------------------------------------------------------
    def _saveCommand(self):
        """The command O.save keeps of the engine: its settings, on the PyRunner YADE calls."""
        wrapper.PyRunner.__setattr__(self._host if self._host is not None else self, 'command', engineCommand(self._token, self._given))

    def _hostIn(self, runner):
        """Patches a reloaded scene's PyRunner so that YADE's loop calls this engine's step through
        it; False when that cannot be done (no native bridge)."""
        self._bridge = self._makeBridge()
        if self._bridge.name != 'native' or self._native.patchEngine(self._bridge.impl, runner):
            return False
        self._host = runner
        self._saveCommand()
        _HOSTED[self._token] = self
        if runner.label:
            setattr(builtins, runner.label, self)  # the label names the engine, as YADE maps labels
        return True

    # ---- configuration -----------------------------------------------------------------------
    def _invalidate(self, level):
        self._staleFrom = min(self._staleFrom, level)

    def _applyPending(self):
        """The settings set since the last step, taken whole (from the step's thread)."""
        with self._lock:
            pending, self._pending = self._pending, {}
        for name, (value, given) in pending.items():
            self._values[name] = value
            self._invalidate(LEVEL_OF[name])

    def _configure(self):
        """The model from the current values (CONFIGURE_STEPS); the levels from _staleFrom on are redone by the step.
        The values were checked, alone and together, when they were set (set); only the region can be missing."""
        v = self._values
        if self._unsaved:
            raise SimplifiedFluidError(f"{self._name()}: {', '.join(self._unsaved)} could not be saved with the scene (a "
                                       "yade.pack predicate or a Python callable); set it again on the loaded engine, e.g. "
                                       f"{self.label or 'engine'}.{self._unsaved[0]} = ..., before the next step")
        if v['region'] is None:
            raise ValueError("region: required; give a box ((xmin,ymin,zmin),(xmax,ymax,zmax)) or a yade.pack predicate")
        for configure in CONFIGURE_STEPS:
            configure(self._model, v)
        if v['fluidDensity'] == 0:
            self._warnOnce('zeroDensity', 'fluidDensity is 0, so the drag is zero; set fluidDensity [kg/m^3]')
        if v['fluidViscosity'] == 0 and v['dragLaw'] != 'constCd':
            self._warnOnce('zeroViscosity', f"{self._name()}: fluidViscosity is 0, so dragLaw={v['dragLaw']!r} takes its inviscid limit (an "
                           "infinite Reynolds number); set fluidViscosity, the kinematic viscosity nu = mu / rho_f [m^2/s] "
                           "(water: 1e-6; HydroForceEngine's viscoDyn is the dynamic one, mu)")
        if self._staleFrom <= SETTINGS:
            self._bridge = None
        self._gravityFree = False  # _setBuoyancy sets the gravity terms again
        self._offsetStale = True
        self._invalidate(FIELD)  # new settings take effect at once

    def _makeBridge(self):
        mode = self._values['bridge']
        if mode == 'python':
            return PythonBridge()
        if not nativeMissingSymbols:
            return NativeBridge()
        if mode == 'native':
            raise SimplifiedFluidError("bridge: 'native' requested, but YADE does not export: " + ', '.join(nativeMissingSymbols))
        self._warnOnce('fallback', 'SimplifiedFluidEngine: native bridge unavailable (missing: ' + ', '.join(nativeMissingSymbols)
                       + '); using the slower Python path (bridgeInUse = "python")')
        return PythonBridge()

    # ---- reporting ---------------------------------------------------------------------------
    def _warnOnce(self, kind, message):
        """Each kind once per engine. Python's default filter shows a warning once per text and place;
        a fresh registry makes a new engine (after O.reset, in a session that runs a script again) say
        it again, while a user's own filters still apply."""
        if self._values['verbosity'] >= 1 and kind not in self._warned:
            self._warned.add(kind)
            frame = sys._getframe(2)
            warnings.warn_explicit(message, SimplifiedFluidWarning, frame.f_code.co_filename, frame.f_lineno,
                                   module=frame.f_globals.get('__name__'), registry={})

    def _assert(self, kind, count, message, total=None):
        """The verbosity rule for model assertions: 2 raises, 1 warns once, 0 counts silently.
        total: under yade.mpy, the count summed over the ranks, for an assertion decided on every rank
        at once; then at verbosity 2 every rank raises, those with no count of their own included."""
        total = count if total is None else total
        if not total:
            return
        if count:
            self._assertions[kind] = self._assertions.get(kind, 0) + int(count)
        if self._values['verbosity'] == 2:
            raise SimplifiedFluidError(message + ' (set verbosity=1 to warn instead, 0 to ignore)')
        if count:
            self._warnOnce(kind, message)

    def _warnIfBetweenUpdates(self, iteration, what):
        """A field rebuilt between two scheduled updates is built from a later state than the one it
        replaces: the drag differs from an uninterrupted run's until the next update."""
        interval = self._values['fieldUpdateInterval']
        if iteration % interval:
            nextUpdate = iteration + interval - iteration % interval
            self._warnOnce('betweenUpdates', f"SimplifiedFluidEngine: {what} at iteration {iteration}, between two field updates "
                           f"(fieldUpdateInterval={interval}); the field is rebuilt from the current state, so until the update "
                           f"at iteration {nextUpdate} the drag differs from an uninterrupted run's. Save (or start yade.mpy) "
                           f"at a multiple of fieldUpdateInterval to continue exactly")

    # ---- the group ---------------------------------------------------------------------------
    def _refreshGroup(self, O):
        v = self._values
        bodies = O.bodies
        count = len(bodies)
        if v['ids'] is None:
            candidates = bodies
        else:
            candidates = (bodies[i] for i in v['ids'] if i < count)
        ids, radii, masses = [], [], []
        mask = v['mask']
        rank = self._mpi.rank if self._mpi else None
        for b in candidates:
            if b is None or not isinstance(b.shape, wrapper.Sphere):
                continue
            if rank is not None and b.subdomain != rank:
                continue  # under MPI a rank bins and drags only the bodies it owns, never mirrors
            if mask and not (b.groupMask & mask):
                continue
            ids.append(b.id)
            radii.append(b.shape.radius)
            masses.append(b.state.mass)
        self._meshIds = self._collectMesh(bodies, count)
        if v['sourceMesh'] is not None and not self._meshIds and not (self._mpi and self._mpi.rank != 0):
            raise SimplifiedFluidError(f"sourceMesh: {v['sourceMesh']!r} selects no facet in the scene; give the ids or the "
                                       "groupMask of Facet bodies, or set sourceMesh=None for no mesh")
        self._ownIds = self._mpi.ownIds(O) if self._mpi else None
        order = np.argsort(ids, kind='stable')
        self._sortedIds = np.asarray(ids, dtype=np.int32)[order]
        self._medianDiameter = 2 * float(np.median(radii)) if radii else 0.0
        self._model.setMembers(self._sortedIds, np.asarray(radii, dtype=np.float64)[order], np.asarray(masses, dtype=np.float64)[order])
        self._bodyCount = count
        self._groupRank = rank
        self._checkSharedBodies(O, count)
        if not self._mpi:  # under MPI the field stays on the common schedule; a local refresh must not force an update
            self._invalidate(FIELD)  # the field belongs to the old group

    def _steppedThrough(self):
        """The last iteration this engine stepped (natively or not)."""
        return self._native.lastIteration if self._native.armed else self._lastIter

    def _checkSharedBodies(self, O, count):
        """No body may get the drag of two fluid engines: checked whenever the group is read, against
        every other engine in O.engines whose group is current (it stepped this scene up to now)."""
        mine = self._sortedIds
        if not len(mine):
            return
        for entry in O.engines:
            other = engineOf(entry)
            if other is None or other is self or entry.dead or not len(other._sortedIds) or other._bodyCount != count \
                    or other._steppedThrough() not in (O.iter, O.iter - 1):
                continue
            shared = np.intersect1d(mine, other._sortedIds, assume_unique=True)
            if shared.size and _boxesOverlap(self._values['region'], other._values['region']):
                raise SimplifiedFluidError(f"{self._name()}: body {shared[0]} ({shared.size} in all) is also in the group of "
                                           f"{other._name()}, inside both regions, so both would add their drag to it; give each "
                                           "body to one engine (mask, ids or region) or take one of them out of O.engines")

    def _name(self):
        return f"SimplifiedFluidEngine {self.label!r}" if self.label else 'SimplifiedFluidEngine'

    def _followCell(self, O):
        """The periodic cell of this step (periodic.py): the period the model wraps positions into, and
        the box of region='cell'. A deforming cell is followed at each field update; between them the
        period of the last update stays."""
        cell = readCell(O)
        interval = self._values['fieldUpdateInterval']
        changed, self._cellChanged = self._cellChanged, False  # set from Python (sceneChanged): taken at once
        if cell is not None and cell.deforming and self._period is not None and O.iter % interval and self._staleFrom == FRESH \
                and not changed:
            self._cell = cell
            return
        region = self._values['region']
        if region is not None and region.followsCell:
            if cell is None:
                raise SimplifiedFluidError("region: 'cell' is the whole periodic cell, and the scene is not periodic; set "
                                           "O.periodic = True and O.cell.hSize, or give a box")
            if not sameSize(region.upper, cell.size):
                region.fitCell(cell.size)
                self._invalidate(GRID)
        period = cell.size if cell is not None else None
        if (period is not None or self._period is not None) and not sameSize(period, self._period):
            self._model.setPeriodicity((period is not None,) * 3, period or (0.0, 0.0, 0.0))
            self._period = period
            self._invalidate(GRID)  # the grid's periodic axes follow the period
        self._cell = cell

    def _checkPlacement(self, O):
        """Whether this engine's forces reach a NewtonIntegrator in the step (placement.py): an error
        if they cannot, a warning once if there is no integrator at all."""
        engines = O.engines
        position = next((k for k, e in enumerate(engines) if e is self or (self._host is not None and e is self._host)), None)
        if position is None:
            return
        problem = placementError(engines, position, self._name())
        if problem is NO_INTEGRATOR:
            self._warnOnce('noIntegrator', f"{self._name()}: {NO_INTEGRATOR}")
        elif problem:
            raise SimplifiedFluidError(problem)

    def _ownersChanged(self, O):
        """Under migration: whether mpy's list of this rank's bodies changed since the group was read
        (a list comparison, not a loop over the bodies)."""
        ids = self._mpi.ownIds(O)
        return ids is None or ids != self._ownIds

    def _collectMesh(self, bodies, count):
        spec = self._values['sourceMesh']
        if spec is None or (self._mpi and self._mpi.rank != 0):
            return []  # under yade.mpy the master, which owns and moves the facets, measures the mesh
        if isinstance(spec, int):
            candidates = (b for b in bodies if b.groupMask & spec)
        else:
            candidates = (bodies[i] for i in spec if i < count)
        return [b.id for b in candidates if b is not None and isinstance(b.shape, wrapper.Facet)]

    def _updateSourceMesh(self, O):
        """The facets' world triangles and their centroid velocity along direction."""
        axis = DIRECTIONS.index(self._values['direction'])
        bodies = O.bodies
        facets = [bodies[i] for i in self._meshIds]
        facets = [b for b in facets if b is not None]  # facets erased since the last refresh drop out
        self._meshFacetIds = [b.id for b in facets]  # the bodies of the triangles the mesh report names
        vertices, velocity = np.empty((3 * len(facets), 3)), np.empty(len(facets))
        for n, b in enumerate(facets):
            s = b.state
            world = [s.pos + s.ori * p for p in b.shape.vertices]
            centroid = (world[0] + world[1] + world[2]) / 3
            velocity[n] = (s.vel + s.angVel.cross(centroid - s.pos))[axis]
            vertices[3 * n:3 * n + 3] = world
        if self._period is not None and len(vertices):
            vertices = self._meshInPeriod(vertices)
        self._model.setSourceMesh(vertices, velocity, self._values['meshSamples'])

    def _meshInPeriod(self, vertices):
        """The mesh moved whole by whole periods, so that its centroid lies in the region's period (the
        wrap of the particles, doc/model.md); a mesh that then still reaches beyond the period along a
        periodic axis is measured only inside the grid, and said so once."""
        origin, period = np.asarray(self._model.gridOrigin()), np.asarray(self._period)
        shift = period * np.floor((vertices.mean(axis=0) - origin) / period)
        vertices = vertices - shift
        beyond = [DIRECTIONS[a] for a, periodic in enumerate(self._model.periodicAxes()) if periodic
                  and (vertices[:, a].min() < origin[a] - 1e-9 * period[a] or vertices[:, a].max() > origin[a] + period[a] * (1 + 1e-9))]
        if beyond:
            self._warnOnce('meshAcrossPeriod', f"sourceMesh straddles the periodic boundary along {', '.join(beyond)}: the part "
                           "beyond it is not measured (the mesh is moved whole by periods, not cut)")
        return vertices

    # ---- the grid and the inputs of a field update ---------------------------------------------
    def _buildGrid(self, mpi=None):
        """Sizes the grid; False when there is nothing to size it by (under MPI: on no rank)."""
        v, m = self._values, self._model
        if mpi and not v['referenceDiameter']:  # D is the largest diameter of the whole group, on every rank
            largest = np.array([m.maxDiameter()])
            mpi.reducer.max(largest)
            if largest[0] <= 0:
                return False
            m.setReferenceDiameter(float(largest[0]))
        wasPeriodic = tuple(m.periodicAxes()) if m.hasGrid else (False,) * 3
        sizing = m.buildGrid()
        lost = [DIRECTIONS[a] for a in range(3) if wasPeriodic[a] and not m.periodicAxes()[a]]
        if lost:
            self._warnOnce('periodicAxisLost', f"{self._name()}: the region no longer spans the periodic cell along "
                           f"{', '.join(lost)}, so the grid is no longer periodic there, and spheres beyond the region get no "
                           "drag (plotData()['outsideRegion'] counts them); use region='cell' to follow the cell")
        fractions = None
        if v['volumeCorrection'] and v['region'].predicate is not None:
            fractions = regionFractions(v['region'].predicate, v['region'].lower, m.cellSize(), m.gridShape(), v['volumeSamples'])
        m.setVolumeCorrection(v['volumeCorrection'], fractions)
        mask = v['inflowMask']
        m.setInflowMask(None if mask is None else inflowMaskValues(mask, m.gridOrigin(), m.cellSize(), m.gridShape(),
                                                                   DIRECTIONS.index(v['direction'])))
        cells = int(np.prod(m.gridShape()))
        if v['flowModel'] == 'pressure' and cells > PRESSURE_CELLS_WARNING:
            self._warnOnce('largePressureGrid', f"flowModel='pressure' on {cells} cells: every field update solves a system of "
                           f"that size, seconds at 1e6 cells (doc/performance.md); raise cellSizeRelative or "
                           f"fieldUpdateInterval, or use flowModel='level'")
        if sizing['raisedToDiameter']:
            self._warnOnce('cellRaised', f"cellSizeRelative={self._values['cellSizeRelative']} gives cells smaller than the "
                           f"largest diameter; raised to one diameter ({self._model.maxDiameter():g} m)")
        self._checkCellsAgainstDiameters()
        self._invalidate(FIELD)
        return True

    def _checkCellsAgainstDiameters(self):
        """Polydisperse groups: cells sized by a few large spheres are coarse for the rest, and cells
        below the largest sphere (a referenceDiameter) clip with centroid binning. Said once each."""
        v, m = self._values, self._model
        largest, median = m.maxDiameter(), self._medianDiameter
        h, shape = min(m.cellSize()), ' x '.join(map(str, m.gridShape()))
        if not v['referenceDiameter'] and median > 0 and largest > 3 * median:
            self._warnOnce('polydisperse', f"the cells are sized by the group's largest diameter, {largest:g} m, {largest / median:.1f} "
                           f"times its median diameter {median:g} m: cellSizeRelative={v['cellSizeRelative']:g} gives cells of "
                           f"{h:g} m, a grid of {shape}; for finer cells set referenceDiameter, keeping cells of 2 to 3 largest "
                           "diameters with volumeFractionMethod='overlap' (the user guide, 'Choosing the cell size', says how)")
        if v['referenceDiameter'] and v['volumeFractionMethod'] == 'centroid' and largest > h:
            self._warnOnce('cellsBelowDiameter', f"the cells ({h:g} m) are smaller than the largest sphere ({largest:g} m): with "
                           "centroid binning a sphere's whole volume falls in the cell of its centre, which then clips at "
                           "volumeFractionMax, and in cells of about its own size a large sphere hinders its own settling; keep cells "
                           "of 2 to 3 largest diameters, with volumeFractionMethod='overlap'")

    def _setBuoyancy(self, O):
        v, m = self._values, self._model
        needsGravity = v['buoyancy'] != 'none' or v['dragIntegration'] == 'implicit'
        if not needsGravity and self._gravityFree:
            return  # nothing reads gravity, and the model already holds none
        self._gravityFree = not needsGravity
        m.setBuoyancyPerVolume((0.0, 0.0, 0.0))
        m.setPressureGradientGravity(None)
        m.setDragGravity((0.0, 0.0, 0.0))
        if not needsGravity:
            return
        gravity = next((e.gravity for e in O.engines if isinstance(e, wrapper.NewtonIntegrator) and not e.dead), None)
        m.setDragGravity(tuple(gravity) if gravity is not None else (0.0, 0.0, 0.0))  # in implicit drag's other acceleration
        if v['buoyancy'] == 'none':
            return
        if gravity is None:
            raise SimplifiedFluidError(f"buoyancy: {v['buoyancy']!r} needs the gravity of a NewtonIntegrator in O.engines "
                                       f"({self._name()}), and none is there alive")
        if v['buoyancy'] == 'hydrostatic':
            m.setBuoyancyPerVolume(tuple(-v['fluidDensity'] * g for g in gravity))
        else:
            m.setPressureGradientGravity(tuple(gravity))

    def _regionOffset(self, time):
        motion = self._values['regionMotion']
        if motion is None:
            return (0.0, 0.0, 0.0)
        offset = tuple(time * c for c in motion) if isinstance(motion, tuple) else tuple(float(c) for c in motion(time))
        if len(offset) != 3 or not all(map(math.isfinite, offset)):
            raise SimplifiedFluidError(f"regionMotion: the callable returned {offset!r} at t={time}; expected 3 finite numbers")
        return offset

    def _beforeFieldUpdate(self, O):
        """Inputs read with the field, not at every step: the source mesh and gravity."""
        if self._meshIds:
            self._updateSourceMesh(O)
        else:
            self._model.clearSourceMesh()
        self._setBuoyancy(O)

    # ---- the step ----------------------------------------------------------------------------
    def _step(self):
        """The full step, in Python: it takes the settings set since the last step, redoes what is
        stale, runs the model's step on the bridge, reports, and arms the native step for the next
        ones. YADE runs it through the command until the engine is patched, then through the native
        step whenever that does not apply."""
        native = self._native
        if native.armed:
            self._lastIter = native.lastIteration  # the native steps since the last full one
        native.disarm()
        self._applyPending()
        O = wrapper.Omega()
        self._followCell(O)
        if self._staleFrom < FRESH:
            self._configure()
        if self._bridge is None:
            self._bridge = self._makeBridge()
        model, iteration = self._model, O.iter
        # Under yade.mpy every rank, the master included, takes part in each reduction: no early
        # return there, and field updates fall on the same iterations everywhere.
        mpi = self._mpi = mpiContext(self._mpi)
        if mpi and self._cell is not None:
            raise SimplifiedFluidError(f"{self._name()}: periodic cells (O.periodic) are not supported under yade.mpy; run the "
                                       "periodic scene serially")
        rank = mpi.rank if mpi else None
        hasMesh = self._values['sourceMesh'] is not None
        fieldDue = iteration % self._values['fieldUpdateInterval'] == 0
        continuous = self._lastIter is not None and iteration == self._lastIter + 1
        if rank != self._groupRank:  # split or merged by mpy: every rank sizes the grid and the field again, together
            if self._lastIter is not None:
                self._warnIfBetweenUpdates(iteration, 'yade.mpy split or merged the scene')
            self._invalidate(GRID)
        if not continuous or self._staleFrom < FRESH:
            self._checkPlacement(O)
        if self._staleFrom <= GROUP or not continuous or len(O.bodies) != self._bodyCount or rank != self._groupRank \
                or (mpi and (fieldDue or (mpi.migrating and self._ownersChanged(O)))):  # under MPI bodies change owners
            self._refreshGroup(O)
        self._lastIter = iteration
        if self._nothingToStep(hasMesh, mpi):
            return
        if self._staleFrom <= GRID and not self._buildGrid(mpi):
            return  # no particle on any rank and no referenceDiameter: nothing to size a grid by
        offset = self._regionOffset(O.time)
        if self._values['regionMotion'] is not None or self._offsetStale:
            model.setRegionOffset(offset)  # a static region keeps the offset it was set to
            self._offsetStale = False
        # On iterations, never on wall-clock time: multiples of the interval (so a reloaded or
        # restarted run keeps the schedule), and at once when there is no field yet.
        update = self._staleFrom <= FIELD or fieldDue
        report = self._stepModel(O, update, mpi, offset)
        if not report.applied:  # bodies were erased: drop them before anything reads them, and step again
            self._refreshGroup(O)
            if self._nothingToStep(hasMesh, mpi):
                return
            report = self._stepModel(O, True, mpi, offset)
        self._staleFrom = FRESH
        with self._forcesTakenBackOnError():
            if report.fieldUpdated and self._meshIds:
                self._checkMesh()
            self._report(report, O.dt)
            period = self._values['vtkPeriod']
            if period and iteration % period == 0:
                self._writeSeriesStep(O)
            recorders = self._followRecorders(O)
        self._armNativeStep(iteration, mpi, recorders)

    def checkScene(self):
        """Makes at once the checks of the engine's first step that the current scene allows: the
        settings, the group, the source mesh and, when the group has particles (or referenceDiameter
        is set), the grid's size. Raises ValueError or SimplifiedFluidError saying what to change.
        Nothing is stepped and no force is added; the first step reads the scene again."""
        self._applyPending()
        O = wrapper.Omega()
        self._followCell(O)
        self._configure()
        self._refreshGroup(O)
        if self._model.memberCount() or self._values['referenceDiameter']:
            self._buildGrid()

    def _nothingToStep(self, hasMesh, mpi):
        """No particle, and no mesh, or a mesh but nothing yet to size a grid by (the fluid may be
        enabled before the particles are inserted): the step does nothing. Under yade.mpy every rank
        still takes part in the step's collectives."""
        m = self._model
        if mpi or m.memberCount():
            return False
        if not hasMesh:
            return True
        if self._values['referenceDiameter'] or (m.hasGrid and self._staleFrom > GRID):
            return False  # the mesh moves the fluid of a grid sized without particles
        self._warnOnce('waitingForParticles', "SimplifiedFluidEngine: the group has no particle yet and no referenceDiameter "
                       "sizes the grid; the engine waits, and sizes the grid at the first step that has particles")
        return True

    def _stepModel(self, O, update, mpi, offset):
        if update:
            self._beforeFieldUpdate(O)
        predicate = self._values['region'].predicate
        regionTest = None if predicate is None else _PredicateTest(predicate, offset)
        return self._bridge.step(self._model, update, O.dt, mpi.reducer if mpi else None, regionTest)

    def _armNativeStep(self, iteration, mpi, recorders):
        """Patches the engine if it is not yet (one hosted by a loaded scene's PyRunner), then lets the next steps run natively while nothing
        changes and nothing needs Python: a box region, no region motion, no VTK series, no yade.mpy.
        recorders: the VTKRecorders the engine follows, whose next outputs need Python."""
        if self._bridge.name != 'native':
            return
        native, v = self._native, self._values
        if not native.patched:
            if self._patchRefusal is None:
                self._patchRefusal = native.patchEngine(self._bridge.impl) or None
            if self._patchRefusal:
                self._warnOnce('stepMode', f"SimplifiedFluidEngine: YADE's loop cannot call the native step ({self._patchRefusal}); "
                               "every step goes through Python (stepMode = 'python')")
        if not native.patched or mpi or 'yade.mpy' in sys.modules or v['region'].predicate is not None \
                or v['regionMotion'] is not None or v['vtkPeriod']:
            return
        # Gravity and the periodic cell are read in Python: again at least every GRAVITY_REREAD_STEPS.
        pythonFrom = iteration + GRAVITY_REREAD_STEPS if not self._gravityFree or self._cell is not None else sys.maxsize
        pythonFrom = min(pythonFrom, nextPythonStep(recorders, iteration) or sys.maxsize)
        updateNeedsPython = bool(self._meshIds) or (self._cell is not None and self._cell.deforming)
        native.arm(self._model, self._bridge.impl, self._bodyCount, iteration, v['fieldUpdateInterval'], updateNeedsPython, pythonFrom)

    def _afterNativeStep(self):
        """A native step whose report needs a warning, a count or an error."""
        self._lastIter = self._native.lastIteration
        with self._forcesTakenBackOnError():
            self._report(self._native.lastReport(), wrapper.Omega().dt)

    @contextlib.contextmanager
    def _forcesTakenBackOnError(self):
        """A step that fails after its forces were added takes them back: YADE does not advance the
        iteration of a failed step, so ForceResetter would leave them in the force container, and the
        next step would apply them again."""
        try:
            yield
        except BaseException:
            self._bridge.withdraw(self._model)
            raise

    def _report(self, step, dt):
        if self._mpi and step.fieldUpdated:
            self._checkOwnBlocks()  # a collective: on every rank at every field update
        if not step.attention:
            return  # nothing in the reports to warn of or count
        if step.sourceFellBack:
            self._warnOnce('stateLayout', f"SimplifiedFluidEngine: {self._bridge.impl.stateReadNote}; the state is read through "
                           "getStateValuesFromIds from now on (stateRead = 'function'), with the same forces")
        if step.located.nonFinite:
            self._warnOnce('nonFiniteState', f"{step.located.nonFinite} group particles have a NaN or infinite position or "
                           "velocity; they get no drag and are not binned")
        self._offOwnBlock = max(self._offOwnBlock, step.offOwnBlock)
        if step.fieldUpdated:
            self._checkField(step.field)
        self._checkDrag(step.drag, dt)

    def _checkOwnBlocks(self):
        """The binning assertion under yade.mpy: no sphere left its rank's block of cells between two
        field updates (it then saw its cell as empty). Decided at each field update from one sum over
        the ranks, so that at verbosity 2 every rank raises at the same step and none waits alone in
        a collective."""
        local, self._offOwnBlock = self._offOwnBlock, 0
        total = np.array([float(local)])
        self._mpi.reducer.sum(total)
        v = self._values
        self._assert('offOwnBlock', local, f"rank {self._mpi.rank}: {int(total[0])} spheres ({local} of this rank's) left their "
                     "rank's block of cells between two field updates, and saw their cells as empty; raise ghostBins (now "
                     f"{v['ghostBins']}) or lower fieldUpdateInterval (now {v['fieldUpdateInterval']})", total=int(total[0]))

    def _checkField(self, report):
        if report.clippedCells:
            self._warnOnce('clipped', f"{report.clippedCells} cells had a volume fraction above volumeFractionMax="
                           f"{self._values['volumeFractionMax']} and were clipped (see clippedCells)")
        why = ("have no open cell carrying fluid and cannot conserve mass" if self._values['flowModel'] == 'level' else
               "do not carry the inflow: cells that move with their particles or mesh do not conserve mass between them")
        self._assert('unbalancedLevel', report.unbalancedLevels,
                     f"{report.unbalancedLevels} levels {why} (first: level {report.firstUnbalancedLevel}, relative residual "
                     f"{report.worstRelativeResidual:.3g}){self._blockedCause(report)}")

    def _blockedCause(self, report):
        """What fills the cells of the unbalanced levels of the level model, and the fix for it."""
        if self._values['flowModel'] != 'level' or not report.unbalancedLevels:
            return ''
        causes = []
        if report.meshFilledCells:
            # A closed mesh taken as solid that holds most of the grid can only be a tank around the
            # fluid; any other mesh that fills a level (a plate, a container's lid, a piston) spans its section.
            mesh, m, n = self._model.meshReport(), self._model, report.meshFilledCells
            gridVolume = float(np.prod(np.asarray(m.gridShape()) * np.asarray(m.cellSize())))
            if mesh['measured'] and mesh['closed'] and not mesh['container'] and mesh['volume'] > 0.5 * gridVolume:
                causes.append(f"the sourceMesh fills {n} of their cells (meshFraction 1): it is a closed mesh taken as solid "
                              "that holds most of the region; for a tank around the fluid set meshRole='container'")
            else:
                causes.append(f"the sourceMesh spans the whole section of these levels ({n} of their cells have meshFraction 1), "
                              "so no fluid can pass it: leave a gap between it and the region's sides, or move it with the "
                              f"mixture (at inflowVelocity={self._values['inflowVelocity']:g} m/s)")
        if report.thresholdClosedCells:
            causes.append(f"{report.thresholdClosedCells} of their cells have a volume fraction at or above "
                          f"volumeFractionThreshold={self._values['volumeFractionThreshold']:g} and move with their "
                          "particles: raise volumeFractionThreshold")
        return '; ' + '; '.join(causes) if causes else '; particles and the mesh together fill their cells'

    def _checkMesh(self):
        """The facets the mesh measurement left out, named by body id."""
        report, ids = self._model.meshReport(), self._meshFacetIds
        nonFinite = [ids[t] for t in report['nonFiniteTriangles']]
        degenerate = [ids[t] for t in report['degenerateTriangles']]
        if nonFinite:
            self._warnOnce('nonFiniteFacet', f"sourceMesh: facets {_someIds(nonFinite)} have a NaN or infinite vertex or velocity; "
                           "they are left out of the mesh until they are finite again")
        self._assert('degenerateFacet', len(degenerate), f"sourceMesh: facets {_someIds(degenerate)} have coincident or collinear "
                     "vertices, or are smaller than 1e-8 of the mesh's extent; they are left out of the mesh")

    def _checkDrag(self, report, dt):
        if self._values['dragIntegration'] == 'explicit' and dt > report.minResponseTime:
            self._warnOnce('explicitTimeStep', f"O.dt={dt:g} s exceeds the smallest particle response time tau_p=m/beta="
                           f"{report.minResponseTime:g} s; explicit drag oscillates and diverges above about 2 tau_p. "
                           f"Use dragIntegration='implicit' (stable for any O.dt) or O.dt < {report.minResponseTime:g}")
        if report.nonFinite:
            self._warnOnce('nonFiniteForce', f"{report.nonFinite} drag forces came out NaN or infinite and were set to zero")
        self._assert('zastawnyRange', report.outOfRange, f"Zastawny: {report.outOfRange} particles outside the law's "
                     "validity 0.1 <= Re <= 300 (extended: C_d Re held below, C_d held above)")

    def _writeSeriesStep(self, O):
        prefix = self._values['vtkPrefix']
        if self._pvd is None or self._pvd.path != prefix + '.pvd':
            self._pvd = PvdCollection(prefix + '.pvd')
        path = f"{prefix}{O.iter:08d}.vti"
        self.writeVTK(path)
        self._pvd.add(O.time, path)

    def _followRecorders(self, O):
        """At each new output of a VTKRecorder: the fields of this step, computed from the positions the
        recorder wrote (it runs after NewtonIntegrator, in the step before), beside its files. Returns
        the recorders followed."""
        if not self._values['followRecorder'] or self._mpi:
            return []
        recorders = [e for e in O.engines if isinstance(e, wrapper.VTKRecorder)]
        for recorder in recorders:
            series = self._series.get(recorder.fileName)
            if series is None:
                series = self._series[recorder.fileName] = RecorderSeries(recorder, O.iter, O.time)
            iteration = series.newOutput(recorder)
            if iteration is not None:
                path = series.fieldPath(iteration)
                self.writeVTK(path)
                series.add(recorder, iteration, path)
        return recorders

    def writeVTK(self, path):
        """Writes the current fields to an ImageData file `path` (.vti) with VTK; ParaView reads it."""
        with self._native.reading():
            m = self._grid('writeVTK')
            fields = self._outputFields(m)
            origin, size, shape = tuple(m.gridOrigin()), tuple(m.cellSize()), m.gridShape()
        writeImageData(path, origin, size, shape, fields)

    def _outputFields(self, model=None):
        """volumeFraction, particleVelocity, fluidVelocity, effectiveVolume and meshFraction from one
        expansion of the stored block (each output property expands it anew)."""
        if model is not None:
            return dict(model.outputFields())
        with self._native.reading():
            return dict(self._grid('the fields').outputFields())

    # ---- inspection --------------------------------------------------------------------------
    def _grid(self, what):
        if not self._model.hasGrid:
            raise RuntimeError(f"{what}: the grid is built at the engine's first step; run O.step() first")
        return self._model

    gridShape = _output('gridShape', lambda m: m.gridShape(), doc="Cells per axis (nx, ny, nz). Output.")
    gridOrigin = _output('gridOrigin', lambda m: Vector3(*m.gridOrigin()), doc="Lower corner of the grid [m]. Output.")
    periodicAxes = _output('periodicAxes', lambda m: tuple(m.periodicAxes()),
                           doc="(x, y, z) of bools: the axes along which the grid is periodic, where the region spans the "
                               "periodic cell's length (O.periodic). Output.")
    cellSize = _output('cellSize', lambda m: Vector3(*m.cellSize()), doc="Cell size (hx, hy, hz) [m]. Output.")
    volumeFraction = _output('volumeFraction', lambda m: m.volumeFraction(),
                              doc="Particle volume fraction lambda per cell, clipped, numpy (nx, ny, nz) [-]. Output.")
    particleVelocity = _output('particleVelocity', lambda m: m.particleVelocity(),
                                doc="Volume-weighted mean particle velocity per cell, numpy (nx, ny, nz, 3) [m/s]. Output.")
    fluidVelocity = _output('fluidVelocity', lambda m: m.fluidVelocity(),
                             doc="Fluid velocity per cell [m/s]: along direction, numpy (nx, ny, nz), in the level model; all "
                                 "three components, numpy (nx, ny, nz, 3), in the pressure model. Output.")
    effectiveVolume = _output('effectiveVolume', lambda m: m.effectiveVolume(),
                               doc="Effective volume V_c^eff of each cell, numpy (nx, ny, nz) [m^3]. Output.")
    meshFraction = _output('meshFraction', lambda m: m.meshFraction(),
                            doc="Fraction sigma of each cell the sourceMesh occupies (sweeps, if open), numpy (nx, ny, nz) [-]. Output.")
    meshVelocity = _output('meshVelocity', lambda m: m.meshVelocity(),
                            doc="Mesh velocity W along direction in each cell, numpy (nx, ny, nz) [m/s]. Output.")
    meshReport = property(lambda self: self._model.meshReport(),
                          doc="Of the last mesh update: measured (bool: False until a field update measured the mesh, "
                              "e.g. while the engine waits for particles; the other keys then say nothing), closed (bool, of the mesh itself), container (bool: a closed mesh "
                              "holding the fluid, see meshRole), outsideGrid (bool: the mesh meets no cell), volume [m^3], "
                              "area [m^2], sampledCells. Output.")
    pressureGradient = _output('pressureGradient', lambda m: m.pressureGradient(),
                                doc="dp/dd of each level at the last step with buoyancy='pressureGradient', numpy (levels,) [Pa/m]. Output.")
    solveReport = property(lambda self: self._model.solveReport(),
                           doc="flowModel='pressure': the linear solve of the last field update, {'iterations', 'relativeResidual', "
                               "'converged', 'unknowns' (open cells connected to the outlet), 'isolatedCells' (open cells cut off "
                               "from it, moving with their particles)}; zeros in the level model. Output.")
    clippedCells = property(lambda self: self._model.clippedCells(), doc="Cells clipped to volumeFractionMax at the last field update. Output.")
    unsolvedCells = property(lambda self: self._model.unsolvedCells(),
                             doc="Cells whose fluid velocity no balance gave at the last field update (in a level with no open "
                                 "cell; in the pressure model also cut off from the outlet or holding no fluid): they take the "
                                 "volume-weighted mean velocity of their particles and mesh, 0 with neither. Output.")
    unsolvedLevels = property(lambda self: self._model.unsolvedLevels(),
                              doc="Levels where no cell's fluid velocity came from the balance at the last field update. Output.")
    assertionCounts = property(lambda self: dict(self._assertions), doc="Model assertions counted so far, by kind. Output.")
    groupSize = property(lambda self: self._model.memberCount(), doc="Number of spheres in the group. Output.")
    outsideRegion = property(lambda self: self._model.outsideRegion(),
                             doc="Group spheres that got no drag at the last step because their centre lay outside the region "
                                 "(in a periodic scene, after wrapping into the region's period); 0 when the region spans the "
                                 "periodic cell. Output.")

    @property
    def bridgeInUse(self):
        """'native' or 'python': the path to YADE this engine uses (from its first step on; before it, the one it will use). Output."""
        return self._bridge.name if self._bridge is not None else self._makeBridge().name

    @property
    def stateRead(self):
        """How the native bridge reads positions and velocities: 'layout' (directly in YADE's memory, at
        offsets learned on the group and checked against getStateValuesFromIds) or 'function' (through
        getStateValuesFromIds: before the layout is learned, when the law needs orientations, or after a
        mismatch); 'python' with the Python bridge. Output."""
        bridge = self._bridge
        if bridge is None or bridge.name != 'native':
            return 'python' if bridge is not None else self.bridgeInUse
        return 'function' if self._model.needsOrientation() else bridge.impl.stateRead

    @property
    def stepMode(self):
        """'native': YADE's loop calls the engine's C++ step, and Python runs only when something changed;
        'python': every step runs in Python (bridge='python', or YADE's loop could not be patched; the
        warning says why). Output."""
        return 'native' if self._native.patched and self.bridgeInUse == 'native' else 'python'

    def _forceOf(self, id, which):
        with self._native.reading():
            k = int(np.searchsorted(self._sortedIds, id))
            if k < len(self._sortedIds) and self._sortedIds[k] == id:
                forces = which(self._model)
                if len(forces) == len(self._sortedIds):
                    return Vector3(*forces[k])
        return Vector3(0, 0, 0)

    def fluidForce(self, id):
        """Force [N] the engine added to O.forces for body `id` at the last step: drag, buoyancy and the
        pressure force; zero when it got none. Output."""
        return self._forceOf(id, lambda m: m.forces())

    def dragForce(self, id):
        """Drag [N] on body `id` at the last step, without buoyancy or the pressure force (fluidForce(id)
        holds all three); zero when it got none. Output."""
        return self._forceOf(id, lambda m: m.drags())

    @property
    def ownedCells(self):
        """numpy (nx, ny, nz) of 0/1: 1 where this process's fields are the ones to read. All 1 in a serial run;
        under yade.mpy each cell has exactly one owner, the lowest rank whose block covers it (rank 0 for the
        empty cells no block covers). Output."""
        return self._grid('ownedCells').ownedCells()

    def levelResiduals(self):
        """Relative mass-balance residual of every level at the last field update, numpy (levels,). Under
        yade.mpy it sums over the ranks, so call it on every rank (as a PyRunner does). Output."""
        mpi = mpiContext(self._mpi)
        return self._grid('levelResiduals').levelResiduals(mpi.reducer if mpi else None)

    def profile(self):
        """Level profiles along direction, a dict of numpy arrays (levels,): 'coordinate' [m], the mean
        'volumeFraction' [-], the fluid-weighted 'fluidVelocity' [m/s] and, with buoyancy='pressureGradient'
        only, 'pressureGradient' dp/dd [Pa/m]. No value is NaN: a level with no fluid takes the mean of
        its cells' velocities (see unsolvedCells). Under yade.mpy call it on every rank. Output."""
        mpi = mpiContext(self._mpi)
        return levelProfile(self, mpi.reducer if mpi else None)

    def plotData(self, prefix=''):
        """Scalars for yade.plot, e.g. plot.addData(t=O.time, **fluid.plotData()): meanFluidVelocity [m/s],
        pressureDrop [Pa] (the pressure less hydrostatic, across the region; only with
        buoyancy='pressureGradient'), maxLevelResidual [-], groupSize, clippedCells, unsolvedCells and
        unsolvedLevels. No value is NaN. prefix goes before each key (for two engines in one plot).
        Under yade.mpy call it on every rank. Output."""
        O = wrapper.Omega()
        gravity = next((tuple(e.gravity) for e in O.engines if isinstance(e, wrapper.NewtonIntegrator)), (0.0, 0.0, 0.0))
        mpi = mpiContext(self._mpi)
        return plotScalars(self, gravity, mpi.reducer if mpi else None, prefix)

    def __repr__(self):
        try:
            label = f" label={self.label!r}" if self.label else ''
            return f"<SimplifiedFluidEngine{label} dragLaw={self._values['dragLaw']!r} region={self._values['region']!r}>"
        except (AttributeError, TypeError, RuntimeError):  # a constructor that raised before YADE's part existed
            return '<SimplifiedFluidEngine (not constructed)>'

    __str__ = __repr__  # print(engine) as repr(engine), not YADE's "<PyRunner instance at 0x...>"



for _attribute in ATTRIBUTES:
    setattr(SimplifiedFluidEngine, _attribute.name, _attributeProperty(_attribute))
del _attribute
# Each read-only attribute's own doc is its row of the outputs table (the methods keep their docstrings).
for _output_row in OUTPUTS:
    if _output_row.kind == 'attribute':
        SimplifiedFluidEngine.__dict__[_output_row.name].__doc__ = _output_row.describe()
del _output_row
