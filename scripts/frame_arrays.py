"""A gridsph frame read back as ParaView reads it: the positions and every point array as NumPy
arrays, and the frames of a run's frames.pvd with their times. Shared by the scripts that draw or
measure frames (plot_frame.py, spheric2.py, still_water_walls.py) and the tests that check them.
Needs Debian's python3-vtk9 (/usr/bin/python3).
"""
import json
import os
import xml.etree.ElementTree as ET

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def read_frame(path):
    """{"Points": (n, 3) positions, name: array for each point array} of a .vtp, a .pvtp or a
    .hdf (VTKHDF) frame (read by VTK's vtkHDFReader, as ParaView reads it)."""
    if path.endswith(".hdf"):
        reader = vtk.vtkHDFReader()
    else:
        reader = vtk.vtkXMLPolyDataReader() if path.endswith(".vtp") else vtk.vtkXMLPPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    if poly.GetPoints() is None:
        raise SystemExit(f"{path}: no points read (not a gridsph frame?)")
    out = {"Points": vtk_to_numpy(poly.GetPoints().GetData())}
    pd = poly.GetPointData()
    for k in range(pd.GetNumberOfArrays()):
        out[pd.GetArrayName(k)] = vtk_to_numpy(pd.GetArray(k))
    return out


def run_frames(run):
    """[(t, path)] of the frames a run's frames.pvd (or, for HDF5 frames, its
    frames.hdf.series) lists, in time order."""
    series = os.path.join(run, "frames.hdf.series")
    if os.path.exists(series) and not os.path.exists(os.path.join(run, "frames.pvd")):
        with open(series) as f:
            return sorted((e["time"], os.path.join(run, e["name"])) for e in json.load(f)["files"])
    root = ET.parse(os.path.join(run, "frames.pvd")).getroot()
    sets = [(float(d.get("timestep")), os.path.join(run, d.get("file"))) for d in root.iter("DataSet")]
    return sorted(sets)
