"""Loaded scenes: YADE saves a SimplifiedFluidEngine as a plain PyRunner whose command carries its
token and settings (persistence.py). Once this package is imported, an engine rebuilt from that
PyRunner takes its place in O.engines before any step, with its label:

- after each of YADE's calls that replace the scene: O.load, O.loadTmp, O.reload, and
  O.stringToScene, by which yade.mpy hands the scene to every worker;
- at import, for a scene loaded before (``yade saved.xml``, then ``import simplifiedfluid``).

O.engines[k], the label, yade.utils.typedEngine('SimplifiedFluidEngine') and isinstance then give
the engine, so that "load, change a setting, go on" works. When the package is first imported by
the saved PyRunner's own command, inside a step, nothing is swapped (YADE would apply an O.engines
change made during a step only at the next step, over what the script sets in between): that
command rebuilds the engine and hosts it in the PyRunner (runSavedEngine).

This module also knows every engine made in this process and its Stepper (register, stepperOf),
for what a change of the scene must reach (sceneChanged, enginesChanged) and for the checks between
engines. An assignment to O.engines (or to an engine's dead flag) that puts an engine where its
forces reach no NewtonIntegrator, lists it twice or puts it in a ParallelEngine is refused at that
line (placement.py), whenever it is made: the native steps do not read O.engines.
"""
import builtins
import sys
import weakref
from typing import TYPE_CHECKING, Optional

from yade import wrapper

from .errors import SimplifiedFluidError
from .placement import misplacedEngine
from .persistence import UNSAVED, commandToken, savedSettings
from .settings import NAMES

if TYPE_CHECKING:
    from .stepper import Stepper

__all__ = ['hostLoadedEngines', 'followSceneChanges', 'register', 'engineOf', 'stepperOf', 'sceneChanged', 'runSavedEngine',
           'rebuiltEngine', 'makingHosted', 'rebuilding', 'enginesChanged']

# Every engine made in this process, with its Stepper.
_STEPPERS: 'weakref.WeakKeyDictionary[wrapper.PyRunner, Stepper]' = weakref.WeakKeyDictionary()
# Engines rebuilt for a reloaded scene's PyRunner, by the token in that PyRunner's command: engineOf
# finds them from O.engines. Weak: the stepper that patched the PyRunner keeps its engine alive.
_HOSTED: 'weakref.WeakValueDictionary[str, wrapper.PyRunner]' = weakref.WeakValueDictionary()
# True while an engine is made to be hosted by a loaded scene's PyRunner inside a step: that
# PyRunner, not the engine's own object, is the one to patch.
_makingHosted = False
# True while an engine is rebuilt from a loaded scene's PyRunner: its settings held in the scene it
# was saved with, so they are not tried against the scene again (scenecheck.py).
_rebuilding = False


def register(engine: wrapper.PyRunner, stepper: 'Stepper') -> None:
    _STEPPERS[engine] = stepper


def makingHosted():
    """Whether the engine being made will be hosted by a loaded scene's PyRunner (not patched itself)."""
    return _makingHosted


def rebuilding() -> bool:
    """Whether the engine being made is rebuilt from a loaded scene (rebuiltEngine)."""
    return _rebuilding


def engineOf(entry: object) -> Optional[wrapper.PyRunner]:
    """The SimplifiedFluidEngine behind an entry of O.engines: the entry itself, or, for the PyRunner
    of a reloaded scene, the engine rebuilt from it at its first step; None for any other engine."""
    if entry in _STEPPERS:
        return entry
    if isinstance(entry, wrapper.PyRunner):
        token = commandToken(entry.command)
        engine = _HOSTED.get(token) if token is not None else None
        if engine is not None:
            host = _STEPPERS[engine].host
            if host is not None and host.command == entry.command:
                return engine
    return None


def stepperOf(entry: object) -> 'Optional[Stepper]':
    """The Stepper of the engine behind an entry of O.engines (engineOf); None for any other engine."""
    engine = engineOf(entry)
    return _STEPPERS[engine] if engine is not None else None


def sceneChanged() -> None:
    """A change of the scene a native step cannot see (the periodic cell): every engine's next step
    runs in Python and reads the scene again."""
    for stepper in list(_STEPPERS.values()):
        stepper.scene.cellChanged = True
        stepper.native.invalidate('periodicCell')


