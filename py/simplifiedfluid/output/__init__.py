"""What the engine writes and reports of its fields: VTK files (vtk.py), the series written with
each output of a VTKRecorder (recorders.py) or every vtkPeriod steps (writer.py), and the level
profiles and scalars a user plots (monitoring.py)."""
