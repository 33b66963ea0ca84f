#!/usr/bin/python3
"""gridsph compare's chaos floor from the command line: bad values of the new options exit 2
naming the flag; a comparison interrupted with SIGINT exits 130 and `--resume` completes it;
--skip-refused records a mode that cannot represent the case; --plot-time picks fig7's frame.

Run by ctest with GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set; prints 'N passed, M failed'.
"""
import csv
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
TMP = tempfile.mkdtemp(prefix="gridsph_floor_")
COARSE = ["--set", "resolution.dx=0.003571875", "--set", "time.frame_every=0", "--threads", "1"]


def run(args, **kw):
    return subprocess.run([BIN] + args, capture_output=True, text=True, timeout=600, **kw)


def rows(path):
    with open(path, newline="") as f:
        return {r["mode"]: r for r in csv.DictReader(f)}


def test_bad_values_exit_2_naming_the_flag():
    out = os.path.join(TMP, "never")
    cases = [
        (["--ensemble", "0"], "--ensemble"), (["--ensemble", "-2"], "--ensemble"),
        (["--ensemble", "abc"], "--ensemble"), (["--ensemble", "1001"], "--ensemble"),
        (["--ensemble", "2", "--no-floor"], "--ensemble"),
        (["--floor-perturbation", "ulps"], "--floor-perturbation"),
        (["--floor-perturbation", "ulp", "--no-floor"], "--floor-perturbation"),
        (["--precision-steps", "-1"], "--precision-steps"), (["--precision-dt", "0"], "--precision-dt"),
        (["--precision-dt", "nan"], "--precision-dt"), (["--window", "-0.1"], "--window"),
        (["--window", "inf"], "--window"),
        (["--plot-time", "5", "--t-end", "0.1"], "--plot-time"),
        (["--plot-time", "0.05", "--set", "time.frame_every=0"], "--plot-time"),
        (["--resume", os.path.join(TMP, "nothing_here")], "--resume"),
    ]
    for args, flag in cases:
        extra = [] if "--resume" in args else ["--out", out]
        r = run(["compare"] + args + extra)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert flag in r.stderr, (args, r.stderr)
        assert not os.path.exists(out), args


def test_sigint_then_resume_completes_the_comparison():
    out = os.path.join(TMP, "interrupted")
    args = [BIN, "compare", "--modes", "double,grid", "--t-end", "0.2", "--no-plots", "--precision-steps", "20",
            "--set", "time.checkpoint_interval=0.01", "--out", out] + COARSE
    p = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    t0 = time.time()
    while not os.path.exists(os.path.join(out, "grid", "gauges.csv")) and p.poll() is None and time.time() - t0 < 300:
        time.sleep(0.02)
    assert p.poll() is None, "the comparison ended before it could be interrupted"
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=300)
    assert p.returncode == 130, (p.returncode, err)
    assert "gridsph compare --resume " + out in err, err
    first = rows(os.path.join(out, "compare.csv"))
    assert first["double"]["status"] == "completed", first["double"]
    assert first["grid"]["status"] == "interrupted", first["grid"]
    # The options of the comparison cannot be given again with --resume.
    r = run(["compare", "--resume", out, "--t-end", "1"])
    assert r.returncode == 2 and "--t-end" in r.stderr, r.stderr
    r = run(["compare", "--resume", out, "--quiet", "--no-plots"])
    assert r.returncode == 0, r.stderr
    done = rows(os.path.join(out, "compare.csv"))
    for m in ("double", "grid", "floor"):
        assert done[m]["status"] == "completed", done[m]
    assert done["double"]["parts"] == "1" and done["grid"]["parts"] == "2", (done["double"], done["grid"])
    assert float(done["grid"]["mse_rel_floor"]) > 0
    assert "## The chaos floor" in open(os.path.join(out, "report.md")).read()


def test_skip_refused_far_from_the_origin():
    out = os.path.join(TMP, "far")
    far = ["--set", "case.origin=[5715.0, 5715.0]", "--t-end", "0.01", "--no-plots", "--no-floor",
           "--precision-steps", "10", "--modes", "double,single,gridf"] + COARSE
    r = run(["compare", "--out", out] + far)
    assert r.returncode == 2 and "single" in r.stderr, r.stderr
    r = run(["compare", "--out", out, "--skip-refused", "--quiet"] + far)
    assert r.returncode == 0, r.stderr
    got = rows(os.path.join(out, "compare.csv"))
    assert got["single"]["status"] == "refused" and "single" in got["single"]["message"], got["single"]
    assert got["gridf"]["status"] == "completed", got["gridf"]
    assert "refused" in open(os.path.join(out, "report.md")).read()


def test_plot_time_picks_the_frame():
    out = os.path.join(TMP, "frames")
    r = run(["compare", "--out", out, "--modes", "double", "--t-end", "0.02", "--plots", "--plot-time", "0.01",
             "--precision-steps", "0", "--set", "resolution.dx=0.003571875", "--set", "time.frame_every=2",
             "--threads", "1"],
            env=dict(os.environ, GRIDSPH_SCRIPTS_DIR=os.path.join(SRC, "scripts")))
    assert r.returncode == 0, r.stderr
    assert "frame at t = 0.01 s (asked for 0.01 s)" in r.stdout, r.stdout
    for f in ("fig5_surge_front.png", "fig7_particles.png", "floor_windows.png"):
        assert os.path.getsize(os.path.join(out, f)) > 0, f


if __name__ == "__main__":
    passed = failed = 0
    only = sys.argv[1:]
    try:
        for name, fn in list(globals().items()):
            if name.startswith("test_") and callable(fn) and (not only or name in only):
                try:
                    t = time.time()
                    fn()
                    passed += 1
                    print(f"ok   {name} ({time.time() - t:.1f} s)")
                except Exception:
                    failed += 1
                    print(f"FAIL {name}")
                    traceback.print_exc()
    finally:
        shutil.rmtree(TMP, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
