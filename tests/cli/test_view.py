#!/usr/bin/python3
"""End-to-end tests of the view (issue 15): `gridsph run --view` and `gridsph view`.

Each test that needs a display starts its own Xvfb (a free display number, 1280x1024x24) with
Mesa's software renderer (LIBGL_ALWAYS_SOFTWARE=1) and stops it at the end. Checks:
- `run --view` of the default 2D dam break for 50 steps, with a screenshot taken by the program
  itself (--view-screenshot): the pixels where the water column stands are coloured with the
  colour map, those well above it are background (the framing is the documented one of
  src/view/camera.hpp, computed here from the first frame's bounding box);
- `view --screenshot` of a finished run at a frame's time matches an independent rendering of
  the same frame (read with python3-vtk9, drawn with numpy by the rules of colormap.hpp and
  renderer.hpp) within a small tolerance, and two renderings are identical;
- `--view` without a display stops with exit 2 and a message before anything is written;
- `view --screenshot` with neither DISPLAY nor WAYLAND_DISPLAY set draws through EGL with no
  window, and gives the same pixels as the invisible window under Xvfb;
- gauges.csv and the frames of runs with and without --view are byte-identical;
- a compare folder can be coloured by the distance to double;
- the keys, sent with xdotool: space pauses (two screenshots with 'p' show the same step), 's'
  lets one step through, 'q' stops the run as SIGINT does (exit 130, a resumable checkpoint).
A gridsph built without the view fails these tests (CI installs GLFW): they never skip.
Run by ctest with GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set; prints 'N passed, M failed'.
"""
import contextlib
import filecmp
import json
import math
import os
import select
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import traceback

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
EMU = os.environ.get("GRIDSPH_EMULATED_BIN", "")  # the program on the emulated CUDA device
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
TMP = tempfile.mkdtemp(prefix="gridsph_view_")
A = 0.05715            # the dam break's length scale [m]
DX = A / 32            # its particle spacing
BACKGROUND = np.array([33, 33, 38])   # colormap.hpp kBackgroundRgb
PANEL = 220            # overlay.hpp Overlay::kPanelWidth
MARGIN = 0.05          # camera.hpp Camera::kMargin
SHORT = ["--set", "time.t_end=0.04", "--set", "time.output_interval=0.005", "--set", "time.frame_every=1",
         "--threads", "1", "--quiet"]


def viridis_table():
    from matplotlib import cm
    return np.array([[int(round(c * 255)) for c in rgb] for rgb in cm.get_cmap("viridis").colors], dtype=np.int64)


VIRIDIS = viridis_table()


def x_setup_succeeds(path):
    """Whether the X server at the Unix socket path completes a connection setup: a server that only
    accepts (its socket bound, still initialising) is not ready for a client such as GLFW."""
    try:
        with socket.socket(socket.AF_UNIX, socket.SOCK_STREAM) as c:
            c.settimeout(10)
            c.connect(path)
            # the X11 setup request: little-endian, protocol 11.0, no authorisation
            c.sendall(struct.pack("<cxHHHHxx", b"l", 11, 0, 0, 0))
            return c.recv(1) == b"\x01"  # 1: success, 0: failed, 2: authenticate
    except OSError:
        return False


