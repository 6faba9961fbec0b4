"""What only the benchmarks and tests use (scripts/bench_*.py): scenes to measure, tables to print,
and hooks into an engine's model and bridge that are no part of the engine's interface. The hooks
are the module _simplifiedfluid_bench, built beside the production module and not installed, so
this module works in the build tree only."""
import ctypes
import datetime
import os
import random
import time

from yade import utils, wrapper

from . import _simplifiedfluid_bench as bench  # type: ignore[attr-defined]
from .hosting import stepperOf

__all__ = ['looseCloud', 'looseCloudBox', 'heapInUse', 'demEngines', 'hydroEngine', 'floorEngine', 'setWholeGrid', 'visitEveryCell', 'storedBlock',
           'haloValues', 'mpiReducer', 'readStateThroughFunction', 'shiftStateLayout', 'StepTimer', 'Table', 'writeFragment',
           'tableOption', 'spreadOf', 'aboveNoise']

CLOUD_RADIUS, CLOUD_SOLID_FRACTION = 0.001, 0.05


def looseCloudBox(n, solidFraction=CLOUD_SOLID_FRACTION):
    """The box of looseCloud(O, n, solidFraction=...)."""
    side = (n * 4.0 / 3.0 * 3.14159 * CLOUD_RADIUS ** 3 / solidFraction / 4.0) ** (1.0 / 3.0)
    return ((0, 0, 0), (side, side, 4 * side))


def looseCloud(O, n, seed=1, solidFraction=CLOUD_SOLID_FRACTION):
    """n spheres of radius 1 mm, uniform in a 1 x 1 x 4 column at a solid fraction of 0.05 (or
    solidFraction), with small random velocities, in a fresh scene; returns the column's box."""
    O.reset()
    rng = random.Random(seed)
    r = CLOUD_RADIUS
    box = looseCloudBox(n, solidFraction)
    side = box[1][0]
    mat = O.materials.append(wrapper.FrictMat(density=2500, young=1e7))
    for _ in range(n):
        b = utils.sphere((rng.uniform(0, side), rng.uniform(0, side), rng.uniform(0, 4 * side)), r, material=mat)
        b.state.vel = (rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01), rng.uniform(-0.01, 0.01))
        O.bodies.append(b)
    O.dt = 1e-5
    return box


def demEngines(extra, contacts=True):
    """A stock DEM step (collider, contacts, NewtonIntegrator with gravity) with `extra` before the
    integrator; without contacts, no collider and no interaction loop."""
    stock = [wrapper.InsertionSortCollider([wrapper.Bo1_Sphere_Aabb()]),
             wrapper.InteractionLoop([wrapper.Ig2_Sphere_Sphere_ScGeom()], [wrapper.Ip2_FrictMat_FrictMat_FrictPhys()],
                                     [wrapper.Law2_ScGeom_FrictPhys_CundallStrack()])] if contacts else []
    return [wrapper.ForceResetter()] + stock + list(extra) + [wrapper.NewtonIntegrator(gravity=(0, 0, -9.81), damping=0)]


def hydroEngine(n, region, nCell=50):
    """YADE's HydroForceEngine on bodies 0..n-1 with the fluid at rest: native YADE code to compare with."""
    return wrapper.HydroForceEngine(densFluid=1000, viscoDyn=1e-3, zRef=0, gravity=(0, 0, -9.81), deltaZ=region[1][2] / nCell,
                                    nCell=nCell, vxFluid=[0.0] * (nCell + 1), phiPart=[0.0] * nCell, vxPart=[0.0] * nCell,
                                    ids=list(range(n)), vFluctX=[0.0] * n, vFluctY=[0.0] * n, vFluctZ=[0.0] * n)


def floorEngine(engine):
    """(runner, floor): a PyRunner whose every step YADE's loop runs natively as the bridge floor of
    `engine`, stepped at least once: the state read of its group and a zero force on each body, in
    the parts and threads of the engine's own step. Keep `floor` while the runner steps."""
    stepper = _nativeStepper(engine, 'floorEngine')
    if not stepper.model.hasGrid:
        raise RuntimeError('floorEngine: step the engine first')
    runner = wrapper.PyRunner(command='pass', iterPeriod=1)
    return runner, bench.BenchFloorEngine(runner, stepper.bridge.impl, stepper.model)


def _nativeStepper(engine, what):
    """The engine's Stepper, once it has stepped with the native bridge."""
    stepper = stepperOf(engine)
    if stepper is None or stepper.bridge is None or stepper.bridge.name != 'native':
        raise RuntimeError(f'{what}: step the engine first, with the native bridge')
    return stepper


def setWholeGrid(engine):
    """Stores the fields on the whole grid instead of the occupied block (the reference the compact
    storage is measured against)."""
    bench.benchSetCompactStorage(stepperOf(engine).model, False)


