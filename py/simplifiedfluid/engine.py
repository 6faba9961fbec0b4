"""SimplifiedFluidEngine: the YADE engine that applies drag from the simplified fluid model.

The engine is a PyRunner to YADE, and a facade over the parts that do its work: its Settings
(settings.py: checked when set, taken whole at the next step), its Stepper (stepper.py: the full
step in Python and the native step in C++ it arms; scene.py reads the scene, gridsetup.py sizes the
grid, reporting.py warns and counts), its hosting in a loaded scene (hosting.py) and its output
(output/). When it is made it patches its own C++ object so that YADE's loop calls the native step
in place of the command; an error of a step then reaches the user as the engine's own
"SimplifiedFluidError: ..." or "ValueError: ...". Without YADE's exported symbols (or when the patch
is refused) every step runs the command (stepMode 'python').
"""
import warnings
from typing import Any, Callable, Dict

import numpy as np

from yade import wrapper
from yade.minieigenHP import Vector3

from . import _simplifiedfluid, hosting
from .attributes import ATTRIBUTES
from .distributed import mpiContext
from .documentation import engineHelp
from .errors import SimplifiedFluidError, SimplifiedFluidWarning
from .hosting import engineOf, runSavedEngine
from .output.monitoring import levelProfile, plotScalars
from .output.vtk import writeImageData
from .outputs import OUTPUTS
from .scenecheck import checkAgainstScene
from .settings import ATTRIBUTE, NAMES, RUNNER_KNOBS, YADE_KEYWORDS, YADE_SETTABLE, Settings, checkKeywords, checkLabel, unknownName
from .stepper import Stepper

__all__ = ['SimplifiedFluidEngine', 'SimplifiedFluidError', 'SimplifiedFluidWarning', 'engineOf']

# The call in every saved engine's command (persistence.py): scenes saved by any version name it.
_runEngine = runSavedEngine


def _attributeProperty(name):
    """Set from any thread: a change of one attribute (SimplifiedFluidEngine.set)."""
    def get(self):
        return self._settings.current(name)

    def set(self, value):
        self._change({name: value}, stacklevel=4)  # the warnings point at the user's assignment
    return property(get, set)


# The outputs read from the model while no native step runs (from any thread); their docs are the
# rows of the outputs table (outputs.py).
_MODEL_OUTPUTS = {
    'gridShape': lambda m: m.gridShape(),
    'gridOrigin': lambda m: Vector3(*m.gridOrigin()),
    'periodicAxes': lambda m: tuple(m.periodicAxes()),
    'cellSize': lambda m: Vector3(*m.cellSize()),
    'volumeFraction': lambda m: m.volumeFraction(),
    'particleVelocity': lambda m: m.particleVelocity(),
    'fluidVelocity': lambda m: m.fluidVelocity(),
    'effectiveVolume': lambda m: m.effectiveVolume(),
    'meshFraction': lambda m: m.meshFraction(),
    'meshVelocity': lambda m: m.meshVelocity(),
    'pressureGradient': lambda m: m.pressureGradient(),
    'ownedCells': lambda m: m.ownedCells(),
}
# The outputs that need no grid: the reports of the last step.
_REPORTS = {
    'meshReport': lambda m: m.meshReport(),
    'solveReport': lambda m: m.solveReport(),
    'clippedCells': lambda m: m.clippedCells(),
    'unsolvedCells': lambda m: m.unsolvedCells(),
    'unsolvedLevels': lambda m: m.unsolvedLevels(),
    'groupSize': lambda m: m.memberCount(),
    'outsideRegion': lambda m: m.outsideRegion(),
}


def _modelOutput(name, read):
    def get(self):
        with self._stepper.native.reading():
            return read(self._grid(name))
    return property(get)


def _report(read):
    return property(lambda self: read(self._stepper.model))