@contextlib.contextmanager
def xvfb():
    """A private X server; yields the environment to run gridsph under it.

    Xvfb picks a free display number itself and writes it to a pipe once it is ready to connect
    (-displayfd): no race with another server for a number. -noreset: without it the server resets
    when its last client leaves (the readiness check below is one), and a client connecting during
    the reset finds no display (seen once on a loaded CI machine)."""
    exe = shutil.which("Xvfb")
    assert exe, "Xvfb not found: install xvfb (scripts/install_deps.sh)"
    r, w = os.pipe()
    p = subprocess.Popen([exe, "-displayfd", str(w), "-noreset", "-screen", "0", "1280x1024x24",
                          "-nolisten", "tcp"], pass_fds=(w,),
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(w)
    try:
        # 120 s: on a loaded CI machine the server can take long to start
        deadline = time.time() + 120
        number = b""
        while not number.endswith(b"\n") and time.time() < deadline:
            ready, _, _ = select.select([r], [], [], max(0.0, deadline - time.time()))
            chunk = os.read(r, 16) if ready else b""
            if not chunk:
                break
            number += chunk
        assert number.strip().isdigit(), f"Xvfb gave no display number within 120 s (exit {p.poll()})"
        n = int(number)
        while time.time() < deadline and p.poll() is None and not x_setup_succeeds(f"/tmp/.X11-unix/X{n}"):
            time.sleep(0.05)
        assert p.poll() is None and x_setup_succeeds(f"/tmp/.X11-unix/X{n}"), \
            f"Xvfb :{n} did not complete an X connection setup within 120 s (exit {p.poll()})"
        yield dict(os.environ, DISPLAY=f":{n}", LIBGL_ALWAYS_SOFTWARE="1")
    finally:
        os.close(r)
        p.terminate()
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def run(args, env=None, timeout=300):
    r = subprocess.run([BIN] + args, capture_output=True, text=True, env=env, timeout=timeout)
    # An X server that set up a connection a moment ago still failing GLFW is the machine, not
    # gridsph (it exits 2 before writing anything): two more tries, a second apart.
    for _ in range(2):
        if not (env and env.get("DISPLAY") and r.returncode == 2 and "cannot open the display" in r.stderr):
            break
        time.sleep(1)
        r = subprocess.run([BIN] + args, capture_output=True, text=True, env=env, timeout=timeout)
    return r


def read_png(path):
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    w, h, _ = img.GetDimensions()
    a = vtk_to_numpy(img.GetPointData().GetScalars()).reshape(h, w, -1)[:, :, :3]
    return a[::-1].astype(np.int64)  # VTK's rows start at the bottom


def read_frame(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    pd = r.GetOutput()
    arr = lambda name: vtk_to_numpy(pd.GetPointData().GetArray(name))
    return {"pos": vtk_to_numpy(pd.GetPoints().GetData()), "type": arr("type"), "speed": arr("speed"),
            "pressure": arr("pressure"), "density": arr("density")}


def framing(first_frame_pos, width, height):
    """camera.hpp: the first frame's bounding box, 5 % margin each side, fitted into the plot area."""
    lo, hi = first_frame_pos.min(axis=0), first_frame_pos.max(axis=0)
    c = 0.5 * (lo + hi)
    wp = width - PANEL
    s = min(wp / ((hi[0] - lo[0]) * (1 + 2 * MARGIN)), height / ((hi[1] - lo[1]) * (1 + 2 * MARGIN)))
    col = lambda x: wp / 2 + (x - c[0]) * s
    row = lambda y: height / 2 - (y - c[1]) * s
    return col, row, s, wp


def coloured(px):
    return np.abs(px - BACKGROUND).max(axis=-1) > 10


def in_viridis(px):
    flat = px.reshape(-1, 3)
    keys = set(map(tuple, VIRIDIS.tolist()))
    return np.array([tuple(p) in keys for p in flat.tolist()]).reshape(px.shape[:-1])


def fail_if_no_view():
    r = run(["view", TMP])
    assert "built without the live view" not in r.stderr, \
        "this gridsph has no view (GLFW, libepoxy, Dear ImGui or stb missing at configure time): " + r.stderr


def test_help_names_the_view_options():
    r = run(["run", "--help"])
    assert r.returncode == 0 and "--view" in r.stdout and "--view-screenshot" in r.stdout, r.stdout
    r = run(["view", "--help"])
    assert r.returncode == 0 and "--screenshot" in r.stdout and "--time" in r.stdout, r.stdout
    fail_if_no_view()


def test_no_display_exit_2_before_anything_runs():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    out = os.path.join(TMP, "nodisplay")
    r = run(["run", "--view", "--out", out] + SHORT, env=env)
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert "DISPLAY" in r.stderr and "--view" in r.stderr, r.stderr
    assert not os.path.exists(out), "the run started although no window could be opened"
    fail_if_no_view()
    ref = os.path.join(TMP, "nodisplay_ref")
    assert run(["run", "--out", ref, "--max-steps", "5"] + SHORT).returncode == 130
    r = run(["view", ref], env=env)  # the replay's window (a screenshot needs none: below)
    assert r.returncode == 2 and "DISPLAY" in r.stderr, (r.returncode, r.stderr)


def no_display_env():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "GRIDSPH_VIEW_HEADLESS")}
    return env


