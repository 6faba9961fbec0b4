"""What a full step reads of YADE's scene, and only there: the group of spheres (its members under
yade.mpy, and no body shared with another fluid engine), the periodic cell, the engine's place in
O.engines, the source mesh's facets and gravity. A native step reads positions and velocities, and
whether O.engines or its NewtonIntegrators changed; what it cannot see of these sends the step back
to Python (stepper.py)."""
import math

import numpy as np

from yade import wrapper
from yade.minieigenHP import Vector3

from ._simplifiedfluid import fieldDue
from .attributes import DIRECTIONS, LEVELS
from .errors import SimplifiedFluidError
from .periodic import readCell, sameSize
from .placement import NO_INTEGRATOR, misplacedEngine, placementError

__all__ = ['Scene', 'PredicateTest', 'boxesOverlap', 'idsWithoutSphere']

GROUP, GRID, FIELD = (LEVELS.index(level) for level in ('group', 'grid', 'field'))


def boxesOverlap(a, b):
    """Whether the bounding boxes of two regions overlap (regions not yet set are taken to)."""
    if a is None or b is None or a.lower is None or b.lower is None:
        return True
    return all(a.lower[i] < b.upper[i] and b.lower[i] < a.upper[i] for i in range(3))


class PredicateTest:
    """A yade.pack predicate region on the particles inside its box (StepRequest.regionTest)."""

    def __init__(self, predicate, offset):
        self.predicate, self.offset = predicate, np.asarray(offset)

    def __call__(self, positions, inRegion):
        keep = np.ones(len(inRegion), dtype=np.uint8)
        shifted = positions - self.offset  # the predicate stands where the region was at O.time = 0
        for k in np.flatnonzero(inRegion).tolist():
            keep[k] = bool(self.predicate(Vector3(*shifted[k]), 0.0))
        return keep


def idsWithoutSphere(bodies, ids):
    """The ids of `ids` that name no sphere of `bodies` (none there, erased, or another shape)."""
    count = len(bodies)
    return [i for i in ids if not 0 <= i < count or bodies[i] is None or not isinstance(bodies[i].shape, wrapper.Sphere)]


