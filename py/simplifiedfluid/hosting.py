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
command rebuilds the engine and hosts it in the PyRunner (engine.py).
"""
import builtins
import sys

from yade import wrapper

from .engine import rebuiltEngine, sceneChanged

__all__ = ['hostLoadedEngines', 'followSceneChanges']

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


def hostLoadedEngines(O=None):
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
        O.engines = engines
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


def followSceneChanges():
    """Makes each of YADE's scene-replacing calls host the loaded engines, and each change of the
    periodic cell reach the engines (once per process)."""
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