def test_headless_screenshot_shows_particles_and_matches_the_window():
    """--screenshot with neither DISPLAY nor WAYLAND_DISPLAY: drawn through EGL with no window,
    the water column in the colour map, and the very pixels the invisible window under Xvfb gives."""
    fail_if_no_view()
    out = os.path.join(TMP, "headless")
    assert run(["run", "--out", out] + SHORT).returncode == 0
    shot = os.path.join(TMP, "headless.png")
    r = run(["view", out, "--screenshot", shot, "--time", "0"], env=no_display_env())
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert "EGL" in r.stderr, r.stderr  # the platform it was drawn in
    img = read_png(shot)
    h, w, _ = img.shape
    assert (w, h) == (1024, 768), (w, h)
    first = read_frame(os.path.join(out, "frames", "frame_000000.vtp"))
    col, row, s, wp = framing(first["pos"], w, h)
    c0, c1 = int(math.ceil(col(DX))), int(col(A - DX))
    r0, r1 = int(math.ceil(row(2 * A - DX))), int(row(DX))
    water = img[r0:r1, c0:c1]
    assert water.size > 1000 * 3 and coloured(water).mean() > 0.99, "the water column is not drawn"
    assert in_viridis(water).mean() > 0.99, "the water is not drawn in the colour map"
    r2, r3 = int(math.ceil(row(4.5 * A))), int(row(2.3 * A))
    assert not coloured(img[r2:r3, c0:c1]).any(), "pixels above the column are not background"
    assert coloured(img[:, wp:]).any(), "no overlay panel"
    # a later frame in another colouring, headless and in the window: the same picture
    shots = {k: os.path.join(TMP, f"headless_{k}.png") for k in ("egl", "window")}
    r = run(["view", out, "--screenshot", shots["egl"], "--time", "0.03", "--color", "pressure"],
            env=dict(no_display_env(), LIBGL_ALWAYS_SOFTWARE="1"))  # the renderer xvfb() uses
    assert r.returncode == 0, (r.returncode, r.stderr)
    with xvfb() as env:
        r = run(["view", out, "--screenshot", shots["window"], "--time", "0.03", "--color", "pressure"], env=env)
    assert r.returncode == 0 and "GLFW window" in r.stderr, (r.returncode, r.stderr)
    a, b = read_png(shots["egl"]), read_png(shots["window"])
    assert a.shape == b.shape, (a.shape, b.shape)
    differ = (a != b).any(axis=-1).mean()
    assert differ == 0, f"{differ:.5f} of the pixels differ between the headless and the windowed picture"


def test_replay_of_hdf5_frames_draws_what_vtp_frames_draw():
    """gridsph view reads a run's HDF5 frames (frames.hdf.series, [output] format = "hdf5") and
    draws the very pixels it draws from the same run's vtp frames."""
    fail_if_no_view()
    shots = {}
    for fmt in ("vtp", "hdf5"):
        out = os.path.join(TMP, f"format_{fmt}")
        assert run(["run", "--out", out, "--set", f"output.format={fmt}"] + SHORT).returncode == 0
        shots[fmt] = os.path.join(TMP, f"format_{fmt}.png")
        r = run(["view", out, "--screenshot", shots[fmt], "--time", "0.03", "--color", "pressure"],
                env=no_display_env())
        assert r.returncode == 0, (fmt, r.returncode, r.stderr)
    a, b = read_png(shots["vtp"]), read_png(shots["hdf5"])
    wp = a.shape[1] - PANEL
    assert coloured(a[:, :wp]).mean() > 0.01, "no particles drawn"
    assert (a[:, :wp] == b[:, :wp]).all(), "the HDF5 frames are drawn differently"


