"""VTK output: .vti files read back through VTK's reader with the same arrays; a .pvd series."""
import xml.etree.ElementTree as ET

import numpy as np

from simplifiedfluid.output.vtk import readImageData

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


def readParticles(path):
    """(positions, radii) of a VTKRecorder's spheres file."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    reader = vtkXMLUnstructuredGridReader()
    reader.SetFileName(path)
    reader.Update()
    grid = reader.GetOutput()
    return vtk_to_numpy(grid.GetPoints().GetData()).astype(float), vtk_to_numpy(grid.GetPointData().GetArray('radii')).astype(float)


def centroidFractions(positions, radii, origin, spacing, shape):
    """The volume fraction of centroid binning, from positions and radii."""
    fractions = np.zeros(shape)
    cells = np.floor((positions - np.asarray(origin)) / np.asarray(spacing)).astype(int)
    for (i, j, k), r in zip(cells, radii):
        if all(0 <= c < n for c, n in zip((i, j, k), shape)):
            fractions[i, j, k] += 4 / 3 * np.pi * r ** 3
    return fractions / np.prod(spacing)


def test_the_fields_join_a_vtk_recorders_series(O, tmp_path):
    """With a VTKRecorder in O.engines, the fields are written at each of its outputs under its
    fileName, and <fileName>series.pvd lists per output time both its spheres file and the fields'
    file. Read back, the fields are those of the very positions the recorder wrote; the steps in
    between stay native."""
    from yade import wrapper
    import simplifiedfluid as sf
    ids = randomCloud(O, 300, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)), speed=0.1, seed=3)
    prefix = str(tmp_path / 'scene-')
    recorder = wrapper.VTKRecorder(iterPeriod=5, fileName=prefix, recorders=['spheres'])
    O.engines = standardEngines(wrapper.PyRunner(command='pass')) + [recorder]
    fluid = sf.enable_simplified_fluid_model('Schiller_Naumann fluid_viscosity 1e-6 fluid_density 1000 region water '
                                             'cell_size_relative 2', regions={'water': ((0, 0, 0), (0.2, 0.2, 0.4))}, insert=True)
    O.dt = 1e-3
    O.run(12, True)  # the recorder writes at iterations 0, 5 and 10; the fields follow at the next step
    collection = ET.parse(prefix + 'series.pvd').getroot().find('Collection')
    sets = [(float(d.get('timestep')), d.get('part'), d.get('file')) for d in collection.findall('DataSet')]
    assert [s[1:] for s in sets] == [(part, f'scene-{kind}.{k}.{ext}') for k in (0, 5, 10)
                                     for part, kind, ext in (('0', 'spheres', 'vtu'), ('1', 'fluid', 'vti'))]
    assert np.allclose([s[0] for s in sets], np.repeat([0, 5e-3, 1e-2], 2), rtol=1e-12, atol=0)  # the recorder's times
    for k in (0, 5, 10):
        positions, radii = readParticles(prefix + f'spheres.{k}.vtu')
        assert len(positions) == len(ids)
        origin, spacing, shape, arrays = readImageData(prefix + f'fluid.{k}.vti')
        assert shape == fluid.gridShape
        assert np.abs(arrays['volumeFraction'] - centroidFractions(positions, radii, origin, spacing, shape)).max() < 1e-5
        assert arrays['volumeFraction'].max() > 0.01
    assert fluid.stepMode == 'native' and fluid.stepReasons['native'] >= 5, fluid.stepReasons['native']


def test_without_a_recorder_or_vtk_period_nothing_is_written(O, tmp_path, monkeypatch):
    from yade import wrapper
    monkeypatch.chdir(tmp_path)
    randomCloud(O, 50, ((0.01, 0.01, 0.01), (0.19, 0.19, 0.39)))
    recorder = wrapper.VTKRecorder(iterPeriod=2, fileName=str(tmp_path / 'off-'), recorders=['spheres'])
    O.engines = standardEngines(cloudEngine(followRecorder=False)) + [recorder]
    O.dt = 1e-3
    O.run(5, True)
    assert sorted(p.name for p in tmp_path.iterdir()) == ['off-spheres.0.vtu', 'off-spheres.2.vtu', 'off-spheres.4.vtu']
    O.engines = standardEngines(cloudEngine())
    O.run(5, True)
    assert len(list(tmp_path.iterdir())) == 3
