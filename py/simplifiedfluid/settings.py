"""The engine's settings as its step reads them, and the changes set since: a change is checked
alone and against the others when it is set (attributes.py, combinations.py), from any thread, and
taken whole at the start of the next step (Settings.takePending)."""
import threading

from .attributes import ATTRIBUTES, LEVEL_OF, LEVELS, isPythonName
from .combinations import closestName, resolveChange
from .outputs import OUTPUTS

__all__ = ['Settings', 'NAMES', 'ATTRIBUTE', 'DEFAULTS', 'YADE_KEYWORDS', 'YADE_SETTABLE', 'RUNNER_KNOBS', 'unknownName',
           'checkLabel', 'checkKeywords']

NAMES = tuple(a.name for a in ATTRIBUTES)
ATTRIBUTE = {a.name: a for a in ATTRIBUTES}
DEFAULTS = {a.name: a.default for a in ATTRIBUTES}
YADE_KEYWORDS = ('label', 'dead')
# What YADE's Engine offers that a user may set on this engine besides its attributes.
YADE_SETTABLE = YADE_KEYWORDS + ('execTime', 'execCount', 'ompThreads', 'timingDeltas')
# PyRunner's own knobs: the engine runs at every step with a command of its own, so they would do nothing.
RUNNER_KNOBS = ('command', 'iterPeriod', 'virtPeriod', 'realPeriod', 'nDo', 'nDone', 'initRun', 'iterLast', 'virtLast',
                'realLast', 'updateGlobals', 'ignoreErrors')
# No level stale: what Settings.takePending returns when nothing was set.
FRESH = len(LEVELS)


_OUTPUT_KIND = {o.name: o.kind for o in OUTPUTS}


def unknownName(name):
    """The error text for a name that is neither an attribute nor YADE's own (set, or read and missing)."""
    if _OUTPUT_KIND.get(name) == 'attribute':
        return f"{name}: an output, which the engine writes: it can be read (engine.{name}), not set"
    if _OUTPUT_KIND.get(name) == 'method':
        return f"{name}: a method of the engine, to call (engine.{name}(...)), not to set"
    if name in RUNNER_KNOBS:
        return (f"{name}: a PyRunner's {name} does not apply to SimplifiedFluidEngine, which runs at every step with a "
                "command of its own; the field is rebuilt every fieldUpdateInterval steps")
    return f"SimplifiedFluidEngine has no attribute {name!r}{closestName(name, NAMES + YADE_SETTABLE)}"


def checkLabel(label):
    """YADE maps every engine label to a Python name, so a label must be one."""
    if label and not isPythonName(label):
        raise ValueError(f"label: {label!r} is not a Python name (letters, digits and _, not starting with a digit, not a "
                         "Python keyword); YADE maps every engine label to a name")


def checkKeywords(keywords):
    """The constructor's keywords: the attributes and YADE's label and dead."""
    unknown = [k for k in keywords if k not in NAMES + YADE_KEYWORDS]
    if unknown and unknown[0] in RUNNER_KNOBS:
        raise TypeError(unknownName(unknown[0]))
    if unknown:
        raise TypeError(f"SimplifiedFluidEngine: unknown attribute {unknown[0]!r}{closestName(unknown[0], NAMES + YADE_KEYWORDS)}; "
                        f"valid: {', '.join(NAMES + YADE_KEYWORDS)}")
    checkLabel(keywords.get('label', ''))


def _same(value, current):
    """Whether a checked value is the current one: equal plain values (numbers, words, tuples, None);
    anything else (a region, a callable) only as the same object."""
    if type(value) is not type(current):
        return False
    if isinstance(value, (bool, int, float, str, tuple, type(None))):
        try:
            return bool(value == current)
        except (TypeError, ValueError):
            return False
    return value is current


class Settings:
    """values: what the step reads (from the step's thread only). A change waits, checked, until
    takePending; given keeps each value as the user gave it, for the saved command."""

    def __init__(self):
        self.values = dict(DEFAULTS)
        self._lock = threading.Lock()  # guards the pending changes and the given values against the stepping thread
        self._pending = {}  # name -> checked value, set since the last step
        self._given = {}
        # Settings a loaded scene could not keep, to be set again before the first step.
        self.unsaved = ()

    def current(self, name):
        """The value the next step will read."""
        with self._lock:
            return self._pending[name] if name in self._pending else self.values[name]

    def currentValues(self):
        with self._lock:
            return {**self.values, **self._pending}

    def given(self):
        """The values as the user gave them (name -> value), for the saved command."""
        with self._lock:
            return dict(self._given)

    def change(self, changes, againstScene=None):
        """Checks `changes` (name -> value) alone and together, then with againstScene(values, names)
        if given, and records them; nothing is recorded if one is refused (ValueError, AttributeError,
        or what againstScene raises). A value equal to the one the next step reads already is no
        change. Returns (values, cleared, changed): the values the next step will read, what a new
        dragLaw or flowModel cleared to its default, and whether anything changed."""
        for name in changes:
            if name not in ATTRIBUTE:
                raise AttributeError(unknownName(name))
        checked = {name: ATTRIBUTE[name].check(name, value) for name, value in changes.items()}
        with self._lock:
            current = {**self.values, **self._pending}
            checked = {name: value for name, value in checked.items() if not _same(value, current[name])}
            if not checked:  # every value is the one the next step reads already: nothing to redo
                return current, {}, False
            values, cleared = resolveChange(current, checked, DEFAULTS)
        if againstScene is not None:
            againstScene(values, set(checked))  # outside the lock: it reads the scene, and the step takes the lock
        with self._lock:
            self._pending.update(checked)
            self._given.update(changes)
            for name in cleared:
                self._pending[name] = DEFAULTS[name]
                self._given.pop(name, None)
            self.unsaved = tuple(n for n in self.unsaved if n not in changes)
        return values, cleared, True

    @classmethod
    def holding(cls, values):
        """Settings whose values are `values` (a trial of a change, SceneCheck)."""
        settings = cls()
        settings.values.update(values)
        return settings

    def takePending(self):
        """Takes the changes set since the last call into values (on the step's thread); returns the
        first level they make stale (attributes.LEVELS), FRESH for none."""
        with self._lock:
            pending, self._pending = self._pending, {}
        self.values.update(pending)
        return min((LEVEL_OF[name] for name in pending), default=FRESH)