def test_live_view_screenshot_shows_the_water_column():
    fail_if_no_view()
    out = os.path.join(TMP, "live")
    shot = os.path.join(TMP, "live.png")
    with xvfb() as env:
        r = run(["run", "--view", "--max-steps", "50", "--view-screenshot", shot, "--out", out, "--threads", "1",
                 "--quiet"], env=env)
    assert r.returncode == 130, (r.returncode, r.stderr)  # --max-steps stops as an interrupt does
    assert "view:" in r.stderr and "snapshots took" in r.stderr, r.stderr
    info = json.load(open(os.path.join(out, "run.json")))
    assert info["status"] == "interrupted" and info["steps"] == 50
    assert os.path.exists(os.path.join(out, "checkpoint.bin"))
    img = read_png(shot)
    h, w, _ = img.shape
    assert (w, h) == (1024, 768), (w, h)
    first = read_frame(os.path.join(out, "frames", "frame_000000.vtp"))
    col, row, s, wp = framing(first["pos"], w, h)
    assert s * DX > 3, s * DX  # a particle spans a few pixels
    c0, c1 = int(math.ceil(col(DX))), int(col(A - DX))
    r0, r1 = int(math.ceil(row(2 * A - DX))), int(row(DX))
    water = img[r0:r1, c0:c1]
    assert water.size > 1000 * 3, water.shape
    frac = coloured(water).mean()
    assert frac > 0.99, f"only {frac:.3f} of the water column's pixels are coloured"
    assert in_viridis(water).mean() > 0.99, "the water is not drawn in the colour map"
    r2, r3 = int(math.ceil(row(4.5 * A))), int(row(2.3 * A))
    above = img[r2:r3, c0:c1]
    assert above.size > 1000 * 3 and not coloured(above).any(), "pixels above the column are not background"
    # the boundary particles (tank floor below the column) are drawn too
    floor = img[int(row(-DX)) - 1:int(row(-DX)) + 2, c0:c1]
    assert coloured(floor).mean() > 0.9


def independent_rendering(frame, first, field, width, height):
    """The plot area as renderer.hpp draws it: discs of diameter 1.5 dx s, boundary first."""
    col, row, s, wp = framing(first["pos"], width, height)
    img = np.tile(BACKGROUND, (height, wp, 1))
    fluid = frame["type"] == 0
    vals = frame[field].astype(np.float32)
    hi = np.float32(vals[fluid].max())
    lo = np.float32(vals[fluid].min()) if field == "density" else np.float32(0)
    if not hi > lo:
        hi = np.float32(lo + 1)
    u = np.clip((vals - lo) / (hi - lo), 0, 1)
    idx = np.minimum(np.floor(256 * u).astype(np.int64), 255)
    grey = np.array([140, 140, 148])
    radius = max(1.0, 1.5 * DX * s) / 2
    order = list(np.nonzero(~fluid)[0]) + list(np.nonzero(fluid)[0])
    for i in order:
        x, y = col(frame["pos"][i][0]), row(frame["pos"][i][1])
        ca, cb = max(0, int(x - radius) - 1), min(wp, int(x + radius) + 2)
        ra, rb = max(0, int(y - radius) - 1), min(height, int(y + radius) + 2)
        if ca >= cb or ra >= rb:
            continue
        cc, rr = np.meshgrid(np.arange(ca, cb) + 0.5, np.arange(ra, rb) + 0.5)
        inside = (cc - x) ** 2 + (rr - y) ** 2 <= radius * radius
        img[ra:rb, ca:cb][inside] = VIRIDIS[idx[i]] if fluid[i] else grey
    return img


