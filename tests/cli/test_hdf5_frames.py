#!/usr/bin/python3
"""HDF5 frames ([output] format = "hdf5", io/vtkhdf_writer.hpp) read back by VTK's own vtkHDFReader.

- A short run of the default dam break in each format: every HDF5 frame holds every particle, and
  every chosen field equals the same run's vtp frame (positions in double, bit for bit); the
  fields not chosen are absent.
- position = "exact" in grid mode: GridOrigin + cell * CellSize + offset gives the positions the
  run holds, and Points is their rounding to double; "float" writes Float32 points.
- Compression: a smaller file, the same values.
- frames.hdf.series lists the frames with the times of the vtp run's frames.pvd; a run stopped
  and resumed lists each frame once.
- A run killed (SIGKILL) while it writes a frame: every frame the series lists, and every .hdf
  file in frames/, reads whole; the series parses; the half-written frame is a .tmp, never an
  .hdf; the run resumed from its checkpoint ends with the series and frames of an unkilled run.
- `gridsph convert` both ways: every value carried over; bad arguments exit 2.
- Bad [output] keys: exit 2 naming the key.

Run by ctest with GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set. Needs a build with HDF5
(libhdf5-openmpi-dev, which scripts/install_deps.sh installs).
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
sys.path.insert(0, os.path.join(SRC, "scripts"))
from frame_arrays import read_frame, run_frames  # noqa: E402

TMP = tempfile.mkdtemp(prefix="gridsph_hdf5_")
SHORT = ["--set", "time.t_end=0.03", "--set", "time.frame_every=2", "--threads", "1", "--quiet"]


def run(args):
    return subprocess.run([BIN] + args, capture_output=True, text=True)


def run_ok(out, extra):
    r = run(["run", "--out", out] + SHORT + extra)
    assert r.returncode == 0, r.stderr
    return out


def by_id(frame):
    order = np.argsort(frame["id"])
    return {k: v[order] for k, v in frame.items()}


def assert_same_frames(a_run, b_run, order=False):
    """Every frame of two runs (paired in their series' order) holds the same arrays, value for value
    (by id when `order`: a frame's particles come in its writer's order)."""
    fa, fb = run_frames(a_run), run_frames(b_run)
    assert [t for t, _ in fa] == [t for t, _ in fb], (fa, fb)
    for (_, a), (_, b) in zip(fa, fb):
        x, y = read_frame(a), read_frame(b)
        if order:
            x, y = by_id(x), by_id(y)
        assert sorted(x) == sorted(y), (b, sorted(x), sorted(y))
        for k in x:
            assert x[k].dtype == y[k].dtype and x[k].shape == y[k].shape, (b, k, x[k].dtype, y[k].dtype)
            assert (x[k] == y[k]).all(), f"{b}: {k} differs from {a}"


def hdf5(extra):
    return ["--set", "output.format=hdf5"] + extra


def test_every_field_equals_the_vtp_frame():
    vtp = run_ok(os.path.join(TMP, "vtp"), ["-p", "grid"])
    h5 = run_ok(os.path.join(TMP, "h5"), ["-p", "grid"] + hdf5([]))
    fb = run_frames(h5)
    assert len(fb) == 4 and all(p.endswith(".hdf") for _, p in fb), fb
    assert_same_frames(vtp, h5, order=True)


def grid_attributes(path):
    """GridOrigin and CellSize of a frame, read with HDF5's h5dump (hdf5-tools)."""
    r = subprocess.run(["h5dump", "-A", "-m", "%.17g", path], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    text = r.stdout

    def values(name):
        block = text[text.index(f'ATTRIBUTE "{name}"'):]
        block = block[block.index("DATA {") + 6:]
        data = block[:block.index("}")]
        return [float(v.split(":")[-1]) for v in data.replace("\n", " ").split(",") if v.strip()]

    return values("GridOrigin"), values("CellSize")[0]


def test_exact_positions_rebuild_the_run_positions():
    out = run_ok(os.path.join(TMP, "exact"), ["-p", "grid"] + hdf5(
        ["--set", 'output.fields=["density", "id"]', "--set", "output.position=exact"]))
    _, last = run_frames(out)[-1]
    f = read_frame(last)
    assert sorted(f) == ["Points", "cell", "density", "id", "offset"], sorted(f)
    assert f["cell"].dtype == np.int32 and f["offset"].dtype == np.float32
    origin, size = grid_attributes(last)
    rebuilt = np.array(origin) + f["cell"].astype(np.float64) * size + f["offset"].astype(np.float64)
    assert (rebuilt == f["Points"]).all(), np.abs(rebuilt - f["Points"]).max()
    # Points equal the vtp frame's (the same rounding to double).
    vtp = run_ok(os.path.join(TMP, "vtp_exact"), ["-p", "grid"])
    a = by_id(read_frame(run_frames(vtp)[-1][1]))
    assert (a["Points"] == by_id(f)["Points"]).all()
    flt = run_ok(os.path.join(TMP, "float"), ["-p", "grid"] + hdf5(["--set", "output.position=float"]))
    g = read_frame(run_frames(flt)[-1][1])
    assert g["Points"].dtype == np.float32
    assert (by_id(g)["Points"] == a["Points"].astype(np.float32)).all()


def test_compression_keeps_the_values():
    plain = run_ok(os.path.join(TMP, "plain"), hdf5([]))
    packed = run_ok(os.path.join(TMP, "packed"), hdf5(["--set", "output.compression=6"]))
    for (_, a), (_, b) in zip(run_frames(plain), run_frames(packed)):
        assert os.path.getsize(b) < 0.8 * os.path.getsize(a), (os.path.getsize(a), os.path.getsize(b))
    assert_same_frames(plain, packed)
    with open(os.path.join(packed, "case.toml")) as f:
        text = f.read()
    assert 'format = "hdf5"' in text and "compression = 6" in text, text


def test_resumed_run_lists_each_frame_once():
    ref = run_ok(os.path.join(TMP, "series_ref"), hdf5([]))
    out = os.path.join(TMP, "series_resumed")
    r = run(["run", "--out", out, "--max-steps", "40"] + SHORT + hdf5([]))
    assert r.returncode == 130, (r.returncode, r.stderr)
    r = run(["run", "--resume", out, "--quiet"])
    assert r.returncode == 0, r.stderr
    with open(os.path.join(ref, "frames.hdf.series")) as f:
        a = json.load(f)
    with open(os.path.join(out, "frames.hdf.series")) as f:
        b = json.load(f)
    assert a == b, (a, b)
    assert_same_frames(ref, out)


def kill_while_writing(args, run_dir, timeout=60):
    """Starts `gridsph run args` (its folder run_dir), polls run_dir/frames, once the run has
    written a checkpoint, until a frame is being written (its .tmp file exists) and kills the run
    with SIGKILL at once. True when the kill left the .tmp behind, so
    that it fell inside the write; False when the run got past the rename first or ended."""
    proc = subprocess.Popen([BIN] + args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    frames_dir = os.path.join(run_dir, "frames")
    checkpoint = os.path.join(run_dir, "checkpoint.bin")
    end = time.monotonic() + timeout
    try:
        while proc.poll() is None and time.monotonic() < end:
            try:
                names = os.listdir(frames_dir)
            except FileNotFoundError:
                continue
            tmp = [n for n in names if n.endswith(".tmp")]
            if tmp and os.path.exists(checkpoint):
                os.kill(proc.pid, signal.SIGKILL)
                proc.wait()
                return os.path.exists(os.path.join(frames_dir, tmp[0]))
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    return False


def test_killed_mid_write_leaves_every_earlier_frame_readable():
    # Every output time a frame, deflated at level 9 so that a write lasts long enough to be caught,
    # and a checkpoint every 20 ms to resume from.
    extra = ["--set", "time.t_end=0.06", "--set", "time.frame_every=1", "--set", "time.checkpoint_interval=0.02",
             "--set", "output.compression=9", "--threads", "1", "--quiet"]
    ref = os.path.join(TMP, "kill_ref")
    r = run(["run", "--out", ref] + extra + hdf5([]))
    assert r.returncode == 0, r.stderr
    out = os.path.join(TMP, "killed")
    frames = os.path.join(out, "frames")
    caught = False
    for attempt in range(20):
        if os.path.exists(out):
            subprocess.run(["rm", "-rf", out], check=True)
        if kill_while_writing(["run", "--out", out] + extra + hdf5([]), out):
            caught = True
            break
    assert caught, "20 tries never killed the run inside a frame write"
    with open(os.path.join(out, "frames.hdf.series")) as f:
        listed = [e["name"] for e in json.load(f)["files"]]
    names = sorted(os.listdir(frames))
    assert any(n.endswith(".tmp") for n in names), names
    whole = [n for n in names if n.endswith(".hdf")]
    assert len(whole) >= 2 and all("frames/" + n in listed or n == whole[-1] for n in whole), (listed, whole)
    n = len(read_frame(run_frames(ref)[0][1])["id"])
    for name in whole:
        f = read_frame(os.path.join(frames, name))
        assert len(f["id"]) == n and np.isfinite(f["Points"]).all(), name
    # The resumed run ends as the unkilled one did, the half-written frame replaced.
    r = run(["run", "--resume", out, "--quiet"])
    assert r.returncode == 0, r.stderr
    assert not any(n.endswith(".tmp") for n in os.listdir(frames)), os.listdir(frames)
    with open(os.path.join(ref, "frames.hdf.series")) as f:
        a = json.load(f)
    with open(os.path.join(out, "frames.hdf.series")) as f:
        b = json.load(f)
    assert a == b, (a, b)
    assert_same_frames(ref, out)


def test_convert_both_ways_keeps_every_value():
    vtp = run_ok(os.path.join(TMP, "conv_vtp"), ["-p", "grid"])
    h5 = run_ok(os.path.join(TMP, "conv_h5"), ["-p", "grid"] + hdf5([]))
    r = run(["convert", h5, "--to", "vtp"])  # beside the HDF5 frames
    assert r.returncode == 0 and "4 frames" in r.stdout, (r.returncode, r.stdout, r.stderr)
    back = os.path.join(TMP, "conv_back")
    r = run(["convert", vtp, "--to", "hdf5", "--out", back, "--compression", "3"])
    assert r.returncode == 0, r.stderr
    for converted in (h5, back):  # frames.pvd of h5/, frames.hdf.series of back/
        assert_same_frames(vtp, converted, order=True)
    for args, words in [(["convert", vtp, "--to", "xml"], ["--to", "xml"]),
                        (["convert", TMP, "--to", "vtp"], ["case.toml"]),
                        (["convert", vtp, "--to", "hdf5", "--compression", "12"], ["--compression"])]:
        r = run(args)
        assert r.returncode == 2 and all(w in r.stderr for w in words), (args, r.returncode, r.stderr)


def test_bad_output_keys_exit_2():
    for sets, words in [
        (["output.format=xml"], ["output.format", "vtp"]),
        (["output.format=hdf5", 'output.fields=["density", "colour"]'], ["output.fields", "colour"]),
        (["output.format=hdf5", 'output.fields=["id", "id"]'], ["output.fields", "twice"]),
        (["output.format=hdf5", "output.compression=10"], ["output.compression", "[0, 9]"]),
        (["output.position=exact"], ["output.format", "hdf5"]),
    ]:
        args = ["run", "--out", os.path.join(TMP, "bad"), "--overwrite", "--quiet"]
        for s in sets:
            args += ["--set", s]
        r = run(args)
        assert r.returncode == 2, (sets, r.returncode, r.stderr)
        for w in words:
            assert w in r.stderr, (w, r.stderr)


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
