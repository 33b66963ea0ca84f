#!/usr/bin/python3
"""Read gridsph frames back the way ParaView does and print one JSON summary on stdout.

Usage: /usr/bin/python3 scripts/vtk_readback.py FILE.vtp|FILE.pvd [...]

Each .vtp is read with vtk's vtkXMLPolyDataReader; a .pvd is parsed as XML and every frame it
lists is read the same way (file names relative to the .pvd's folder). Output:
  {"files": [{"path", "time" (from the .pvd, else null), "n_points", "n_verts",
              "arrays": {name: {"components", "type", "min": [per comp], "max": [per comp]}}}],
   "pvd": {path: [times...]}}
"Points" appears among the arrays (the positions). Exits 1, with the message on stderr, if a
file is missing or vtk reports an error reading it. Needs Debian's python3-vtk9.
"""
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

import vtk


class _Errors:
    """Collects vtk ErrorEvents: the XML readers report problems this way, not by raising."""

    def __init__(self):
        self.messages = []

    def __call__(self, obj, event, *args):
        self.messages.append(f"{obj.GetClassName()}: {event}")


def _num(x):
    return None if math.isnan(x) else x  # JSON has no NaN


def _array_summary(arr):
    comps = arr.GetNumberOfComponents()
    n = arr.GetNumberOfTuples()
    mins, maxs = [], []
    for c in range(comps):
        if n:
            lo, hi = arr.GetRange(c)
            mins.append(_num(lo))
            maxs.append(_num(hi))
        else:
            mins.append(None)
            maxs.append(None)
    return {"components": comps, "type": arr.GetDataTypeAsString(), "n_tuples": n, "min": mins, "max": maxs}


def read_vtp(path, time=None):
    if not os.path.isfile(path):
        raise RuntimeError(f"missing file {path}")
    errors = _Errors()
    reader = vtk.vtkXMLPolyDataReader()
    reader.AddObserver("ErrorEvent", errors)
    reader.SetFileName(path)
    reader.Update()
    if errors.messages or reader.GetErrorCode():
        raise RuntimeError(f"vtk could not read {path}: {errors.messages or reader.GetErrorCode()}")
    poly = reader.GetOutput()
    arrays = {}
    pts = poly.GetPoints()
    if pts is not None:
        arrays["Points"] = _array_summary(pts.GetData())
    pd = poly.GetPointData()
    for i in range(pd.GetNumberOfArrays()):
        arr = pd.GetAbstractArray(i)
        arrays[arr.GetName()] = _array_summary(arr)
    return {"path": path, "time": time, "n_points": poly.GetNumberOfPoints(),
            "n_verts": poly.GetNumberOfVerts(), "arrays": arrays}


def read_pvd(path):
    root = ET.parse(path).getroot()
    if root.get("type") != "Collection":
        raise RuntimeError(f"{path} is not a VTK Collection")
    base = os.path.dirname(os.path.abspath(path))
    frames = []
    for ds in root.iter("DataSet"):
        frames.append((float(ds.get("timestep")), os.path.join(base, ds.get("file"))))
    return frames


def main(argv):
    if len(argv) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    out = {"files": [], "pvd": {}}
    try:
        for path in argv[1:]:
            if path.endswith(".pvd"):
                frames = read_pvd(path)
                out["pvd"][path] = [t for t, _ in frames]
                out["files"].extend(read_vtp(f, t) for t, f in frames)
            else:
                out["files"].append(read_vtp(path))
    except (RuntimeError, ET.ParseError, OSError, TypeError, ValueError) as e:
        print(f"vtk_readback: {e}", file=sys.stderr)
        return 1
    json.dump(out, sys.stdout)
    print()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
