#!/usr/bin/python3
"""The case's measures through the program: measure/NAME.csv per [[measure.*]] table.

- A run stopped (--max-steps) or killed (SIGKILL after a periodic checkpoint) and resumed writes
  the same bytes in every measure file as a run straight through: the rows after the checkpoint are
  dropped and taken again, none is doubled.
- The CUDA backend (on the emulated device) measures what the CPU does, to rounding.
- `gridsph plot` draws every measure (and only the ones named), PNGs readable by matplotlib.
- Bad measure tables: exit 2, the message naming the table's key.

Run by ctest with GRIDSPH_BIN, GRIDSPH_SOURCE_DIR (and GRIDSPH_EMULATED_BIN) set.
"""
import csv
import filecmp
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
EMU = os.environ.get("GRIDSPH_EMULATED_BIN", "")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
TMP = tempfile.mkdtemp(prefix="gridsph_measures_")
TANK = os.path.join(SRC, "cases", "hydrostatic_tank_2d.toml")  # a profile, a sensor every step, levels, forces
SHORT = ["--set", "time.t_end=0.05", "--set", "time.frame_every=0", "--threads", "1", "--quiet"]


def run(args, binary=BIN, **kw):
    return subprocess.run([binary] + args, capture_output=True, text=True, **kw)


def measure_files(d):
    return sorted(os.listdir(os.path.join(d, "measure")))


def same_measures(a, b):
    fa, fb = measure_files(a), measure_files(b)
    assert fa == fb == ["floor.csv", "floor_sensor.csv", "level.csv", "pressure_profile.csv", "right_wall.csv"], (fa, fb)
    for f in fa:
        assert filecmp.cmp(os.path.join(a, "measure", f), os.path.join(b, "measure", f), shallow=False), f


def rows(path):
    with open(path) as f:
        r = list(csv.reader(f))
    return r[0], [[float(x) for x in row] for row in r[1:]]


def test_stopped_and_resumed_measures_are_bit_identical():
    ref = os.path.join(TMP, "ref")
    r = run(["run", TANK, "--out", ref] + SHORT)
    assert r.returncode == 0, r.stderr
    header, floor = rows(os.path.join(ref, "measure", "floor_sensor.csv"))
    assert header == ["t", "step", "p", "rho", "vx", "vy"], header
    assert [row[1] for row in floor] == list(range(len(floor))), "a row every step"
    for steps in ("1", "333"):
        part = os.path.join(TMP, "part_" + steps)
        r = run(["run", TANK, "--out", part, "--max-steps", steps] + SHORT)
        assert r.returncode == 130, (r.returncode, r.stderr)
        r = run(["run", "--resume", part, "--quiet"])
        assert r.returncode == 0, r.stderr
        same_measures(ref, part)


