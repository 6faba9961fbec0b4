"""VTK output: .vti files read back through VTK's reader with the same arrays; a .pvd series."""
import xml.etree.ElementTree as ET

import numpy as np

from simplifiedfluid.vtkoutput import readImageData

from scenes import cloudEngine, randomCloud, standardEngines


def test_vti_reads_back_with_the_same_arrays(O, tmp_path):
    randomCloud(O, 300, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.1)
    fluid = cloudEngine(regionMotion=(0.001, 0.002, 0.003))
    O.engines = standardEngines(fluid)
    O.dt = 1e-3
    O.run(3, True)
    path = str(tmp_path / 'field.vti')
    fluid.writeVTK(path)
    origin, spacing, shape, arrays = readImageData(path)
    assert shape == fluid.gridShape
    assert np.allclose(origin, tuple(fluid.gridOrigin), rtol=0, atol=1e-15)
    assert np.allclose(spacing, tuple(fluid.cellSize), rtol=1e-15)
    for name in ('volumeFraction', 'particleVelocity', 'fluidVelocity', 'effectiveVolume'):
        assert np.array_equal(arrays[name], getattr(fluid, name)), name
    assert np.any(arrays['volumeFraction'] > 0)


def test_vtk_period_writes_a_pvd_series(O, tmp_path):
    randomCloud(O, 50, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    prefix = str(tmp_path / 'run')
    fluid = cloudEngine(vtkPeriod=2, vtkPrefix=prefix)
    O.engines = standardEngines(fluid)
    O.dt = 1e-3
    O.run(5, True)
    collection = ET.parse(prefix + '.pvd').getroot()
    assert collection.get('type') == 'Collection'
    sets = collection.find('Collection').findall('DataSet')
    assert [d.get('file') for d in sets] == ['run00000000.vti', 'run00000002.vti', 'run00000004.vti']
    assert [float(d.get('timestep')) for d in sets] == [0.0, 2e-3, 4e-3]
    for d in sets:
        assert readImageData(str(tmp_path / d.get('file')))[2] == fluid.gridShape
