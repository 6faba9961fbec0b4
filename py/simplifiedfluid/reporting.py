"""What the engine says of its steps: the verbosity rule for model assertions (2 raises, 1 warns
once, 0 counts silently), warnings said once per engine, and the checks of a step's reports (the
field, the drag, the mesh, the blocks of yade.mpy) that name what to change."""
import sys
import warnings

import numpy as np

from ._simplifiedfluid import fieldDue
from .attributes import FLOW_MODEL_TRAITS
from .errors import SimplifiedFluidError, SimplifiedFluidWarning

__all__ = ['Reporter', 'someIds']


def someIds(ids, shown=10):
    """'3, 7, 12' or, for a long list, its first ids and how many more."""
    text = ', '.join(map(str, ids[:shown]))
    return text if len(ids) <= shown else f"{text} and {len(ids) - shown} more"


class Reporter:
    """stepper: the values, model, bridge, scene and MPI context the reports are read against."""

    def __init__(self, stepper):
        self.stepper = stepper
        self.warned = set()
        self.assertions = {}  # model assertions counted so far, by kind
        self.offOwnBlock = 0  # under yade.mpy: the most spheres off this rank's block at a step since the last field update

    def warnOnce(self, kind, message):
        """Each kind once per engine. Python's default filter shows a warning once per text and place;
        a fresh registry makes a new engine (after O.reset, in a session that runs a script again) say
        it again, while a user's own filters still apply."""
        if self.stepper.values['verbosity'] >= 1 and kind not in self.warned:
            self.warned.add(kind)
            frame = sys._getframe(2)
            warnings.warn_explicit(message, SimplifiedFluidWarning, frame.f_code.co_filename, frame.f_lineno,
                                   module=frame.f_globals.get('__name__'), registry={})

    def assertion(self, kind, count, message, total=None):
        """The verbosity rule for model assertions: 2 raises, 1 warns once, 0 counts silently.
        total: under yade.mpy, the count summed over the ranks, for an assertion decided on every rank
        at once; then at verbosity 2 every rank raises, those with no count of their own included."""
        total = count if total is None else total
        if not total:
            return
        if count:
            self.assertions[kind] = self.assertions.get(kind, 0) + int(count)
        if self.stepper.values['verbosity'] == 2:
            raise SimplifiedFluidError(message + ' (set verbosity=1 to warn instead, 0 to ignore)')
        if count:
            self.warnOnce(kind, message)

    def warnIfBetweenUpdates(self, iteration, what):
        """A field rebuilt between two scheduled updates is built from a later state than the one it
        replaces: the drag differs from an uninterrupted run's until the next update."""
        interval = self.stepper.values['fieldUpdateInterval']
        if not fieldDue(iteration, interval):
            nextUpdate = iteration + interval - iteration % interval
            self.warnOnce('betweenUpdates', f"SimplifiedFluidEngine: {what} at iteration {iteration}, between two field updates "
                           f"(fieldUpdateInterval={interval}); the field is rebuilt from the current state, so until the update "
                           f"at iteration {nextUpdate} the drag differs from an uninterrupted run's. Save (or start yade.mpy) "
                           f"at a multiple of fieldUpdateInterval to continue exactly")

    def report(self, step, dt):
        if self.stepper.mpi and step.fieldUpdated:
            self.checkOwnBlocks()  # a collective: on every rank at every field update
        if not step.attention:
            return  # nothing in the reports to warn of or count
        if step.sourceFellBack:
            self.warnOnce('stateLayout', f"SimplifiedFluidEngine: {self.stepper.bridge.impl.stateReadNote}; the state is read through "
                           "getStateValuesFromIds from now on (stateRead = 'function'), with the same forces")
        if step.located.nonFinite:
            self.warnOnce('nonFiniteState', f"{step.located.nonFinite} group particles have a NaN or infinite position or "
                           "velocity; they get no drag and are not binned")
        self.offOwnBlock = max(self.offOwnBlock, step.offOwnBlock)
        if step.fieldUpdated:
            self.checkField(step.field)
        self.checkDrag(step.drag, dt)

    def checkOwnBlocks(self):
        """The binning assertion under yade.mpy: no sphere left its rank's block of cells between two
        field updates (it then saw its cell as empty). Decided at each field update from one sum over
        the ranks, so that at verbosity 2 every rank raises at the same step and none waits alone in
        a collective."""
        local, self.offOwnBlock = self.offOwnBlock, 0
        total = np.array([float(local)])
        self.stepper.mpi.reducer.sum(total)
        v = self.stepper.values
        self.assertion('offOwnBlock', local, f"rank {self.stepper.mpi.rank}: {int(total[0])} spheres ({local} of this rank's) left their "
                     "rank's block of cells between two field updates, and saw their cells as empty; raise ghostBins (now "
                     f"{v['ghostBins']}) or lower fieldUpdateInterval (now {v['fieldUpdateInterval']})", total=int(total[0]))

    def checkField(self, report):
        if report.clippedCells:
            self.warnOnce('clipped', f"{report.clippedCells} cells had a volume fraction above volumeFractionMax="
                           f"{self.stepper.values['volumeFractionMax']} and were clipped (see clippedCells)")
        why = FLOW_MODEL_TRAITS[self.stepper.values['flowModel']]['unbalancedLevels']
        self.assertion('unbalancedLevel', report.unbalancedLevels,
                     f"{report.unbalancedLevels} levels {why} (first: level {report.firstUnbalancedLevel}, relative residual "
                     f"{report.worstRelativeResidual:.3g}){self.blockedCause(report)}")

    def blockedCause(self, report):
        """What fills the cells of the unbalanced levels of the level model, and the fix for it."""
        if not FLOW_MODEL_TRAITS[self.stepper.values['flowModel']]['unbalancedMeansBlocked'] or not report.unbalancedLevels:
            return ''
        causes = []
        if report.meshFilledCells:
            # A closed mesh taken as solid that holds most of the grid can only be a tank around the
            # fluid; any other mesh that fills a level (a plate, a container's lid, a piston) spans its section.
            mesh, m, n = self.stepper.model.meshReport(), self.stepper.model, report.meshFilledCells
            gridVolume = float(np.prod(np.asarray(m.gridShape()) * np.asarray(m.cellSize())))
            if mesh['measured'] and mesh['closed'] and not mesh['container'] and mesh['volume'] > 0.5 * gridVolume:
                causes.append(f"the sourceMesh fills {n} of their cells (meshFraction 1): it is a closed mesh taken as solid "
                              "that holds most of the region; for a tank around the fluid set meshRole='container'")
            else:
                causes.append(f"the sourceMesh spans the whole section of these levels ({n} of their cells have meshFraction 1), "
                              "so no fluid can pass it: leave a gap between it and the region's sides, or move it with the "
                              f"mixture (at inflowVelocity={self.stepper.values['inflowVelocity']:g} m/s)")
        if report.thresholdClosedCells:
            causes.append(f"{report.thresholdClosedCells} of their cells have a volume fraction at or above "
                          f"volumeFractionThreshold={self.stepper.values['volumeFractionThreshold']:g} and move with their "
                          "particles: raise volumeFractionThreshold")
        return '; ' + '; '.join(causes) if causes else '; particles and the mesh together fill their cells'

    def checkMesh(self):
        """The facets the mesh measurement left out, named by body id."""
        report, ids = self.stepper.model.meshReport(), self.stepper.scene.meshFacetIds
        nonFinite = [ids[t] for t in report['nonFiniteTriangles']]
        degenerate = [ids[t] for t in report['degenerateTriangles']]
        if nonFinite:
            self.warnOnce('nonFiniteFacet', f"sourceMesh: facets {someIds(nonFinite)} have a NaN or infinite vertex or velocity; "
                           "they are left out of the mesh until they are finite again")
        self.assertion('degenerateFacet', len(degenerate), f"sourceMesh: facets {someIds(degenerate)} have coincident or collinear "
                     "vertices, or are smaller than 1e-8 of the mesh's extent; they are left out of the mesh")

    def checkDrag(self, report, dt):
        if self.stepper.values['dragIntegration'] == 'explicit' and dt > report.minResponseTime:
            self.warnOnce('explicitTimeStep', f"O.dt={dt:g} s exceeds the smallest particle response time tau_p=m/beta="
                           f"{report.minResponseTime:g} s; explicit drag oscillates and diverges above about 2 tau_p. "
                           f"Use dragIntegration='implicit' (stable for any O.dt) or O.dt < {report.minResponseTime:g}")
        if report.nonFinite:
            self.warnOnce('nonFiniteForce', f"{report.nonFinite} drag forces came out NaN or infinite and were set to zero")
        self.assertion('zastawnyRange', report.outOfRange, f"Zastawny: {report.outOfRange} particles outside the law's "
                     "validity 0.1 <= Re <= 300 (extended: C_d Re held below, C_d held above)")
