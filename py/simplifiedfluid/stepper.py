"""The engine's full step, in Python, and the arming of the native step that follows it.

YADE's loop calls the native step (pkg/python/host/NativeStep.hpp); it steps in C++ while nothing has
changed and calls Stepper.step, the full step, when something has: new settings, another body
count, a gap in the iterations, a field update that needs the scene (a deforming cell, a source
mesh whose facets changed or that the native steps cannot read), a change of gravity or of
O.engines' integrators (which the native steps read through YADE's memory when they can), or an
iteration from which Python must read the scene again (the periodic cell, gravity where it cannot
be read natively, a VTKRecorder's output). The full step takes the settings set since the last
one, redoes what is stale, steps the model on the bridge, reports, and arms the native step again.
What is stale is one ordered level (attributes.LEVELS): settings < group < grid < field."""
import contextlib
import sys
import weakref

from yade import wrapper

from ._simplifiedfluid import FluidModel, NativeStepper, followsLast
from ._simplifiedfluid import fieldDue as fieldDueAt
from .attributes import DIRECTIONS, LEVELS, configureModel
from .bridges import NativeBridge, PythonBridge, nativeMissingSymbols
from .distributed import mpiContext
from .errors import SimplifiedFluidError
from .gridsetup import buildGrid
from .output.recorders import nextPythonStep
from .output.writer import FieldWriter
from .persistence import engineCommand, newToken
from .reporting import Reporter
from .scene import PredicateTest, Scene
from .settings import FRESH

__all__ = ['Stepper', 'GRAVITY_REREAD_STEPS']

SETTINGS, GROUP, GRID, FIELD = range(len(LEVELS))
# A full step reads the periodic cell again at least this often, and gravity too while something
# reads it (buoyancy, implicit drag) and the native steps cannot (gravityRead 'python').
GRAVITY_REREAD_STEPS = 100