def test_replay_screenshot_matches_an_independent_rendering():
    fail_if_no_view()
    out = os.path.join(TMP, "finished")
    assert run(["run", "--out", out] + SHORT).returncode == 0
    shots = [os.path.join(TMP, f"replay_{k}.png") for k in (1, 2)]
    with xvfb() as env:
        for shot in shots:
            r = run(["view", out, "--screenshot", shot, "--time", "0.02", "--color", "pressure"], env=env)
            assert r.returncode == 0, (r.returncode, r.stderr)
            assert "t = 0.02 s" in r.stderr, r.stderr
        r = run(["view", out, "--screenshot", os.path.join(TMP, "small.png"), "--size", "640x480"], env=env)
        assert r.returncode == 0, r.stderr
        assert read_png(os.path.join(TMP, "small.png")).shape == (480, 640, 3)
        r = run(["view", out, "--screenshot", os.path.join(TMP, "bad.png"), "--color", "distance"], env=env)
        assert r.returncode == 2 and "compare" in r.stderr, (r.returncode, r.stderr)
    a, b = read_png(shots[0]), read_png(shots[1])
    assert (a == b).all(), "two renderings of the same frame differ"
    h, w, _ = a.shape
    frames = sorted(f for f in os.listdir(os.path.join(out, "frames")) if f.startswith("frame_"))
    first = read_frame(os.path.join(out, "frames", frames[0]))
    frame = read_frame(os.path.join(out, "frames", "frame_000004.vtp"))  # t = 0.02 s
    ref = independent_rendering(frame, first, "pressure", w, h)
    got = a[:, :ref.shape[1]]
    differ = np.abs(got - ref).max(axis=-1) > 8
    frac = differ.mean()
    # only the rims of discs may differ (the rasteriser's inside test, float rounding of u); with
    # Debian 12's Mesa (llvmpipe) none do, and a 1 % error in the framing makes 4 % differ
    assert frac < 0.002, f"{frac:.4f} of the plot area differs from the independent rendering"
    assert coloured(ref).mean() > 0.05  # the comparison is about something


def test_gauges_bit_identical_with_and_without_view():
    fail_if_no_view()
    plain = os.path.join(TMP, "plain")
    viewed = os.path.join(TMP, "viewed")
    assert run(["run", "--out", plain] + SHORT).returncode == 0
    with xvfb() as env:
        r = run(["run", "--view", "--out", viewed] + SHORT, env=env)
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert filecmp.cmp(os.path.join(plain, "gauges.csv"), os.path.join(viewed, "gauges.csv"), shallow=False), \
        "gauges.csv differs with --view"
    fa = sorted(os.listdir(os.path.join(plain, "frames")))
    assert fa == sorted(os.listdir(os.path.join(viewed, "frames"))) and len(fa) == 9, fa
    for f in fa:
        assert filecmp.cmp(os.path.join(plain, "frames", f), os.path.join(viewed, "frames", f), shallow=False), f


def test_modern_scheme_under_the_live_view():
    # The live view observes any scheme: the modern preset (continuity density, symplectic with
    # its second evaluation per step) gives the same gauges and frames with and without it, and
    # the window draws its particles.
    fail_if_no_view()
    modern = SHORT + ["--set", "scheme.preset=modern"]
    plain = os.path.join(TMP, "modern_plain")
    viewed = os.path.join(TMP, "modern_viewed")
    shot = os.path.join(TMP, "modern_live.png")
    assert run(["run", "--out", plain] + modern).returncode == 0
    with xvfb() as env:
        r = run(["run", "--view", "--view-screenshot", shot, "--out", viewed] + modern, env=env)
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert "modern" in json.load(open(os.path.join(viewed, "run.json")))["scheme"]
    assert filecmp.cmp(os.path.join(plain, "gauges.csv"), os.path.join(viewed, "gauges.csv"), shallow=False), \
        "gauges.csv differs with --view under the modern scheme"
    for f in sorted(os.listdir(os.path.join(plain, "frames"))):
        assert filecmp.cmp(os.path.join(plain, "frames", f), os.path.join(viewed, "frames", f), shallow=False), f
    img = read_png(shot)
    assert coloured(img[:, :img.shape[1] - PANEL]).sum() > 1000, "no particles drawn"