def test_killed_and_resumed_measures_are_bit_identical():
    """SIGKILL leaves rows after the last checkpoint in the files (flushed at later output times):
    the resumed run drops them and takes them again."""
    args = SHORT + ["--set", "time.checkpoint_interval=0.01", "--set", "time.t_end=0.2"]
    ref = os.path.join(TMP, "kill_ref")
    assert run(["run", TANK, "--out", ref] + args).returncode == 0
    part = os.path.join(TMP, "kill_part")
    p = subprocess.Popen([BIN, "run", TANK, "--out", part] + args, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    level = os.path.join(part, "measure", "level.csv")
    deadline = time.time() + 120
    while time.time() < deadline and p.poll() is None:
        if os.path.exists(os.path.join(part, "checkpoint.bin")) and os.path.exists(level):
            with open(level) as f:
                if sum(1 for _ in f) > 60:  # rows past the first checkpoint (0.01 s: 10 rows)
                    break
        time.sleep(0.005)
    if p.poll() is not None:
        print("note: the run finished before it could be killed")
        p.communicate()
        return
    p.send_signal(signal.SIGKILL)
    p.communicate(timeout=60)
    r = run(["run", "--resume", part, "--quiet"])
    assert r.returncode == 0, r.stderr
    same_measures(ref, part)


def test_cuda_backend_measures_what_the_cpu_measures():
    assert EMU and os.path.exists(EMU), "GRIDSPH_EMULATED_BIN is not set: the build has no emulated device"
    short = ["--set", "time.t_end=0.01", "--set", "time.frame_every=0", "--quiet"]
    cpu, gpu = os.path.join(TMP, "cpu"), os.path.join(TMP, "cuda")
    for prec in ("double", "grid"):
        assert run(["run", TANK, "--out", cpu, "--overwrite", "--precision", prec] + short, EMU).returncode == 0
        r = run(["run", TANK, "--out", gpu, "--overwrite", "--precision", prec, "--backend", "cuda"] + short, EMU,
                env=dict(os.environ, GRIDSPH_EMU_PROTECT="0"))
        assert r.returncode == 0, r.stderr
        for f in measure_files(cpu):
            hc, a = rows(os.path.join(cpu, "measure", f))
            hg, b = rows(os.path.join(gpu, "measure", f))
            assert hc == hg and len(a) == len(b) and len(a) >= 3, (f, len(a), len(b))
            for ra, rb in zip(a, b):
                assert ra[1] == rb[1], (f, "steps differ")
                for c, (x, y) in enumerate(zip(ra[2:], rb[2:])):
                    scale = 1000.0 if hc[c + 2].startswith(("p", "rho")) else 100.0 if hc[c + 2][0] in "FM" else 1.0
                    assert (math.isnan(x) and math.isnan(y)) or abs(x - y) <= 1e-4 * scale, (prec, f, hc[c + 2], x, y)


def test_plot_draws_the_measures():
    ref = os.path.join(TMP, "ref")
    if not os.path.exists(ref):
        assert run(["run", TANK, "--out", ref] + SHORT).returncode == 0
    r = run(["plot", ref])
    assert r.returncode == 0, r.stderr + r.stdout
    pngs = sorted(os.listdir(os.path.join(ref, "plots")))
    assert pngs == ["floor.png", "floor_sensor.png", "level.png", "pressure_profile.png", "right_wall.png"], pngs
    out = os.path.join(TMP, "one_plot")
    r = run(["plot", ref, "level", "--out", out])
    assert r.returncode == 0, r.stderr
    assert os.listdir(out) == ["level.png"]
    import matplotlib.image as mpimg
    img = mpimg.imread(os.path.join(out, "level.png"))
    assert img.shape[0] > 200 and img.shape[1] > 400, img.shape
    r = run(["plot", ref, "nosuch"])
    assert r.returncode == 2 and "nosuch" in r.stderr, (r.returncode, r.stderr)
    r = run(["plot", TMP])
    assert r.returncode == 2 and "measure/" in r.stderr, (r.returncode, r.stderr)


def test_plot_draws_the_reference_data():
    ref_csv = os.path.join(TMP, "level_reference.csv")
    with open(ref_csv, "w") as f:
        f.write("t,eta_1\n0,0.1\n0.02,0.1\n0.04,0.1\n")
    case = os.path.join(TMP, "tank_with_reference.toml")
    with open(TANK) as f:
        text = f.read()
    text = text.replace('name = "level"', 'name = "level"\nreference = "level_reference.csv"')
    with open(case, "w") as f:
        f.write(text)
    out = os.path.join(TMP, "with_reference")
    assert run(["run", case, "--out", out] + SHORT).returncode == 0
    assert ref_csv in open(os.path.join(out, "case.toml")).read()  # resolved next to the case file
    r = run(["plot", out, "level"])
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(out, "plots", "level.png"))
    # One file of many sensors: reference_columns picks this measure's, and is written back as read
    with open(ref_csv, "w") as f:
        f.write("t,H1,H2\n0,0.1,0.5\n0.02,0.1,0.5\n0.04,0.1,0.5\n")
    with open(case, "w") as f:
        f.write(text.replace('reference = "level_reference.csv"',
                             'reference = "level_reference.csv"\nreference_columns = ["H1"]'))
    out = os.path.join(TMP, "with_reference_columns")
    assert run(["run", case, "--out", out] + SHORT).returncode == 0
    assert 'reference_columns = ["H1"]' in open(os.path.join(out, "case.toml")).read()
    r = run(["plot", out, "level"])
    assert r.returncode == 0, r.stderr
    assert os.path.exists(os.path.join(out, "plots", "level.png"))


def test_bad_measure_tables_exit_2():
    with open(TANK) as f:
        text = f.read()
    for bad, words in [
        (text.replace("n = 9", "n = 1"), ["measure.point[0].n", "[2, 100000]"]),
        (text.replace("at = [[0.02], [0.05], [0.08]]", "at = [[0.5]]"), ["measure.elevation[0].at", "outside"]),
        (text + '\n[[measure.flow]]\nname = "q"\ncentre = [0.05, 0.05]\nnormal = [1.0, 0.0]\nsize = [0.1]\nthickness = -1\n',
         ["measure.flow[0].thickness", ">= 0"]),
        (text + '\n[[measure.point]]\nname = "x"\nat = [[0.05, 0.05]]\nreference = "no_such_file.csv"\n',
         ["measure.point[2].reference", "not a readable file"]),
        (text + '\n[[measure.force]]\nname = "air"\nmin = [0.02, 0.12]\nmax = [0.08, 0.14]\n',
         ["measure.force[2].min", "no boundary particle"]),
        (text + f'\n[[measure.point]]\nname = "x"\nat = [[0.05, 0.05]]\nreference = "{os.path.abspath(TANK)}"\n'
         'reference_columns = ["P9"]\n', ["measure.point[2].reference_columns", "P9", "not a column"]),
        (text + '\n[[measure.point]]\nname = "x"\nat = [[0.05, 0.05]]\nreference_columns = ["P1"]\n',
         ["measure.point[2].reference_columns", "needs a reference file"]),
    ]:
        case = os.path.join(TMP, "bad.toml")
        with open(case, "w") as f:
            f.write(bad)
        r = run(["run", case, "--out", os.path.join(TMP, "bad_out"), "--overwrite", "--quiet"])
        assert r.returncode == 2, (r.returncode, r.stderr)
        for w in words:
            assert w in r.stderr, (w, r.stderr)
        r = run(["check", case])  # found before a run, too
        assert r.returncode == 2 and words[0] in r.stderr, (r.returncode, r.stderr)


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