class Stepper:
    """The state of one engine's steps: its model, bridge, native stepper, scene and reports.
    engine: the SimplifiedFluidEngine (held weakly: the engine holds its stepper); settings: its
    Settings. token names the engine in its saved command (persistence.py); host is the loaded
    scene's PyRunner YADE calls in the engine's place, None for the engine's own object."""

    def __init__(self, engine, settings, stepperOf):
        self.engineRef = weakref.ref(engine)
        self.settings = settings
        self.values = settings.values  # read by the step only
        self.stepperOf = stepperOf  # the Stepper of an entry of O.engines, None for another engine
        self.model = FluidModel()
        self.native = NativeStepper(engine, self)
        self.bridge = None
        self.scene = Scene(self)
        self.reporter = Reporter(self)
        self.writer = FieldWriter()
        self.mpi = None  # the MPI context (yade.mpy)
        self.staleFrom = SETTINGS  # the first stale level; FRESH: nothing
        self.lastIter = None
        self.offsetStale = True
        self.token = newToken()
        self.host = None
        self.patchRefusal = None  # why YADE's loop cannot call the native step; None: not refused (or not tried)

    # ---- who the engine is ---------------------------------------------------------------------
    @property
    def engine(self):
        return self.engineRef()

    def name(self):
        label = self.engine.label
        return f"SimplifiedFluidEngine {label!r}" if label else 'SimplifiedFluidEngine'

    def isEntry(self, entry):
        """Whether an entry of O.engines is this engine (or the PyRunner that hosts it)."""
        return entry is self.engine or (self.host is not None and entry is self.host)

    def saveCommand(self):
        """The command O.save keeps of the engine: its settings, on the PyRunner YADE calls."""
        runner = self.host if self.host is not None else self.engine
        wrapper.PyRunner.__setattr__(runner, 'command', engineCommand(self.token, self.settings.given()))

    def patch(self):
        """Lets YADE's loop call the native step in place of the command."""
        if not nativeMissingSymbols:
            self.patchRefusal = self.native.patchEngine(NativeBridge().impl) or None

    def hostIn(self, runner):
        """Patches a reloaded scene's PyRunner so that YADE's loop calls this engine's step through
        it; False when that cannot be done (no native bridge)."""
        self.bridge = self.makeBridge()
        if self.bridge.name != 'native' or self.native.patchEngine(self.bridge.impl, runner):
            return False
        self.host = runner
        self.saveCommand()
        return True

    # ---- configuration -----------------------------------------------------------------------
    @property
    def fresh(self):
        return self.staleFrom == FRESH

    def invalidate(self, level):
        self.staleFrom = min(self.staleFrom, level)

    def applyPending(self):
        """The settings set since the last step, taken whole (from the step's thread)."""
        self.invalidate(self.settings.takePending())

    def configure(self):
        """The model's settings from the current values, taken whole (configureModel); the levels from staleFrom on are redone by the step.
        The values were checked, alone and together, when they were set; only the region can be missing."""
        v, unsaved = self.values, self.settings.unsaved
        if unsaved:
            raise SimplifiedFluidError(f"{self.name()}: {', '.join(unsaved)} could not be saved with the scene (a "
                                       "yade.pack predicate or a Python callable); set it again on the loaded engine, e.g. "
                                       f"{self.engine.label or 'engine'}.{unsaved[0]} = ..., before the next step")
        if v['region'] is None:
            raise ValueError("region: required; give a box ((xmin,ymin,zmin),(xmax,ymax,zmax)) or a yade.pack predicate")
        configureModel(self.model, v)
        if v['fluidDensity'] == 0:
            self.reporter.warnOnce('zeroDensity', 'fluidDensity is 0, so the drag is zero; set fluidDensity [kg/m^3]')
        if v['fluidViscosity'] == 0 and v['dragLaw'] != 'constCd':
            self.reporter.warnOnce('zeroViscosity', f"{self.name()}: fluidViscosity is 0, so dragLaw={v['dragLaw']!r} takes its "
                                   "inviscid limit (an infinite Reynolds number); set fluidViscosity, the kinematic viscosity "
                                   "nu = mu / rho_f [m^2/s] (water: 1e-6; HydroForceEngine's viscoDyn is the dynamic one, mu)")
        if self.staleFrom <= SETTINGS:
            self.bridge = None
        self.scene.gravityFree = False  # setBuoyancy sets the gravity terms again
        self.offsetStale = True
        self.invalidate(FIELD)  # new settings take effect at once

    def makeBridge(self):
        mode = self.values['bridge']
        if mode == 'python':
            return PythonBridge()
        if not nativeMissingSymbols:
            return NativeBridge()
        if mode == 'native':
            raise SimplifiedFluidError("bridge: 'native' requested, but YADE does not export: " + ', '.join(nativeMissingSymbols))
        self.reporter.warnOnce('fallback', 'SimplifiedFluidEngine: native bridge unavailable (missing: '
                               + ', '.join(nativeMissingSymbols) + '); using the slower Python path (bridgeInUse = "python")')
        return PythonBridge()

    def steppedThrough(self):
        """The last iteration this engine stepped (natively or not)."""
        return self.native.lastIteration if self.native.armed else self.lastIter

    # ---- the step ----------------------------------------------------------------------------
    def step(self):
        """The full step; YADE runs it through the command until the engine is patched, then through
        the native step whenever that does not apply."""
        native, scene = self.native, self.scene
        integratorsChanged = native.enteredFor == 'gravity'  # O.engines or a NewtonIntegrator changed
        if native.armed:
            self.lastIter = native.lastIteration  # the native steps since the last full one
        native.disarm()
        self.applyPending()
        O = wrapper.Omega()
        scene.followCell(O)
        if not self.fresh:
            self.configure()
        if self.bridge is None:
            self.bridge = self.makeBridge()
        iteration = O.iter
        # Under yade.mpy every rank, the master included, takes part in each reduction: no early
        # return there, and field updates fall on the same iterations everywhere.
        mpi = self.mpi = mpiContext(self.mpi)
        if mpi and scene.cell is not None:
            raise SimplifiedFluidError(f"{self.name()}: periodic cells (O.periodic) are not supported under yade.mpy; run the "
                                       "periodic scene serially")
        rank = mpi.rank if mpi else None
        hasMesh = self.values['sourceMesh'] is not None
        fieldDue = fieldDueAt(iteration, self.values['fieldUpdateInterval'])
        continuous = followsLast(self.lastIter, iteration)
        if rank != scene.groupRank:  # split or merged by mpy: every rank sizes the grid and the field again, together
            if self.lastIter is not None:
                self.reporter.warnIfBetweenUpdates(iteration, 'yade.mpy split or merged the scene')
            self.invalidate(GRID)
        if scene.enginesChanged or integratorsChanged or not continuous or not self.fresh:
            scene.enginesChanged = False  # O.engines or a dead flag set from Python since the last full step
            scene.checkPlacement(O)
        if self.staleFrom <= GROUP or not continuous or len(O.bodies) != scene.bodyCount or rank != scene.groupRank \
                or (mpi and (fieldDue or (mpi.migrating and scene.ownersChanged(O)))):  # under MPI bodies change owners
            scene.refreshGroup(O)
        self.lastIter = iteration
        if self.nothingToStep(hasMesh, mpi) or (self.staleFrom <= GRID and not buildGrid(self, mpi)):
            native.stay('waiting')  # no particle (on any rank), or no referenceDiameter to size a grid by
            return
        offset = scene.regionOffset(O.time)
        if self.values['regionMotion'] is not None or self.offsetStale:
            self.model.setRegionOffset(offset)  # a static region keeps the offset it was set to
            self.offsetStale = False
        # On iterations, never on wall-clock time: multiples of the interval (so a reloaded or
        # restarted run keeps the schedule), and at once when there is no field yet.
        update = self.staleFrom <= FIELD or fieldDue
        report = self.stepModel(O, update, mpi, offset)
        if not report.applied:  # bodies were erased: drop them before anything reads them, and step again
            scene.refreshGroup(O)
            if self.nothingToStep(hasMesh, mpi):
                native.stay('waiting')
                return
            report = self.stepModel(O, True, mpi, offset)
        self.staleFrom = FRESH
        with self.forcesTakenBackOnError():
            if report.fieldUpdated and scene.meshIds:
                self.reporter.checkMesh()
            self.reporter.report(report, O.dt)
            period = self.values['vtkPeriod']
            if period and iteration % period == 0:
                self.writer.writeSeriesStep(O, self.values['vtkPrefix'], self.engine.writeVTK)
            recorders = self.writer.followRecorders(O, self.values['followRecorder'] and not mpi, self.engine.writeVTK)
        self.armNativeStep(iteration, mpi, recorders)

    def checkScene(self):
        """The checks of the first step that the current scene allows (SimplifiedFluidEngine.checkScene)."""
        self.applyPending()
        O = wrapper.Omega()
        self.scene.followCell(O)
        self.configure()
        self.scene.refreshGroup(O)
        if self.model.memberCount() or self.values['referenceDiameter']:
            buildGrid(self)

    def nothingToStep(self, hasMesh, mpi):
        """No particle, and no mesh, or a mesh but nothing yet to size a grid by (the fluid may be
        enabled before the particles are inserted): the step does nothing. Under yade.mpy every rank
        still takes part in the step's collectives."""
        m = self.model
        if mpi or m.memberCount():
            return False
        if not hasMesh:
            return True
        if self.values['referenceDiameter'] or (m.hasGrid and self.staleFrom > GRID):
            return False  # the mesh moves the fluid of a grid sized without particles
        self.reporter.warnOnce('waitingForParticles', "SimplifiedFluidEngine: the group has no particle yet and no referenceDiameter "
                               "sizes the grid; the engine waits, and sizes the grid at the first step that has particles")
        return True

    def stepModel(self, O, update, mpi, offset):
        if update:
            self.scene.beforeFieldUpdate(O)
        else:
            self.scene.setBuoyancy(O)  # gravity as the scene has it now: a change takes effect at this step
        predicate = self.values['region'].predicate
        regionTest = None if predicate is None else PredicateTest(predicate, offset)
        return self.bridge.step(self.model, update, O.dt, mpi.reducer if mpi else None, regionTest)

    def armNativeStep(self, iteration, mpi, recorders):
        """Patches the engine if it is not yet (one hosted by a loaded scene's PyRunner), then lets the
        next steps run natively while nothing changes and nothing needs Python (StepPlan.hpp), or
        keeps them in Python and says why. recorders: the VTKRecorders the engine follows, whose next
        outputs need Python."""
        native, v, scene = self.native, self.values, self.scene
        if self.bridge.name != 'native':
            native.stay('pythonBridge')
            return
        if not native.patched:
            if self.patchRefusal is None:
                self.patchRefusal = native.patchEngine(self.bridge.impl) or None
            if self.patchRefusal:
                self.reporter.warnOnce('stepMode', f"SimplifiedFluidEngine: YADE's loop cannot call the native step "
                                       f"({self.patchRefusal}); every step goes through Python (stepMode = 'python')")
        stays = [(not native.patched, 'notPatched'), (mpi or 'yade.mpy' in sys.modules, 'distributed'),
                 (v['region'].predicate is not None, 'predicateRegion'), (callable(v['regionMotion']), 'regionMotion'),
                 (v['vtkPeriod'], 'vtkSeries')]
        stay = next((reason for holds, reason in stays if holds), None)
        if stay:
            native.stay(stay)
            return
        # The periodic cell, and gravity unless the native steps read it, are read in Python again at
        # least every GRAVITY_REREAD_STEPS.
        gravityInPython = not scene.gravityFree and not self.watchGravity()
        reread = iteration + GRAVITY_REREAD_STEPS if gravityInPython or scene.cell is not None else sys.maxsize
        recorder = nextPythonStep(recorders, iteration) or sys.maxsize
        pythonFrom, why = min((reread, 'gravity' if gravityInPython else 'periodicCell'), (recorder, 'recorder'))
        meshInPython = bool(scene.meshIds) and not self.handMesh()
        updateNeedsPython = meshInPython or (scene.cell is not None and scene.cell.deforming)
        velocity = v['regionMotion']  # a constant velocity, or None; the native steps move the region by it
        native.arm(self.model, self.bridge.impl, scene.bodyCount, iteration, v['fieldUpdateInterval'], updateNeedsPython, pythonFrom, why,
                   velocity)

    def watchGravity(self):
        """Lets the native steps read gravity from the scene's NewtonIntegrators (GravityWatch.hpp); False,
        warned of once, when they cannot."""
        refusal = self.native.watchGravity(self.bridge.impl, self.scene.integratorsSeen, self.scene.gravitySeen)
        if refusal:
            self.reporter.warnOnce('gravityRead', f"SimplifiedFluidEngine: the native steps cannot read NewtonIntegrator's gravity "
                                   f"({refusal}); a full step reads it again every {GRAVITY_REREAD_STEPS} steps (gravityRead = 'python')")
        return not refusal

    def handMesh(self):
        """Lets the native field updates build the source mesh (NativeMesh.hpp) of the facets the model's
        mesh was last built of; False, warned of once, when they cannot. A mesh moved by whole
        periods (Scene.meshInPeriod) stays in Python."""
        scene = self.scene
        if scene.period is not None or not scene.meshFacetIds:
            return False
        bodies, facets = wrapper.Omega().bodies, scene.meshFacetIds
        absent = sorted(set(scene.meshIds) - set(facets))  # erased since the group was read
        refusal = self.native.handMesh(self.bridge.impl, facets, [bodies[i].shape for i in facets], absent,
                                       DIRECTIONS.index(self.values['direction']))
        if refusal:
            self.reporter.warnOnce('meshRead', f"SimplifiedFluidEngine: the native field updates cannot read the source mesh "
                                   f"({refusal}); each field update reads it in Python (meshRead = 'python')")
        return not refusal

    def gravityRead(self):
        """'none', 'native' or 'python': see the outputs table (outputs.py)."""
        v = self.values
        if v['buoyancy'] == 'none' and v['dragIntegration'] != 'implicit':
            return 'none'
        return 'native' if self.native.watchesGravity else 'python'

    def meshRead(self):
        """'none', 'native' or 'python': see the outputs table (outputs.py)."""
        if self.values['sourceMesh'] is None:
            return 'none'
        return 'native' if self.native.buildsMesh else 'python'

    def stepFromCommand(self):
        """The full step as YADE's loop runs it through the PyRunner's command, where the native step
        is not patched in (counted in stepReasons as such)."""
        self.native.countCommandStep('first' if self.lastIter is None else 'pythonBridge' if self.values['bridge'] == 'python' else 'notPatched')
        self.step()

    def afterNativeStep(self):
        """A native step whose report needs a warning, a count or an error."""
        self.lastIter = self.native.lastIteration
        report = self.native.lastReport()
        with self.forcesTakenBackOnError():
            if report.fieldUpdated and self.scene.meshIds:
                self.reporter.checkMesh()
            self.reporter.report(report, wrapper.Omega().dt)

    @contextlib.contextmanager
    def forcesTakenBackOnError(self):
        """A step that fails after its forces were added takes them back: YADE does not advance the
        iteration of a failed step, so ForceResetter would leave them in the force container, and the
        next step would apply them again."""
        try:
            yield
        except BaseException:
            self.bridge.withdraw(self.model)
            raise
