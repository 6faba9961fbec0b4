"""The engine's fields beside a VTKRecorder's output: at each output of the recorder, the fields are
written under the recorder's fileName, as <fileName>fluid.<iter>.vti, and <fileName>series.pvd lists
per output time the recorder's files and the fields' file, which ParaView opens as one time series
of particles and fields.

VTKRecorder is a PeriodicEngine: nDone counts its outputs and iterLast, virtLast hold the last one's
iteration and time. Its files of iteration k are named <fileName><kind>.<k>.<ext> (spheres, facets,
intrs, ...), or <fileName><k>.vtm with multiblock."""
import os
import re

from .vtk import PvdCollection

__all__ = ['RecorderSeries', 'nextPythonStep']

FIELD_KIND = 'fluid'


class RecorderSeries:
    """The series of one recorder (one fileName). An output is new when nDone grew since it was last
    looked at; one in the iteration the series starts in (or the one before) counts as new too."""

    def __init__(self, recorder, iteration, time):
        self.prefix = recorder.fileName
        recent = recorder.nDone > 0 and recorder.iterLast in (iteration, iteration - 1)
        self.seen = recorder.nDone - (1 if recent else 0)
        self.pvd = PvdCollection(self.prefix + 'series.pvd', since=min(time, recorder.virtLast) if recent else time)

    def newOutput(self, recorder):
        """The iteration of the recorder's output not yet followed, or None."""
        if recorder.nDone == self.seen:
            return None
        self.seen = recorder.nDone
        return recorder.iterLast

    def fieldPath(self, iteration):
        return f"{self.prefix}{FIELD_KIND}.{iteration}.vti"

    def recorderFiles(self, iteration):
        """The files the recorder wrote at iteration, found in its folder by its naming."""
        folder, base = os.path.split(self.prefix)
        pattern = re.compile(re.escape(base) + r'(?:([A-Za-z]+)\.)?' + str(iteration) + r'\.vt[a-z]+')
        names = sorted(n for n in os.listdir(folder or '.') if (m := pattern.fullmatch(n)) and m.group(1) != FIELD_KIND)
        return [os.path.join(folder, n) for n in names]

    def add(self, recorder, iteration, fieldPath):
        self.pvd.add(recorder.virtLast, *self.recorderFiles(iteration), fieldPath)


def nextPythonStep(recorders, iteration):
    """The first iteration after `iteration` at which a recorder may write, so that the engine's
    step there, or at the one after, runs in Python and sees the output: a recorder on iterPeriod
    writes at iterLast + iterPeriod; one on time (virtPeriod, realPeriod) or not yet started may
    write at any step. None when no recorder will write again."""
    steps = []
    for r in recorders:
        if r.dead or 0 <= r.nDo <= r.nDone:
            continue
        if r.virtPeriod > 0 or r.realPeriod > 0 or (r.nDone == 0 and r.initRun) or r.iterPeriod <= 0:
            steps.append(iteration + 1)
        else:
            steps.append(max(r.iterLast + r.iterPeriod, iteration + 1))
    return min(steps, default=None)
