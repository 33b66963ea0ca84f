"""Open a gridsph run's frames in ParaView itself, without a window, and print what it read: the
reader ParaView chose, the time steps and, at the last one, the points and point arrays.

    pvpython scripts/paraview_open.py RUN/frames.hdf.series    (or RUN/frames.pvd)

pvpython is ParaView's Python (Debian 12: apt-get install paraview python3-paraview, ParaView
5.11). Not run in CI (ParaView is a large install the tests do not need; VTK's own readers check
every frame there, tests/cli/test_hdf5_frames.py). docs/performance.md says what it printed.
"""
import sys

from paraview import servermanager
from paraview.simple import OpenDataFile

if len(sys.argv) != 2:
    sys.exit(__doc__)
src = OpenDataFile(sys.argv[1])
if src is None:
    sys.exit(f"{sys.argv[1]}: ParaView has no reader for it")
times = list(src.TimestepValues) or [0.0]
print("reader:", src.GetXMLName())
print("time steps:", len(times), "from", times[0], "to", times[-1])
src.UpdatePipeline(times[-1])
data = servermanager.Fetch(src)
pd = data.GetPointData()
print("points:", data.GetNumberOfPoints())
print("point arrays:", sorted(pd.GetArrayName(k) for k in range(pd.GetNumberOfArrays())))