def enginesChanged() -> None:
    """O.engines was set: every engine's next step runs in Python, which checks its place and reads
    gravity again."""
    for stepper in list(_STEPPERS.values()):
        stepper.scene.enginesChanged = True
        stepper.native.invalidate('engines')


def _checkedEngines(prop):
    def set(self, engines):
        engines = list(engines)
        problem = misplacedEngine(engines, stepperOf)
        if problem is not None:
            raise SimplifiedFluidError(problem)
        prop.fset(self, engines)
        enginesChanged()
    set.__wrapped__, set.checksPlacement = prop.fset, True
    return property(prop.fget, set, prop.fdel, prop.__doc__)


def _checkedDead(prop):
    """Engine.dead: an integrator or a ForceResetter switched on or off moves what the engines'
    forces reach as much as a new O.engines does, so it is checked the same way, and undone when
    refused."""
    def set(self, value):
        before = prop.fget(self)
        prop.fset(self, value)
        if bool(value) == bool(before) or stepperOf(self) is not None:
            return  # the fluid engine's own flag: its next step finds the gap in its iterations
        problem = misplacedEngine(wrapper.Omega().engines, stepperOf)
        if problem is not None:
            prop.fset(self, before)
            raise SimplifiedFluidError(f"{type(self).__name__}.dead = {value!r} is refused: {problem}")
        enginesChanged()
    set.__wrapped__, set.checksPlacement = prop.fset, True
    return property(prop.fget, set, prop.fdel, prop.__doc__)


def _assignEngines(O, engines):
    """O.engines = engines, unchecked: an entry of a loaded scene takes its PyRunner's place, so the
    positions are those the scene was saved with, and its first step checks them."""
    fset = type(O).__dict__['engines'].fset
    getattr(fset, '__wrapped__', fset)(O, engines)
    enginesChanged()


def _engineClass():
    from .engine import SimplifiedFluidEngine  # engine.py builds on this module
    return SimplifiedFluidEngine


def runSavedEngine(token):
    """The PyRunner command, where the engine is not patched: find this engine in O.engines by its
    token and run its full step."""
    O = wrapper.Omega()
    engines = O.engines
    token = str(token)
    for engine in engines:
        stepper = _STEPPERS[engine] if engine in _STEPPERS else None
        if stepper is not None and stepper.token == token:
            # PeriodicEngine skips a step when O.iter did not grow since its last run (a new scene,
            # O.load of an earlier state); this engine must run at every step.
            wrapper.PyRunner.__setattr__(engine, 'iterLast', -1)
            stepper.stepFromCommand()
            return
    _rebuildReloaded(O, engines, token)


def rebuiltEngine(runner, iteration, hosted=False):
    """The engine a loaded scene's PyRunner stands for (YADE saves the engine as that PyRunner and
    its command), with its settings, label and token; None for any other PyRunner. What could not
    be saved (a predicate, a callable) must be set again before the engine's first step."""
    global _makingHosted, _rebuilding
    token = commandToken(runner.command)
    settings = savedSettings(runner.command, token) if token is not None else None
    if settings is None:
        return None
    unsaved = settings.pop(UNSAVED, ())
    _makingHosted, _rebuilding = hosted, True
    try:
        engine = _engineClass()(**settings, label=runner.label, dead=runner.dead)
    finally:
        _makingHosted, _rebuilding = False, False
    stepper = _STEPPERS[engine]
    stepper.token, stepper.settings.unsaved = token, tuple(unsaved)
    # Set on the PyRunner before the engine stood in its place (a load where nothing hosted it): the
    # user's change, taken now. It went into the Python wrapper it was set on, mostly the one YADE
    # maps the label to (each read of O.engines makes a wrapper of its own).
    labelled = getattr(builtins, runner.label, None) if runner.label else None
    wrappers = [w for w in (labelled, runner) if isinstance(w, wrapper.PyRunner) and w.command == runner.command]
    setOnRunner = {name: value for w in wrappers for name, value in getattr(w, '__dict__', {}).items() if name in NAMES}
    if setOnRunner:
        engine.set(**setOnRunner)
    stepper.saveCommand()
    stepper.reporter.warnIfBetweenUpdates(iteration, "the scene was loaded (O.load, or yade.mpy's copy to a worker)")
    return engine


