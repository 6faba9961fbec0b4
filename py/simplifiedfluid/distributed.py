"""The engine under YADE's MPI mode (yade.mpy). Each rank bins only the bodies it owns
(body.subdomain == rank), never mirrors, on its own block of cells: those of its particles padded
by ghostBins layers. Over mpy.comm, with mpi4py (pkg/core/parallel/HaloLayout.hpp):
  - halo, point to point: the cells where two ranks' blocks overlap (volume and momentum sums);
  - global, a few doubles per level: the level totals of the solve (prescribed flux, open
    conductance, region cells) over the cells each rank owns, and with
    buoyancy='pressureGradient' the drag and fluid volume of each level;
  - global, once per field update: every rank's block and whether it measures a mesh (8 doubles
    each); with sourceMesh and volumeCorrection, whether the mesh is closed, and then its mesh
    fraction on the halo of the master's block.
Every rank then has the same level velocities and applies drag to its own bodies. The master
(rank 0, walls only) takes part in every collective, so no rank waits alone.
"""
import sys
import time

import numpy as np

__all__ = ['mpiContext', 'MpiReducer']


class MpiContext:
    def __init__(self, mpy):
        self.comm, self.rank, self.size = mpy.comm, mpy.rank, mpy.numThreads
        self.reducer = MpiReducer(mpy.comm)
        self._mpy = mpy

    @property
    def migrating(self):
        """Whether mpy may move bodies between ranks at any step (REALLOCATE_FREQUENCY > 0). Then the
        owners are checked at every step (ownIds); else read at each field update only."""
        return self._mpy.REALLOCATE_FREQUENCY > 0

    @staticmethod
    def ownIds(O):
        """mpy's list of the bodies this rank owns (the scene's Subdomain.ids, which mpy updates when
        it reallocates bodies), or None when there is none to read."""
        subD = getattr(O._sceneObj, 'subD', None)
        ids = getattr(subD, 'ids', None) if subD is not None else None
        return list(ids) if ids is not None else None


def mpiContext(cache):
    """The MPI context while this process runs a split scene under yade.mpy, else None. `cache`
    holds the last context, so the reducer is built once per communicator."""
    mpy = sys.modules.get('yade.mpy')
    if mpy is None or mpy.comm is None or not mpy.numThreads or mpy.numThreads < 2 or not getattr(mpy.O, 'splitted', False):
        return None
    if cache is None or cache.comm is not mpy.comm:
        cache = MpiContext(mpy)
    return cache


class MpiReducer:
    """sum(a) and max(a): in-place Allreduce of a numpy array of doubles over comm. Counts the calls,
    the doubles reduced and the time spent (waiting for slower ranks included), for benchmarks."""

    def __init__(self, comm):
        from mpi4py import MPI
        self._comm, self._MPI = comm, MPI
        self.rank, self.size = comm.Get_rank(), comm.Get_size()
        self.calls = self.values = self.haloValues = 0
        self.seconds = 0.0

    def _timed(self, count, run):
        start = time.perf_counter()
        run()
        self.seconds += time.perf_counter() - start
        self.calls += 1
        self.values += count

    def _reduce(self, a, op):
        self._timed(a.size, lambda: self._comm.Allreduce(self._MPI.IN_PLACE, a, op=op))

    def allgather(self, a):
        """Every rank's a, rank after rank."""
        out = np.empty(a.size * self.size)
        self._timed(a.size, lambda: self._comm.Allgather(a, out))
        return out

    def exchange(self, send, receive):
        """send[r] to rank r and receive[r] from it, for the non-empty pairs."""
        def run():
            requests = []
            for r, (out, into) in enumerate(zip(send, receive)):
                if r == self.rank or (out.size == 0 and into.size == 0):
                    continue
                requests.append(self._comm.Irecv(into, source=r, tag=77))
                requests.append(self._comm.Isend(out, dest=r, tag=77))
            self._MPI.Request.Waitall(requests)
        sent = sum(out.size for out in send)
        self.haloValues += sent
        self._timed(sent, run)

    def sum(self, a):
        self._reduce(a, self._MPI.SUM)

    def max(self, a):
        self._reduce(a, self._MPI.MAX)
