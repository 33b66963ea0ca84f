#!/usr/bin/python3
"""End-to-end tests of `gridsph run`: the program as a user runs it.

- a run's frame read back with python3-vtk9 (as ParaView would) matches run.json and gauges.csv;
- an interrupted run (--max-steps, and a real SIGINT) resumed with --resume gives bit-identical
  frames and gauges to an uninterrupted run;
- bad input exits with code 2 and a message naming file, key and value; --backend cuda without
  a device fails cleanly; --help and --version work.
Run by ctest with GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set; prints 'N passed, M failed'.
"""
import csv
import filecmp
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
READBACK = os.path.join(SRC, "scripts", "vtk_readback.py")
TMP = tempfile.mkdtemp(prefix="gridsph_cli_")
# A short dam break: 0.04 s with outputs every 0.005 s, a frame at each.
SHORT = ["--set", "time.t_end=0.04", "--set", "time.output_interval=0.005", "--set", "time.frame_every=1",
         "--threads", "1", "--quiet"]


def run(args, **kw):
    return subprocess.run([BIN] + args, capture_output=True, text=True, **kw)


def test_frame_reads_back_in_vtk():
    out = os.path.join(TMP, "frame")
    r = run(["run", "--out", out] + SHORT)
    assert r.returncode == 0, r.stderr
    info = json.load(open(os.path.join(out, "run.json")))
    assert info["status"] == "completed" and info["particles_lost"] == 0
    n = info["particles"]["fluid"] + info["particles"]["boundary"]
    rb = subprocess.run(["/usr/bin/python3", READBACK, os.path.join(out, "frames.pvd")],
                        capture_output=True, text=True)
    assert rb.returncode == 0, rb.stderr
    data = json.loads(rb.stdout)
    files = data["files"]
    assert len(files) == 9, len(files)  # t = 0, 0.005, ..., 0.04
    times = [f["time"] for f in files]
    assert abs(times[-1] - 0.04) < 1e-15 and times[0] == 0.0, times
    last = files[-1]
    assert last["n_points"] == n, (last["n_points"], n)
    for name in ("velocity", "density", "pressure", "type", "id", "speed", "Points"):
        assert name in last["arrays"], name
    # the front in gauges.csv is the largest x among (non-stray) fluid particles: the frame's
    # fluid extent cannot be smaller than it
    rows = list(csv.DictReader(open(os.path.join(out, "gauges.csv"))))
    assert len(rows) == 9
    assert float(rows[-1]["t"]) == 0.04
    x_front = float(rows[-1]["x_front"])
    half_dx = 0.5 * 0.05715 / 32  # x_front is a particle centre plus half a spacing
    assert last["arrays"]["Points"]["max"][0] >= x_front - half_dx - 1e-12
    assert last["arrays"]["type"]["max"][0] == 1 and last["arrays"]["type"]["min"][0] == 0
    dens = last["arrays"]["density"]
    # free-surface particles have a kernel deficit (summation density), the bulk sits near rho0
    assert 300 < dens["min"][0] < 1000 < dens["max"][0] < 1100, dens


def compare_runs(a, b):
    """Frames at every output time and gauges.csv must be byte-identical."""
    assert filecmp.cmp(os.path.join(a, "gauges.csv"), os.path.join(b, "gauges.csv"), shallow=False), "gauges differ"
    fa = sorted(f for f in os.listdir(os.path.join(a, "frames")) if f.startswith("frame_"))
    fb = sorted(f for f in os.listdir(os.path.join(b, "frames")) if f.startswith("frame_"))
    assert fa == fb and len(fa) == 9, (fa, fb)
    for f in fa:
        assert filecmp.cmp(os.path.join(a, "frames", f), os.path.join(b, "frames", f), shallow=False), f


def test_resume_after_max_steps_is_bit_identical():
    ref = os.path.join(TMP, "ref")
    assert run(["run", "--out", ref] + SHORT).returncode == 0
    for prec in ("double", "grid"):
        ref_p = os.path.join(TMP, "ref_" + prec)
        assert run(["run", "--out", ref_p, "--precision", prec] + SHORT).returncode == 0
        part = os.path.join(TMP, "part_" + prec)
        r = run(["run", "--out", part, "--precision", prec, "--max-steps", "333"] + SHORT)
        assert r.returncode == 130, (r.returncode, r.stderr)
        info = json.load(open(os.path.join(part, "run.json")))
        assert info["status"] == "interrupted" and info["steps"] == 333
        assert os.path.exists(os.path.join(part, "checkpoint.bin"))
        assert any(f.startswith("last_step_") for f in os.listdir(os.path.join(part, "frames")))
        r = run(["run", "--resume", part, "--quiet"])
        assert r.returncode == 0, r.stderr
        compare_runs(ref_p, part)


