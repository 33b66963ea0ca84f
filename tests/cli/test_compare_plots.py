#!/usr/bin/python3
"""gridsph compare --plots: a tiny comparison makes the three figures of the paper and those of
the floor and the precision error (and plot_compare.py runs on its own on the folder). Needs GRIDSPH_BIN (the program) and GRIDSPH_SOURCE_DIR (the repo).
Prints "N passed, M failed"; exit status 0 only if all passed."""
import os
import shutil
import subprocess
import sys
import tempfile

BIN = os.environ.get("GRIDSPH_BIN", "")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))
FIGS = ("fig5_surge_front.png", "fig6_mse_time.png", "fig7_particles.png", "precision_error.png",
        "floor_windows.png")
SHORT = ["--t-end", "0.02", "--set", "resolution.dx=0.003571875", "--set", "time.frame_every=2", "--threads", "1"]


def check_figs(out):
    missing = [f for f in FIGS if not os.path.isfile(os.path.join(out, f)) or os.path.getsize(os.path.join(out, f)) == 0]
    assert not missing, f"missing or empty: {missing}"


def test_compare_plots(tmp):
    out = os.path.join(tmp, "cmp")
    env = dict(os.environ, GRIDSPH_SCRIPTS_DIR=os.path.join(SRC, "scripts"))
    r = subprocess.run([BIN, "compare", "--quiet", "--plots", "--out", out] + SHORT, env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"rc {r.returncode}: {r.stderr}"
    check_figs(out)
    with open(os.path.join(out, "compare.csv")) as f:
        header = f.readline().strip().split(",")
    assert header[:9] == ["mode", "backend", "particles", "steps", "elapsed_s", "particle_steps_per_s", "mse",
                          "mse_pre_impact", "max_abs_dev"], header


def test_script_alone(tmp):
    out = os.path.join(tmp, "cmp")  # the folder of the test above
    for f in FIGS:
        os.remove(os.path.join(out, f))
    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot_compare.py"), out, "--time", "0.01",
                        "--color", "pressure"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    check_figs(out)


def test_script_no_folder(tmp):
    r = subprocess.run(["/usr/bin/python3", os.path.join(SRC, "scripts", "plot_compare.py"), os.path.join(tmp, "nope")],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode != 0 and "compare.csv" in r.stderr, r.stderr


def main():
    if not BIN or not os.access(BIN, os.X_OK):
        print(f"GRIDSPH_BIN not set or not executable: {BIN!r}")
        print("0 passed, 1 failed")
        return 1
    tmp = tempfile.mkdtemp(prefix="gridsph_compare_plots_")
    passed = failed = 0
    try:
        for t in (test_compare_plots, test_script_alone, test_script_no_folder):
            try:
                t(tmp)
                passed += 1
                print(f"PASS {t.__name__}")
            except Exception as e:  # noqa: BLE001
                failed += 1
                print(f"FAIL {t.__name__}: {e}")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
