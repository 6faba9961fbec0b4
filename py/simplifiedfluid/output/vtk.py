"""VTK output: one ImageData (.vti) file per output step, written by VTK's own XML writer, and a
.pvd collection that ParaView opens as a time series."""
import os
import xml.etree.ElementTree as ET

import numpy as np

__all__ = ['writeImageData', 'readImageData', 'PvdCollection']


def writeImageData(path, origin, spacing, shape, cellArrays):
    """cellArrays: name -> numpy array of shape `shape` (scalars) or shape + (3,) (vectors), C order."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOXML import vtkXMLImageDataWriter

    image = vtkImageData()
    image.SetDimensions(*(n + 1 for n in shape))  # points; the fields live on cells
    image.SetOrigin(*origin)
    image.SetSpacing(*spacing)
    for name, values in cellArrays.items():
        values = np.asarray(values, dtype=np.float64)
        components = values.shape[3] if values.ndim == 4 else 1
        # VTK runs x fastest; the engine's arrays are C order (z fastest).
        flat = values.reshape(tuple(shape) + (components,)).transpose(2, 1, 0, 3).reshape(-1, components)
        array = numpy_to_vtk(np.ascontiguousarray(flat), deep=True)
        array.SetName(name)
        image.GetCellData().AddArray(array)
    writer = vtkXMLImageDataWriter()
    writer.SetFileName(path)
    writer.SetInputData(image)
    if writer.Write() != 1:
        raise OSError(f"writeVTK: VTK could not write {path!r}")


def readImageData(path):
    """(origin, spacing, shape, {name: array in the engine's C-order layout})."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLImageDataReader

    reader = vtkXMLImageDataReader()
    reader.SetFileName(path)
    reader.Update()
    image = reader.GetOutput()
    shape = tuple(n - 1 for n in image.GetDimensions())
    arrays = {}
    data = image.GetCellData()
    for i in range(data.GetNumberOfArrays()):
        flat = vtk_to_numpy(data.GetArray(i))
        components = 1 if flat.ndim == 1 else flat.shape[1]
        values = flat.reshape(shape[2], shape[1], shape[0], components).transpose(2, 1, 0, 3)
        arrays[data.GetArrayName(i)] = values[..., 0] if components == 1 else values
    return image.GetOrigin(), image.GetSpacing(), shape, arrays


class PvdCollection:
    """A ParaView collection file: per time, one or more files (parts of that time). It is rewritten
    after every addition. An existing file's entries before `since` are kept, so that a run continued
    from a saved scene extends the series it started; later ones are replaced."""

    def __init__(self, path, since=None):
        self.path, self.entries = path, []
        if since is not None and os.path.exists(path):
            try:
                kept = ET.parse(path).getroot().iter('DataSet')
                self.entries = [(float(d.get('timestep')), d.get('file')) for d in kept if float(d.get('timestep')) < since]
            except (ET.ParseError, TypeError, ValueError):
                self.entries = []  # not a collection this engine can extend: started anew

    def add(self, time, *datasetPaths):
        folder = os.path.dirname(os.path.abspath(self.path))
        self.entries += [(time, os.path.relpath(p, folder)) for p in datasetPaths]
        root = ET.Element('VTKFile', type='Collection', version='0.1')
        collection = ET.SubElement(root, 'Collection')
        parts = {}
        for t, f in self.entries:
            part = parts[t] = parts.get(t, -1) + 1
            ET.SubElement(collection, 'DataSet', timestep=repr(t), group='', part=str(part), file=f)
        ET.ElementTree(root).write(self.path, xml_declaration=True, encoding='utf-8')