def test_modern_scheme_resume_after_max_steps_is_bit_identical():
    """The modern scheme (continuity density, symplectic) through the program: case.toml keeps the
    [scheme] table, and a run stopped and resumed gives the same bytes as one run straight."""
    modern = SHORT + ["--set", "scheme.preset=modern"]
    for prec in ("double", "grid"):
        ref_p = os.path.join(TMP, "modern_ref_" + prec)
        assert run(["run", "--out", ref_p, "--precision", prec] + modern).returncode == 0
        info = json.load(open(os.path.join(ref_p, "run.json")))
        assert info["scheme"].startswith("modern: wendland_c2, continuity + fourtakas"), info["scheme"]
        assert 'preset = "modern"' in open(os.path.join(ref_p, "case.toml")).read()
        part = os.path.join(TMP, "modern_part_" + prec)
        r = run(["run", "--out", part, "--precision", prec, "--max-steps", "211"] + modern)
        assert r.returncode == 130, (r.returncode, r.stderr)
        r = run(["run", "--resume", part, "--quiet"])
        assert r.returncode == 0, r.stderr
        compare_runs(ref_p, part)


def test_sigint_then_resume_is_bit_identical():
    ref = os.path.join(TMP, "ref_sig")
    assert run(["run", "--out", ref] + SHORT).returncode == 0
    part = os.path.join(TMP, "part_sig")
    p = subprocess.Popen([BIN, "run", "--out", part] + SHORT, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # wait until the run has written its first outputs, then interrupt it
    deadline = time.time() + 60
    while time.time() < deadline and not os.path.exists(os.path.join(part, "gauges.csv")):
        time.sleep(0.01)
    time.sleep(0.2)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=120)
    if p.returncode == 0:  # the run was faster than the signal: nothing to test here
        print("note: run finished before SIGINT arrived")
        return
    assert p.returncode == 130, p.returncode
    info = json.load(open(os.path.join(part, "run.json")))
    assert info["status"] == "interrupted", info["status"]
    r = run(["run", "--resume", part, "--quiet"])
    assert r.returncode == 0, r.stderr
    compare_runs(ref, part)


def test_bad_input_exit_code_2():
    bad = os.path.join(TMP, "bad.toml")
    with open(os.path.join(SRC, "cases", "dam_break_2d.toml")) as f:
        text = f.read()
    with open(bad, "w") as f:
        f.write(text.replace("\ndx = ", "\ndx = -", 1))
    r = run(["run", bad, "--out", os.path.join(TMP, "bad_out")])
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "bad.toml" in r.stderr and "resolution.dx" in r.stderr, r.stderr
    r = run(["check", os.path.join(SRC, "cases", "dam_break_2d.toml"), "--set", "resolution.dxx=1"])
    assert r.returncode == 2 and "dxx" in r.stderr, r.stderr
    r = run(["run", "--precision", "quad", "--out", os.path.join(TMP, "bad_out2")])
    assert r.returncode == 2 and "quad" in r.stderr, r.stderr
    # an existing output folder is not overwritten without --overwrite, and stays intact
    out = os.path.join(TMP, "frame")
    before = sorted(os.listdir(out))
    r = run(["run", "--out", out] + SHORT)
    assert r.returncode == 2 and "--overwrite" in r.stderr, r.stderr
    assert sorted(os.listdir(out)) == before


def test_cuda_backend_without_device():
    r = run(["run", "--backend", "cuda", "--out", os.path.join(TMP, "cuda")] + SHORT)
    if r.returncode == 0:
        print("note: a CUDA device is present; the no-device path is not exercised")
        return
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "cuda" in r.stderr.lower(), r.stderr
    assert "Segmentation" not in r.stderr


def test_help_and_version():
    r = run(["--version"])
    assert r.returncode == 0 and "gridsph" in r.stdout
    for cmd in ("run", "check", "compare", "bench"):
        r = run([cmd, "--help"])
        assert r.returncode == 0 and "--" in r.stdout, cmd
    r = run(["check"])
    assert r.returncode == 0 and "particles" in r.stdout, r.stdout


