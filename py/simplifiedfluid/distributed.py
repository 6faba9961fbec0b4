"""The engine under YADE's MPI mode (yade.mpy). Each rank bins only the bodies it owns
(body.subdomain == rank), never mirrors; the per-cell sums (volume, momentum), the block of
stored cells and, with buoyancy='pressureGradient', the per-level drag are reduced over mpy.comm
with mpi4py. Every rank then solves the same levels and applies drag to its own bodies. The master
(rank 0, walls only) takes part in every reduction, so no rank waits alone.

The reduction is global over the stored block: its size is that of the occupied cells, not a halo.
"""
import sys
import time

__all__ = ['mpiContext', 'MpiReducer']


class MpiContext:
    def __init__(self, mpy):
        self.comm, self.rank, self.size = mpy.comm, mpy.rank, mpy.numThreads
        self.reducer = MpiReducer(mpy.comm)
        self._mpy = mpy

    @property
    def migrating(self):
        """Whether mpy may move bodies between ranks at any step (REALLOCATE_FREQUENCY > 0). Then the
        owners are read at every step (a Python loop over the bodies); else at each field update."""
        return self._mpy.REALLOCATE_FREQUENCY > 0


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
        self.calls = self.values = 0
        self.seconds = 0.0

    def _reduce(self, a, op):
        start = time.perf_counter()
        self._comm.Allreduce(self._MPI.IN_PLACE, a, op=op)
        self.seconds += time.perf_counter() - start
        self.calls += 1
        self.values += a.size

    def sum(self, a):
        self._reduce(a, self._MPI.SUM)

    def max(self, a):
        self._reduce(a, self._MPI.MAX)
