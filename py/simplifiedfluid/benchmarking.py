"""What only the benchmarks use (scripts/bench_*.py): hooks into an engine's model and bridge that
are no part of the engine's interface."""
import time

from yade import wrapper

from . import _simplifiedfluid

__all__ = ['floorEngine', 'setWholeGrid', 'storedBlock', 'StepTimer']


def floorEngine(engine):
    """(runner, floor): a PyRunner whose every step YADE's loop runs natively as the bridge floor of
    `engine`, stepped at least once: the state read of its group and a zero force on each body, in
    the parts and threads of the engine's own step. Keep `floor` while the runner steps."""
    if engine._bridge is None or engine._bridge.name != 'native' or not engine._model.hasGrid:
        raise RuntimeError('floorEngine: step the engine first, with the native bridge')
    runner = wrapper.PyRunner(command='pass', iterPeriod=1)
    return runner, _simplifiedfluid.BenchFloorEngine(runner, engine._bridge.impl, engine._model)


def setWholeGrid(engine):
    """Stores the fields on the whole grid instead of the occupied block (the reference the compact
    storage is measured against)."""
    _simplifiedfluid.benchSetCompactStorage(engine._model, False)


def storedBlock(engine):
    """(lower cell, upper cell) of the block of cells the engine stores."""
    return engine._model.storedBlock()


class StepTimer:
    """Wall time spent in the engine's full steps (those that run Python, as under yade.mpy), where
    O.timingEnabled is not at hand."""

    def __init__(self, engine):
        self.seconds = 0.0
        full = engine._step

        def timed():
            start = time.perf_counter()
            full()
            self.seconds += time.perf_counter() - start
        engine._step = timed