def test_check_writes_the_wall_normals_for_paraview():
    # the default dam break's tank: every wall particle's normal points from it to the tank's inner
    # box (a unit vector, its length the distance), read back as ParaView would
    out = os.path.join(TMP, "normals.vtp")
    r = run(["check", "--normals", out, "--set", 'scheme.walls="mdbc"', "--set", 'scheme.preset="modern"'])
    assert r.returncode == 0, r.stderr
    assert "normals" in r.stdout, r.stdout
    import vtk  # python3-vtk9
    from vtk.util.numpy_support import vtk_to_numpy
    rd = vtk.vtkXMLPolyDataReader()
    rd.SetFileName(out)
    rd.Update()
    poly = rd.GetOutput()
    pd = poly.GetPointData()
    n = poly.GetNumberOfPoints()
    assert n > 100, n
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    normal = vtk_to_numpy(pd.GetArray("normal"))
    unit = vtk_to_numpy(pd.GetArray("unit_normal"))
    dist = vtk_to_numpy(pd.GetArray("distance"))
    import numpy as np
    assert np.allclose(np.linalg.norm(unit, axis=1), 1.0), "every wall particle has a unit normal"
    assert np.allclose(np.linalg.norm(normal, axis=1), dist)
    bottom = (pts[:, 1] < 0) & (pts[:, 0] > 0.01) & (pts[:, 0] < 0.2)
    assert bottom.sum() > 10 and np.allclose(unit[bottom], [0, 1, 0]), "the floor's normals point up"
    # the ghost node x + 2 n of the first floor layer lies dx/2 above the floor, in the water
    first = bottom & (dist < 0.5 * 0.05715 / 32 * 1.01)
    assert first.sum() > 10 and np.allclose((pts + 2 * normal)[first, 1], 0.5 * 0.05715 / 32)


def test_periodic_channel_shows_every_particle_inside_with_its_id():
    # a 45 degree slope: within 1000 steps the layer moves a few cells, across the wrap at x = 0.2
    case = os.path.join(SRC, "cases", "periodic_channel_2d.toml")
    r = run(["check", case])
    assert r.returncode == 0 and "periodic    x (30 cells)" in r.stdout, r.stdout
    out = os.path.join(TMP, "periodic")
    r = run(["run", case, "--out", out, "--quiet", "--max-steps", "1000", "--set", "physics.gravity=[9.81,-9.81]"])
    assert r.returncode == 130, r.stderr  # --max-steps stops as an interruption does
    import vtk  # python3-vtk9
    from vtk.util.numpy_support import vtk_to_numpy
    import numpy as np
    def x_by_id(frame):
        rd = vtk.vtkXMLPolyDataReader()
        rd.SetFileName(frame)
        rd.Update()
        poly = rd.GetOutput()
        ids = vtk_to_numpy(poly.GetPointData().GetArray("id"))
        fluid = ids < 1600  # fluid ids 0 .. 1599, the floor's after them
        assert fluid.sum() == 1600 and len(set(ids[fluid].tolist())) == 1600, "fluid ids lost or repeated"
        x = vtk_to_numpy(poly.GetPoints().GetData())[fluid, 0]
        return x[np.argsort(ids[fluid])]
    first = x_by_id(os.path.join(out, "frames", "frame_000000.vtp"))
    last = x_by_id(sorted(glob.glob(os.path.join(out, "frames", "last_step_*.vtp")))[-1])
    assert (last >= 0).all() and (last < 0.2).all(), "a particle is shown outside the box"
    assert (last < first - 0.1).sum() > 10, "no particle crossed the wrap (re-entered at x = 0)"
    assert "periodic = [true, false]" in open(os.path.join(out, "case.toml")).read()


def needs_missing_assimp(case):
    """A mesh case ([[geometry]]) that this build cannot read: gridsph was built without Assimp."""
    path = os.path.join(SRC, "cases", case)
    if "[[geometry]]" not in open(path).read():
        return False
    r = run(["check", path])
    return r.returncode == 2 and "built without Assimp" in r.stderr


def test_every_shipped_case_runs():
    """Each shipped case runs a few milliseconds of simulated time and completes."""
    for case in sorted(os.listdir(os.path.join(SRC, "cases"))):
        if not case.endswith(".toml") or needs_missing_assimp(case):
            continue
        out = os.path.join(TMP, "case_" + case[:-5])
        r = run(["run", os.path.join(SRC, "cases", case), "--out", out, "--t-end", "0.004", "--quiet"])
        assert r.returncode == 0, (case, r.stderr)
        info = json.load(open(os.path.join(out, "run.json")))
        assert info["status"] == "completed" and info["steps"] > 0, (case, info["status"])


def test_every_shipped_case_checks():
    for case in sorted(os.listdir(os.path.join(SRC, "cases"))):
        if case.endswith(".toml") and not needs_missing_assimp(case):
            r = run(["check", os.path.join(SRC, "cases", case)])
            assert r.returncode == 0, (case, r.stderr)


if __name__ == "__main__":
    passed = failed = 0
    for name, fn in list(globals().items()):
        if name.startswith("test_") and callable(fn):
            try:
                fn()
                passed += 1
                print(f"ok   {name}")
            except Exception:
                failed += 1
                print(f"FAIL {name}")
                traceback.print_exc()
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