def test_cuda_backend_view_device_and_host_paths_emulated_device():
    # The CUDA backend's live view on the emulated device, both ways a frame can reach the window:
    # staged and written into the GL vertex buffer on the device (CUDA-OpenGL interop, the
    # emulator's map/unmap of src/cuda/emu/gl_interop.cpp), and through the host
    # (GRIDSPH_VIEW_INTEROP=0). Same gauges as without the view, and the same last picture from
    # both paths, pixel for pixel (the vertices are the same floats).
    fail_if_no_view()
    assert EMU and os.path.exists(EMU), "GRIDSPH_EMULATED_BIN is not set: the build has no emulated device"
    plain = os.path.join(TMP, "cuda_plain")
    cuda = ["--backend", "cuda", "--set", "time.t_end=0.01"] + SHORT[2:]
    r = subprocess.run([EMU, "run", "--out", plain] + cuda, capture_output=True, text=True,
                       env=dict(os.environ, GRIDSPH_EMU_PROTECT="0"), timeout=600)
    assert r.returncode == 0, r.stderr
    shots = {}
    with xvfb() as env:
        for path, extra in (("device", {}), ("host", {"GRIDSPH_VIEW_INTEROP": "0"})):
            viewed = os.path.join(TMP, f"cuda_viewed_{path}")
            shots[path] = os.path.join(TMP, f"cuda_live_{path}.png")
            # device-memory protection on for the device path: host code touching the staged
            # frames or the mapped buffer would fault
            run_env = dict(env, **extra) if path == "device" else dict(env, GRIDSPH_EMU_PROTECT="0", **extra)
            r = subprocess.run([EMU, "run", "--view", "--view-screenshot", shots[path], "--out", viewed] + cuda,
                               capture_output=True, text=True, env=run_env, timeout=600)
            assert r.returncode == 0, (path, r.returncode, r.stderr)
            assert json.load(open(os.path.join(viewed, "run.json")))["backend"] == "cuda"
            assert filecmp.cmp(os.path.join(plain, "gauges.csv"), os.path.join(viewed, "gauges.csv"), shallow=False), \
                f"gauges.csv differs with --view on the CUDA backend ({path} path)"
            if path == "device":
                assert "frames stay on the device (CUDA-OpenGL interop)" in r.stderr, r.stderr
                assert "of them written there" in r.stderr, r.stderr
            else:
                assert "frames through the host" in r.stderr and "written there" not in r.stderr, r.stderr
    img = read_png(shots["device"])
    first = read_frame(os.path.join(TMP, "cuda_viewed_device", "frames", "frame_000000.vtp"))
    col, row, sc, wp = framing(first["pos"], img.shape[1], img.shape[0])
    water = img[int(math.ceil(row(2 * A - 2 * DX))):int(row(2 * DX)), int(math.ceil(col(2 * DX))):int(col(A - 2 * DX))]
    assert water.size > 1000 * 3 and coloured(water).mean() > 0.99, "the water column is not drawn"
    host = read_png(shots["host"])
    assert host.shape == img.shape
    plot = slice(0, img.shape[1] - PANEL)  # the panel shows steps/s, which differ between runs
    differ = (img[:, plot] != host[:, plot]).any(axis=2).sum()
    assert differ == 0, f"{differ} pixels of the plot differ between the device and the host path"


def test_compare_folder_coloured_by_distance():
    fail_if_no_view()
    cmp_dir = os.path.join(TMP, "compare")
    r = run(["compare", "--modes", "grid", "--no-plots", "--out", cmp_dir, "--set", "time.t_end=0.02", "--set",
             "time.output_interval=0.005", "--set", "time.frame_every=1", "--threads", "1"])
    assert r.returncode == 0, r.stderr
    shot = os.path.join(TMP, "distance.png")
    with xvfb() as env:
        r = run(["view", cmp_dir, "--screenshot", shot, "--color", "distance"], env=env)
    assert r.returncode == 0, (r.returncode, r.stderr)
    assert "coloured by distance" in r.stderr, r.stderr
    img = read_png(shot)
    assert coloured(img[:, :img.shape[1] - PANEL]).mean() > 0.05


