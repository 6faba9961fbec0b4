"""The engine's VTK series: every vtkPeriod steps into vtkPrefix's .pvd collection, and beside each
new output of a VTKRecorder in O.engines (recorders.py)."""
from yade import wrapper

from .recorders import RecorderSeries
from .vtk import PvdCollection

__all__ = ['FieldWriter']


class FieldWriter:
    """write(path): writes the engine's current fields to one .vti file (SimplifiedFluidEngine.writeVTK)."""

    def __init__(self):
        self.pvd = None
        self.series = {}  # VTKRecorder.fileName -> RecorderSeries

    def writeSeriesStep(self, O, prefix, write):
        if self.pvd is None or self.pvd.path != prefix + '.pvd':
            self.pvd = PvdCollection(prefix + '.pvd')
        path = f"{prefix}{O.iter:08d}.vti"
        write(path)
        self.pvd.add(O.time, path)

    def followRecorders(self, O, enabled, write):
        """At each new output of a VTKRecorder: the fields of this step, computed from the positions the
        recorder wrote (it runs after NewtonIntegrator, in the step before), beside its files. Returns
        the recorders followed (none unless enabled)."""
        if not enabled:
            return []
        recorders = [e for e in O.engines if isinstance(e, wrapper.VTKRecorder)]
        for recorder in recorders:
            series = self.series.get(recorder.fileName)
            if series is None:
                series = self.series[recorder.fileName] = RecorderSeries(recorder, O.iter, O.time)
            iteration = series.newOutput(recorder)
            if iteration is not None:
                path = series.fieldPath(iteration)
                write(path)
                series.add(recorder, iteration, path)
        return recorders