class Scene:
    """The scene as the stepper's last full step read it. stepper: its values, model, MPI context,
    reporter and staleness (stepper.Stepper)."""

    def __init__(self, stepper):
        self.stepper = stepper
        self.bodyCount = None  # len(O.bodies) when the group was read
        self.sortedIds = np.zeros(0, dtype=np.int32)
        self.medianDiameter = 0.0
        self.meshIds = self.meshFacetIds = []
        self.groupRank = None  # the MPI rank the group was read for
        self.ownIds = None  # under yade.mpy: mpy's list of this rank's bodies when the group was read
        self.cell = self.period = None  # the periodic cell of the last full step, and the period the model wraps into
        self.cellChanged = False  # the cell was changed from Python since the last full step
        self.enginesChanged = False  # O.engines was set since the last full step (hosting.enginesChanged)
        self.gravityFree = False  # True: the model holds no gravity term and nothing needs one
        # What setBuoyancy read: O.engines' NewtonIntegrators and, for each, its (gravity, dead).
        self.integratorsSeen, self.gravitySeen = [], []

    # ---- the group ---------------------------------------------------------------------------
    def refreshGroup(self, O):
        s = self.stepper
        v, mpi = s.values, s.mpi
        bodies = O.bodies
        count = len(bodies)
        candidates = bodies if v['ids'] is None else (bodies[i] for i in v['ids'] if i < count)
        ids, radii, masses = [], [], []
        mask = v['mask']
        rank = mpi.rank if mpi else None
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
        if not ids and not mpi and count and any(b is not None and isinstance(b.shape, wrapper.Sphere) for b in bodies):
            chosen = f"ids={list(v['ids'])!r}" if v['ids'] is not None else f"mask={mask}"
            s.reporter.warnOnce('emptyGroup', f"{s.name()}: {chosen} selects none of the spheres in O.bodies, so none gets drag; "
                                "give the ids or the groupMask of the spheres to drag")
        if v['ids'] is not None and not mpi and len(ids) < len(v['ids']):
            missing = idsWithoutSphere(bodies, v['ids'])
            if missing:
                s.reporter.warnOnce('idsWithoutSphere', f"{s.name()}: ids {', '.join(map(str, missing[:5]))}"
                                    f"{' ...' if len(missing) > 5 else ''} name no sphere in O.bodies (erased, never added, or "
                                    "another shape), so they get no drag")
        self.meshIds = self.collectMesh(bodies, count)
        if v['sourceMesh'] is not None and not self.meshIds and not (mpi and mpi.rank != 0):
            raise SimplifiedFluidError(f"sourceMesh: {v['sourceMesh']!r} selects no facet in the scene; give the ids or the "
                                       "groupMask of Facet bodies, or set sourceMesh=None for no mesh")
        self.ownIds = mpi.ownIds(O) if mpi else None
        order = np.argsort(ids, kind='stable')
        self.sortedIds = np.asarray(ids, dtype=np.int32)[order]
        self.medianDiameter = 2 * float(np.median(radii)) if radii else 0.0
        s.model.setMembers(self.sortedIds, np.asarray(radii, dtype=np.float64)[order], np.asarray(masses, dtype=np.float64)[order])
        self.bodyCount = count
        self.groupRank = rank
        self.checkSharedBodies(O, count)
        if not mpi:  # under MPI the field stays on the common schedule; a local refresh must not force an update
            s.invalidate(FIELD)  # the field belongs to the old group

    def currentGroup(self, O):
        """The group's ids while they are current (read for this scene's body count, stepped up to now); else empty."""
        stepped = self.stepper.steppedThrough()
        if self.bodyCount != len(O.bodies) or stepped not in (O.iter, O.iter - 1):
            return np.zeros(0, dtype=np.int32)
        return self.sortedIds

    def checkSharedBodies(self, O, count):
        """No body may get the drag of two fluid engines: checked whenever the group is read, against
        every other engine in O.engines whose group is current."""
        s = self.stepper
        mine = self.sortedIds
        engines = O.engines
        # Only an engine in O.engines drags: one made to replace another shares its bodies until it is put in.
        if not len(mine) or not any(s.stepperOf(entry) is s for entry in engines):
            return
        for entry in engines:
            other = s.stepperOf(entry)
            if other is None or other is s or entry.dead:
                continue
            theirs = other.scene.currentGroup(O)
            shared = np.intersect1d(mine, theirs, assume_unique=True) if len(theirs) else theirs
            if shared.size and boxesOverlap(s.values['region'], other.values['region']):
                raise SimplifiedFluidError(f"{s.name()}: body {shared[0]} ({shared.size} in all) is also in the group of "
                                           f"{other.name()}, and the two regions overlap, so both would add their drag to it; give each "
                                           "body to one engine (mask, ids or region) or take one of them out of O.engines")

    def ownersChanged(self, O):
        """Under migration: whether mpy's list of this rank's bodies changed since the group was read
        (a list comparison, not a loop over the bodies)."""
        ids = self.stepper.mpi.ownIds(O)
        return ids is None or ids != self.ownIds

    # ---- the cell and the engine's place -----------------------------------------------------
    def followCell(self, O):
        """The periodic cell of this step (periodic.py): the period the model wraps positions into, and
        the box of region='cell'. A deforming cell is followed at each field update; between them the
        period of the last update stays."""
        s = self.stepper
        cell = readCell(O)
        interval = s.values['fieldUpdateInterval']
        changed, self.cellChanged = self.cellChanged, False  # set from Python (sceneChanged): taken at once
        if cell is not None and cell.deforming and self.period is not None and not fieldDue(O.iter, interval) and s.fresh and not changed:
            self.cell = cell
            return
        region = s.values['region']
        if region is not None and region.followsCell:
            if cell is None:
                raise SimplifiedFluidError("region: 'cell' is the whole periodic cell, and the scene is not periodic; set "
                                           "O.periodic = True and O.cell.hSize, or give a box")
            if not sameSize(region.upper, cell.size):
                region.fitCell(cell.size)
                s.invalidate(GRID)
        period = cell.size if cell is not None else None
        if (period is not None or self.period is not None) and not sameSize(period, self.period):
            s.model.setPeriodicity((period is not None,) * 3, period or (0.0, 0.0, 0.0))
            self.period = period
            s.invalidate(GRID)  # the grid's periodic axes follow the period
        self.cell = cell

    def checkPlacement(self, O):
        """Whether this engine's forces reach a NewtonIntegrator in the step (placement.py): an error
        if they cannot, a warning once if there is no integrator at all."""
        s = self.stepper
        engines = O.engines
        problem = misplacedEngine(engines, s.stepperOf)  # any engine of this package: twice, or in a ParallelEngine
        if problem is not None:
            raise SimplifiedFluidError(problem)
        position = next((k for k, e in enumerate(engines) if s.isEntry(e)), None)
        if position is not None and placementError(engines, position, s.name()) is NO_INTEGRATOR:
            s.reporter.warnOnce('noIntegrator', f"{s.name()}: {NO_INTEGRATOR}")

    # ---- the source mesh ---------------------------------------------------------------------
    def collectMesh(self, bodies, count):
        s = self.stepper
        spec = s.values['sourceMesh']
        if spec is None or (s.mpi and s.mpi.rank != 0):
            return []  # under yade.mpy the master, which owns and moves the facets, measures the mesh
        if isinstance(spec, int):
            candidates = (b for b in bodies if b.groupMask & spec)
        else:
            candidates = (bodies[i] for i in spec if i < count)
        return [b.id for b in candidates if b is not None and isinstance(b.shape, wrapper.Facet)]

    def updateSourceMesh(self, O):
        """The facets' world triangles and their centroid velocity along direction."""
        s = self.stepper
        axis = DIRECTIONS.index(s.values['direction'])
        bodies = O.bodies
        facets = [bodies[i] for i in self.meshIds]
        facets = [b for b in facets if b is not None]  # facets erased since the last refresh drop out
        self.meshFacetIds = [b.id for b in facets]  # the bodies of the triangles the mesh report names
        vertices, velocity = np.empty((3 * len(facets), 3)), np.empty(len(facets))
        for n, b in enumerate(facets):
            st = b.state
            world = [st.pos + st.ori * p for p in b.shape.vertices]
            centroid = (world[0] + world[1] + world[2]) / 3
            velocity[n] = (st.vel + st.angVel.cross(centroid - st.pos))[axis]
            vertices[3 * n:3 * n + 3] = world
        if self.period is not None and len(vertices):
            vertices = self.meshInPeriod(vertices)
        s.model.setSourceMesh(vertices, velocity)

    def meshInPeriod(self, vertices):
        """The mesh moved whole by whole periods, so that its centroid lies in the region's period (the
        wrap of the particles, doc/model.md); a mesh that then still reaches beyond the period along a
        periodic axis is measured only inside the grid, and said so once."""
        model = self.stepper.model
        origin, period = np.asarray(model.gridOrigin()), np.asarray(self.period)
        shift = period * np.floor((vertices.mean(axis=0) - origin) / period)
        vertices = vertices - shift
        beyond = [DIRECTIONS[a] for a, periodic in enumerate(model.periodicAxes()) if periodic
                  and (vertices[:, a].min() < origin[a] - 1e-9 * period[a] or vertices[:, a].max() > origin[a] + period[a] * (1 + 1e-9))]
        if beyond:
            self.stepper.reporter.warnOnce('meshAcrossPeriod', f"sourceMesh straddles the periodic boundary along {', '.join(beyond)}: "
                                           "the part beyond it is not measured (the mesh is moved whole by periods, not cut)")
        return vertices

    # ---- gravity and the region's motion -----------------------------------------------------
    @staticmethod
    def integrators(O):
        """Every NewtonIntegrator of O.engines, in order: the first live one gives gravity."""
        return [e for e in O.engines if isinstance(e, wrapper.NewtonIntegrator)]

    def setBuoyancy(self, O):
        s = self.stepper
        v, m = s.values, s.model
        needsGravity = v['buoyancy'] != 'none' or v['dragIntegration'] == 'implicit'
        if not needsGravity and self.gravityFree:
            return  # nothing reads gravity, and the model already holds none
        self.gravityFree = not needsGravity
        m.setBuoyancyPerVolume((0.0, 0.0, 0.0))
        m.setPressureGradientGravity(None)
        m.setDragGravity((0.0, 0.0, 0.0))
        self.integratorsSeen, self.gravitySeen = [], []
        if not needsGravity:
            return
        self.integratorsSeen = self.integrators(O)
        self.gravitySeen = [(tuple(e.gravity), bool(e.dead)) for e in self.integratorsSeen]  # each read once
        gravity = next((g for g, dead in self.gravitySeen if not dead), None)
        m.setDragGravity(tuple(gravity) if gravity is not None else (0.0, 0.0, 0.0))  # in implicit drag's other acceleration
        if v['buoyancy'] == 'none':
            return
        if gravity is None:
            raise SimplifiedFluidError(f"buoyancy: {v['buoyancy']!r} needs the gravity of a NewtonIntegrator in O.engines "
                                       f"({s.name()}), and none is there alive")
        if v['buoyancy'] == 'hydrostatic':
            m.setBuoyancyPerVolume(tuple(-v['fluidDensity'] * g for g in gravity))
        else:
            m.setPressureGradientGravity(tuple(gravity))

    def regionOffset(self, time):
        motion = self.stepper.values['regionMotion']
        if motion is None:
            return (0.0, 0.0, 0.0)
        offset = tuple(time * c for c in motion) if isinstance(motion, tuple) else tuple(float(c) for c in motion(time))
        if len(offset) != 3 or not all(map(math.isfinite, offset)):
            raise SimplifiedFluidError(f"regionMotion: the callable returned {offset!r} at t={time}; expected 3 finite numbers")
        return offset

    def beforeFieldUpdate(self, O):
        """Inputs read with the field, not at every step: the source mesh and gravity."""
        if self.meshIds:
            self.updateSourceMesh(O)
        else:
            self.stepper.model.clearSourceMesh()
        self.setBuoyancy(O)