def wait_for(pred, timeout, what, said=lambda: ""):
    deadline = time.time() + timeout
    while time.time() < deadline:
        v = pred()
        if v:
            return v
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what}; the program said: {said()}")


def test_keys_pause_step_screenshot_quit():
    fail_if_no_view()
    xdo = shutil.which("xdotool")
    assert xdo, "xdotool not found: install it (scripts/install_deps.sh)"
    import re
    import threading
    out = os.path.join(TMP, "keys")
    shots = os.path.join(out, "screenshots")
    lines = []
    with xvfb() as env:
        p = subprocess.Popen([BIN, "run", "--view", "--out", out, "--t-end", "2", "--threads", "1", "--quiet"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
        reader = threading.Thread(target=lambda: lines.extend(iter(p.stderr.readline, "")), daemon=True)
        reader.start()
        try:
            def window():
                if p.poll() is not None:  # it will never open one: say why instead of waiting
                    reader.join(timeout=10)
                    raise AssertionError(f"gridsph exited ({p.returncode}) before its window opened: "
                                         + "".join(lines))
                r = subprocess.run([xdo, "search", "--name", "gridsph run"], capture_output=True, text=True, env=env)
                return r.stdout.split()[0] if r.returncode == 0 and r.stdout.split() else None
            # 180 s: under ctest -j with two long physics runs beside it, the window once took over 60 s
            win = wait_for(window, 180, "the window", lambda: "".join(lines))
            key = lambda k: subprocess.run([xdo, "key", "--window", win, k], env=env, check=True)
            wait_for(lambda: os.path.exists(os.path.join(out, "gauges.csv")), 180, "the run to start")
            time.sleep(0.5)

            def paused_steps():
                return [int(m.group(1)) for m in (re.search(r"paused at step (\d+)", l) for l in list(lines)) if m]

            key("space")  # the run stops at its next step and says so
            n = wait_for(lambda: paused_steps(), 60, "the pause")[-1]

            def pictures():  # a screenshot is written to NAME.tmp and renamed: only whole ones
                return {f for f in os.listdir(shots) if not f.endswith(".tmp")} if os.path.isdir(shots) else set()

            def shot():
                before = pictures()
                key("p")
                new = wait_for(lambda: pictures() - before or None, 60, "a screenshot")
                return sorted(new)[0]

            step = lambda name: int(name.split("_")[-1].split(".")[0])
            a = shot()
            assert step(a) == n, (a, n)
            os.remove(os.path.join(shots, a))
            time.sleep(0.5)
            b = shot()
            assert a == b, f"the run went on while paused: {a} then {b}"
            key("s")
            wait_for(lambda: paused_steps()[-1] == n + 1, 60, "one step")
            c = shot()
            assert step(c) == n + 1, f"'s' did not let exactly one step through: {b} then {c}"
            img = read_png(os.path.join(shots, c))
            assert coloured(img[:, :img.shape[1] - PANEL]).mean() > 0.05
            key("q")
            p.wait(timeout=120)
            reader.join(timeout=10)
        finally:
            if p.poll() is None:
                p.kill()
                p.wait()
    assert p.returncode == 130, (p.returncode, "".join(lines))
    info = json.load(open(os.path.join(out, "run.json")))
    # paused after the frame of step n + 1, so the loop stops before step n + 2 starts
    assert info["status"] == "interrupted" and info["steps"] == n + 2, (info["steps"], n)
    assert os.path.exists(os.path.join(out, "frames", f"last_step_{info['steps']:08d}.vtp"))
    r = run(["run", "--resume", out, "--max-steps", "5", "--quiet"])
    assert r.returncode == 130, r.stderr
    assert json.load(open(os.path.join(out, "run.json")))["steps"] == info["steps"] + 5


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
    shutil.rmtree(TMP, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