class SimplifiedFluidEngine(wrapper.PyRunner):
    __doc__ = engineHelp()

    def __init__(self, **kw: Any) -> None:
        checkKeywords(kw)
        wrapper.PyRunner.__init__(self, **{k: kw.pop(k) for k in YADE_KEYWORDS if k in kw})
        runner = wrapper.PyRunner.__setattr__
        runner(self, 'iterPeriod', 1)
        runner(self, 'initRun', True)
        # The command imports what it runs, so YADE need not copy the caller's locals into __main__
        # before each run (PyRunner('pass') measured 22 against 30 us a step at N = 1e3).
        runner(self, 'updateGlobals', False)
        self._settings = Settings()
        self._stepper = Stepper(self, self._settings, hosting.stepperOf)
        hosting.register(self, self._stepper)
        self._stepper.saveCommand()
        self.set(**kw)
        self._stepper.applyPending()
        # Patched now, so that every step, the first included, enters through the native action and its
        # errors read as the engine's own.
        if not hosting.makingHosted():
            self._stepper.patch()

    def set(self, **changes: Any) -> None:
        """Sets several attributes in one change, in any order, e.g. engine.set(dragLaw='constCd', Cd=0.5).
        Every value and their combination are checked now, and nothing is set if one is refused
        (ValueError naming the keyword). A new dragLaw or flowModel clears what only the old one
        reads and the change does not set, and warns of it. The change takes effect whole at the
        start of the next step; it may be made from any thread, also during O.run()."""
        try:
            self._change(changes, stacklevel=3)
        except (ValueError, AttributeError) as refusal:  # the user's call is the place to show, not the checks inside
            raise refusal.with_traceback(None) from None

    def _change(self, changes: dict, stacklevel: int) -> None:
        againstScene = None if hosting.rebuilding() else lambda values, names: checkAgainstScene(self._stepper, values, names)
        values, cleared, changed = self._settings.change(changes, againstScene)
        if not changed:
            return
        self._stepper.saveCommand()
        self._stepper.native.invalidate()
        if cleared and values['verbosity'] >= 1:
            selector = 'dragLaw' if 'dragLaw' in changes else 'flowModel'
            warnings.warn(f"{selector}={values[selector]!r} does not read {', '.join(f'{n}={v!r}' for n, v in cleared.items())}; "
                          f"cleared to the default", SimplifiedFluidWarning, stacklevel=stacklevel)

    def __setattr__(self, name: str, value: Any) -> None:
        if name.startswith('_'):
            wrapper.PyRunner.__setattr__(self, name, value)
            return
        if name in ATTRIBUTE or name in YADE_SETTABLE:
            if name == 'label':
                checkLabel(value)
            try:
                wrapper.PyRunner.__setattr__(self, name, value)
            except (ValueError, AttributeError) as refusal:
                raise refusal.with_traceback(None) from None
            return
        raise AttributeError(unknownName(name))

    def updateAttrs(self, attributes: dict) -> None:
        """YADE's updateAttrs: this engine's attributes in one change (set), YADE's own as YADE sets them."""
        ours = {k: v for k, v in attributes.items() if k in ATTRIBUTE}
        for name, value in attributes.items():
            if name not in ours:
                setattr(self, name, value)
        if ours:
            self.set(**ours)

    def dict(self) -> dict:
        """YADE's dict(): YADE's own attributes, without the PyRunner's knobs, and this engine's."""
        mine = {k: v for k, v in wrapper.PyRunner.dict(self).items() if k not in RUNNER_KNOBS}
        mine.update(self._settings.currentValues())
        return mine

    def __getattr__(self, name: str) -> Any:  # only for names that are not found
        raise AttributeError(unknownName(name) if not name.startswith('_') else
                             f"'SimplifiedFluidEngine' object has no attribute {name!r}")

    def checkScene(self) -> None:
        """Makes at once the checks of the engine's first step that the current scene allows: the
        settings, the group, the source mesh and, when the group has particles (or referenceDiameter
        is set), the grid's size. Raises ValueError or SimplifiedFluidError saying what to change.
        Nothing is stepped and no force is added; the first step reads the scene again."""
        self._stepper.checkScene()

    # ---- outputs -----------------------------------------------------------------------------
    def _grid(self, what):
        model = self._stepper.model
        if not model.hasGrid:
            raise RuntimeError(f"{what}: the grid is built at the engine's first step; run O.step() first")
        return model

    def fields(self) -> Dict[str, np.ndarray]:
        """volumeFraction, particleVelocity, fluidVelocity, effectiveVolume and meshFraction, numpy arrays
        of every cell, from one read of the model. Output."""
        with self._stepper.native.reading():
            return dict(self._grid('the fields').outputFields())

    def writeVTK(self, path: str) -> None:
        """Writes the current fields to an ImageData file `path` (.vti) with VTK; ParaView reads it."""
        with self._stepper.native.reading():
            m = self._grid('writeVTK')
            fields = dict(m.outputFields())
            origin, size, shape = tuple(m.gridOrigin()), tuple(m.cellSize()), m.gridShape()
        writeImageData(path, origin, size, shape, fields)

    assertionCounts = property(lambda self: dict(self._stepper.reporter.assertions))
    groupIds = property(lambda self: self._stepper.scene.sortedIds.copy())

    fieldsInUse = property(lambda self: _simplifiedfluid.fieldsInUse(self._settings.currentValues()))

    @property
    def stepReasons(self) -> Dict[str, int]:
        return dict(self._stepper.native.stepCounts())

    @property
    def bridgeInUse(self) -> str:
        bridge = self._stepper.bridge
        return bridge.name if bridge is not None else self._stepper.makeBridge().name

    @property
    def stateRead(self) -> str:
        bridge = self._stepper.bridge
        if bridge is None:  # before the first step: the layout is learned on the group
            return 'function' if self.bridgeInUse == 'native' else 'python'
        if bridge.name != 'native':
            return 'python'
        return 'function' if self._stepper.model.needsOrientation() else bridge.impl.stateRead

    @property
    def gravityRead(self) -> str:
        return self._stepper.gravityRead()

    @property
    def meshRead(self) -> str:
        return self._stepper.meshRead()

    @property
    def stepMode(self) -> str:
        return 'native' if self._stepper.native.patched and self.bridgeInUse == 'native' else 'python'

    def _forceOf(self, id: int, which: Callable[[Any], Any]) -> Vector3:
        s = self._stepper
        with s.native.reading():
            ids = s.scene.sortedIds
            k = int(np.searchsorted(ids, id))
            if k < len(ids) and ids[k] == id:
                forces = which(s.model)
                if len(forces) == len(ids):
                    return Vector3(*forces[k])
        return Vector3(0, 0, 0)

    def fluidForce(self, id: int) -> Vector3:
        """Force [N] the engine added to O.forces for body `id` at the last step: drag, buoyancy and the
        pressure force; zero when it got none. Output."""
        return self._forceOf(id, lambda m: m.forces())

    def dragForce(self, id: int) -> Vector3:
        """Drag [N] on body `id` at the last step, without buoyancy or the pressure force (fluidForce(id)
        holds all three); zero when it got none. Output."""
        return self._forceOf(id, lambda m: m.drags())

    def _reducer(self):
        mpi = mpiContext(self._stepper.mpi)
        return mpi.reducer if mpi else None

    def levelResiduals(self) -> np.ndarray:
        """Relative mass-balance residual of every level at the last field update, numpy (levels,). Under
        yade.mpy it sums over the ranks, so call it on every rank (as a PyRunner does). Output."""
        return self._grid('levelResiduals').levelResiduals(self._reducer())

    def profile(self) -> Dict[str, np.ndarray]:
        """Level profiles along direction, a dict of numpy arrays (levels,): 'coordinate' [m], the mean
        'volumeFraction' [-], the fluid-weighted 'fluidVelocity' [m/s] and, with buoyancy='pressureGradient'
        only, 'pressureGradient' dp/dd [Pa/m]. No value is NaN: a level with no fluid takes the mean of
        its cells' velocities (see unsolvedCells). Under yade.mpy call it on every rank. Output."""
        return levelProfile(self, self._reducer())

    def plotData(self, prefix: str = '') -> Dict[str, float]:
        """Scalars for yade.plot, e.g. plot.addData(t=O.time, **fluid.plotData()): meanFluidVelocity [m/s],
        pressureDrop [Pa] (the pressure less hydrostatic, across the region; only with
        buoyancy='pressureGradient'), maxLevelResidual [-], groupSize, clippedCells, unsolvedCells,
        unsolvedLevels and outsideRegion. No value is NaN. prefix goes before each key (for two engines in one plot).
        Under yade.mpy call it on every rank. Output."""
        O = wrapper.Omega()
        gravity = next((tuple(e.gravity) for e in O.engines if isinstance(e, wrapper.NewtonIntegrator)), (0.0, 0.0, 0.0))
        return plotScalars(self, gravity, self._reducer(), prefix)

    def __repr__(self) -> str:
        try:
            label = f" label={self.label!r}" if self.label else ''
            values = self._settings.values
            return f"<SimplifiedFluidEngine{label} dragLaw={values['dragLaw']!r} region={values['region']!r}>"
        except (AttributeError, TypeError, RuntimeError):  # a constructor that raised before YADE's part existed
            return '<SimplifiedFluidEngine (not constructed)>'

    __str__ = __repr__  # print(engine) as repr(engine), not YADE's "<PyRunner instance at 0x...>"


for _name in NAMES:
    setattr(SimplifiedFluidEngine, _name, _attributeProperty(_name))
for _name, _read in _MODEL_OUTPUTS.items():
    setattr(SimplifiedFluidEngine, _name, _modelOutput(_name, _read))
for _name, _read in _REPORTS.items():
    setattr(SimplifiedFluidEngine, _name, _report(_read))
# Each attribute's doc is its row of the attribute table, each read-only output's its row of the outputs table.
for _attribute in ATTRIBUTES:
    SimplifiedFluidEngine.__dict__[_attribute.name].__doc__ = _attribute.doc
for _row in OUTPUTS:
    if _row.kind == 'attribute':
        SimplifiedFluidEngine.__dict__[_row.name].__doc__ = _row.describe()
del _name, _read, _attribute, _row