def _hostIn(engine, runner):
    """Hosts the engine in a reloaded scene's PyRunner (Stepper.hostIn); its label names the engine."""
    stepper = _STEPPERS[engine]
    if not stepper.hostIn(runner):
        return False
    _HOSTED[stepper.token] = engine
    if runner.label:
        setattr(builtins, runner.label, engine)  # the label names the engine, as YADE maps labels
    return True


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
        if not _hostIn(engine, runner):
            engines[k] = engine
            _assignEngines(O, engines)
        _STEPPERS[engine].stepFromCommand()
        return
    raise SimplifiedFluidError('SimplifiedFluidEngine: the engine that owns this command is no longer in O.engines; '
                               'create a new SimplifiedFluidEngine')

# Changes of the periodic cell made from Python. A native step cannot read the cell, so these send
# every engine's next step through Python, which reads it again (a cell that deforms by its velGrad
# is read at every field update; periodic.py).
_CELL_SETTERS = tuple((wrapper.Cell, name) for name in ('hSize', 'velGrad', 'nextVelGrad', 'refSize', 'trsf')) + ((wrapper.Omega, 'periodic'),)
_CELL_METHODS = ((wrapper.Cell, 'setBox'),)

_SCENE_REPLACING = ('load', 'loadTmp', 'reload', 'stringToScene')


def _insideEngineCommand():
    """Whether a saved engine's PyRunner command is running (the only way this package is imported
    inside a step): its frame is YADE's compiled command string, calling _runEngine. YADE's own
    O.subStep cannot tell, since a step that raised leaves it set, and a saved scene keeps it."""
    frame = sys._getframe(1)
    while frame is not None:
        if frame.f_code.co_filename == '<string>' and '_runEngine' in frame.f_code.co_names:
            return True
        frame = frame.f_back
    return False


def hostLoadedEngines(O: Optional[wrapper.Omega] = None) -> int:
    """Puts an engine in place of every saved engine's PyRunner in the current O.engines, and maps
    each label to its engine; returns how many. Called between steps (by the scene-replacing calls,
    and at import); nothing is done inside a saved engine's own command."""
    O = O if O is not None else wrapper.Omega()
    if _insideEngineCommand():
        return 0
    engines = O.engines
    rebuilt = []
    for k, entry in enumerate(engines):
        if type(entry) is wrapper.PyRunner:
            engine = rebuiltEngine(entry, O.iter)
            if engine is not None:
                engines[k] = engine
                rebuilt.append(engine)
    if rebuilt:
        _assignEngines(O, engines)
        for engine in rebuilt:
            if engine.label:
                setattr(builtins, engine.label, engine)  # as YADE maps the labels of a loaded scene
    return len(rebuilt)


def _followedBy(method):
    def replaceScene(self, *args, **kw):
        result = method(self, *args, **kw)
        hostLoadedEngines(self)
        return result
    replaceScene.__name__, replaceScene.__doc__, replaceScene.__wrapped__ = method.__name__, method.__doc__, method
    replaceScene.hostsEngines = True
    return replaceScene


def _noticed(prop):
    def set(self, value):
        prop.fset(self, value)
        sceneChanged()
    noticing = property(prop.fget, set, prop.fdel, prop.__doc__)
    return noticing


def _noticedCall(method):
    def call(self, *args, **kw):
        result = method(self, *args, **kw)
        sceneChanged()
        return result
    call.__name__, call.__doc__, call.__wrapped__, call.noticesCell = method.__name__, method.__doc__, method, True
    return call


def followSceneChanges() -> None:
    """Makes each of YADE's scene-replacing calls host the loaded engines, each change of the
    periodic cell reach the engines, and each assignment to O.engines check the engines' places
    (once per process)."""
    for cls, name, checked in ((wrapper.Omega, 'engines', _checkedEngines), (wrapper.Engine, 'dead', _checkedDead)):
        prop = cls.__dict__[name]
        if not getattr(prop.fset, 'checksPlacement', False):
            setattr(cls, name, checked(prop))
    for name in _SCENE_REPLACING:
        method = getattr(wrapper.Omega, name)
        if not getattr(method, 'hostsEngines', False):
            setattr(wrapper.Omega, name, _followedBy(method))
    for cls, name in _CELL_SETTERS:
        prop = cls.__dict__[name]
        if not getattr(prop.fset, 'noticesCell', False):
            noticing = _noticed(prop)
            noticing.fset.noticesCell = True
            setattr(cls, name, noticing)
    for cls, name in _CELL_METHODS:
        method = cls.__dict__[name]
        if not getattr(method, 'noticesCell', False):
            setattr(cls, name, _noticedCall(method))