def visitEveryCell(engine):
    """The binning and the level solve visit every stored cell instead of skipping the empty ones
    (the reference that skipping them is measured against)."""
    bench.benchSetSkipEmptyCells(stepperOf(engine).model, False)


class _Mallinfo2(ctypes.Structure):
    _fields_ = [(name, ctypes.c_size_t) for name in ('arena', 'ordblks', 'smblks', 'hblks', 'hblkhd', 'usmblks', 'fsmblks', 'uordblks',
                                                     'fordblks', 'keepcost')]


def heapInUse():
    """Bytes that malloc has handed out and not taken back (glibc's mallinfo2: the heap in use and
    the mapped blocks), C++ and Python alike."""
    libc = ctypes.CDLL(None)
    libc.mallinfo2.restype = _Mallinfo2
    info = libc.mallinfo2()
    return info.uordblks + info.hblkhd


def readStateThroughFunction(engine):
    """The native bridge of a stepped engine reads the state through getStateValuesFromIds only,
    never through the learned layout (the reference the layout read is measured against)."""
    bench.benchSetStateLayout(_nativeStepper(engine, 'readStateThroughFunction').bridge.impl, False)


def shiftStateLayout(engine, bytes):
    """Moves the native bridge's learned offset of positions by `bytes`, so that its next check of
    the layout fails (a test of the fall-back to getStateValuesFromIds)."""
    bench.benchShiftStateLayout(_nativeStepper(engine, 'shiftStateLayout').bridge.impl, bytes)


def storedBlock(engine):
    """(lower cell, upper cell) of the block of cells the engine stores."""
    return stepperOf(engine).model.storedBlock()


def mpiReducer(engine):
    """The reducer of the engine's last step under yade.mpy (its counts of collectives), None in a serial run."""
    mpi = stepperOf(engine).mpi
    return mpi.reducer if mpi else None


def haloValues(engine):
    """Values this rank sent in the halo exchanges of the last field update (under yade.mpy)."""
    return stepperOf(engine).model.haloValues()


class StepTimer:
    """Wall time spent in the engine's full steps (those that run Python, as under yade.mpy), where
    O.timingEnabled is not at hand."""

    def __init__(self, engine):
        self.seconds = 0.0
        stepper = stepperOf(engine)
        full = stepper.step

        def timed():
            start = time.perf_counter()
            full()
            self.seconds += time.perf_counter() - start
        stepper.step = timed  # the native step calls the stepper's step by name


class Table:
    """A benchmark's result table, printed as text and written as markdown (writeFragment). Cells
    are strings as they should appear."""

    def __init__(self, title, header):
        self.title, self.header, self.rows = title, tuple(header), []

    def add(self, *cells):
        self.rows.append(tuple(cells))

    def text(self):
        widths = [max(len(c) for c in column) for column in zip(self.header, *self.rows)]
        line = lambda cells: ' | '.join(f'{c:>{w}}' for c, w in zip(cells, widths))
        return '\n'.join(['', self.title, line(self.header)] + [line(row) for row in self.rows])

    def markdown(self):
        lines = [self.title, '', '| ' + ' | '.join(self.header) + ' |', '|' + '---|' * len(self.header)]
        lines += ['| ' + ' | '.join(row) + ' |' for row in self.rows]
        return '\n'.join(lines)


def machine():
    """'2 cores, <CPU model>': what the figures were measured on."""
    model = 'unknown CPU'
    try:
        with open('/proc/cpuinfo') as f:
            model = next((l.split(':', 1)[1].strip() for l in f if l.startswith('model name')), model)
    except OSError:
        pass
    return f'{os.cpu_count()} cores, {model}'


def writeFragment(path, command, tables, notes=()):
    """Writes the tables as a markdown fragment that doc/performance.md includes
    (scripts/make_performance.py), with the command and the machine that produced them."""
    parts = [t.markdown() for t in tables] + list(notes)
    parts.append(f'Produced by `{command}` on {datetime.date.today().isoformat()}, {machine()}.')
    with open(path, 'w') as f:
        f.write('\n\n'.join(parts) + '\n')


def tableOption(argv):
    """The path after --table in argv, or None."""
    return argv[argv.index('--table') + 1] if '--table' in argv else None


def spreadOf(values):
    """The spread of repeated measurements of one thing, largest less smallest: a difference within it
    cannot be told from the noise (inf with fewer than two)."""
    values = list(values)
    return max(values) - min(values) if len(values) > 1 else float('inf')


def aboveNoise(value, spread):
    """Whether a measured difference stands out of the noise. A negative one never does: nothing an
    engine does makes the step faster."""
    return value == value and value > spread
