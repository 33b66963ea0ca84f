#!/usr/bin/python3
"""SPHERIC Test 2 (Kleefsman et al. 2005; cases/spheric2_3d.toml) at CI's coarse level, dx = 0.05 m
(11 particles over the water's height), through the impact on the box, against the experiment
(validation/spheric2/) through scripts/spheric2.py.

What is held (docs/results.md has the finer run and its figures):
- the experiment's file: its size, and its arrivals (P1 at 0.394 s, H1 at 0.218 s; H4 starts full);
- the run keeps every fluid particle, and nothing of it is inside the box or the tank's walls;
- the wave hits the box at P1 within 10 % of the experiment's time (measured: +4.8 % at this
  level; the issue's goal of 5 % is for the finer run in docs/results.md), with an impact's
  pressure, not a splash's. The gauges H1-H4 are printed, not held: the front's first 2 cm, the
  experiment's arrival level, are less than half a particle at this level;
- `gridsph plot` draws P1 with its one reference column.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
CASE = os.path.join(SRC, "cases", "spheric2_3d.toml")
SCRIPT = os.path.join(SRC, "scripts", "spheric2.py")
DATA = os.path.join(SRC, "validation", "spheric2", "kleefsman2005_test2.csv")
TMP = tempfile.mkdtemp(prefix="gridsph_spheric2_")
T_END = 0.5  # past P1's impact (0.394 s) and its first peak (0.415 s)
COARSE = ["--set", "resolution.dx=0.05", "--set", f"time.t_end={T_END}", "--set", "time.frame_every=50",
          "--set", "domain.min=[-0.2,-0.2,-0.2]", "--set", "domain.max=[3.42,1.2,1.6]"]  # 3 wall layers of 5 cm
GOAL_PCT = {"P1": 10.0}
RUN = os.path.join(TMP, "coarse")


def coarse_run():
    if not os.path.exists(os.path.join(RUN, "run.json")):
        r = subprocess.run([BIN, "run", CASE, "--out", RUN, "--quiet"] + COARSE, capture_output=True, text=True)
        assert r.returncode == 0, (r.returncode, r.stderr[-2000:])
    return RUN


def test_the_experiments_file():
    sys.path.insert(0, os.path.join(SRC, "scripts"))
    import spheric2
    exp = spheric2.read_csv(DATA)
    assert len(exp["t"]) == 7395 and abs(exp["t"][-1] - 7.394) < 1e-3, len(exp["t"])
    assert abs(spheric2.arrival(exp["t"], exp["P1"], 1000.0) - 0.394) < 0.002
    assert abs(spheric2.arrival(exp["t"], exp["H1"], 0.02) - 0.218) < 0.002
    assert spheric2.arrival(exp["t"], exp["H4"], 0.02) is None and abs(exp["H4"][0] - 0.547) < 0.001


def test_coarse_run_keeps_its_fluid_and_arrives_on_time():
    run = coarse_run()
    info = json.load(open(os.path.join(run, "run.json")))
    assert info["particles_lost"] == 0, info["particles_lost"]
    # The last frame (t = T_END): no fluid particle inside the box or beyond the tank's walls
    sys.path.insert(0, os.path.join(SRC, "scripts"))
    from frame_arrays import read_frame, run_frames
    frame = read_frame(run_frames(run)[-1][1])
    fluid = frame["Points"][frame["type"] == 0]
    x, y, z = fluid[:, 0], fluid[:, 1], fluid[:, 2]
    in_box = (x > 2.4) & (x < 2.55) & (y > 0.3) & (y < 0.7) & (z < 0.15)
    beyond = (x < 0) | (x > 3.22) | (y < 0) | (y > 1) | (z < 0)
    assert int(in_box.sum()) == 0 and int(beyond.sum()) == 0, (int(in_box.sum()), int(beyond.sum()))
    out = os.path.join(TMP, "analysis")
    r = subprocess.run(["/usr/bin/python3", SCRIPT, run, "--out", out], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr[-2000:]
    print(r.stdout)
    rows = {row["sensor"]: row for row in csv.DictReader(open(os.path.join(out, "spheric2.csv")))}
    for sensor, goal in GOAL_PCT.items():
        err = rows[sensor]["arrival_err_pct"]
        assert err not in ("", "None"), (sensor, rows[sensor])
        assert abs(float(err)) <= goal, f"{sensor}: arrival {float(err):+.1f} % off the experiment (goal {goal} %)"
    assert float(rows["P1"]["peak"]) > 2000.0, rows["P1"]  # the impact, not a splash


def test_plot_draws_p1_with_its_reference():
    run = coarse_run()
    r = subprocess.run([BIN, "plot", run, "P1", "H4"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(os.path.join(run, "plots"))) == ["H4.png", "P1.png"]
    case = open(os.path.join(run, "case.toml")).read()
    assert 'reference_columns = ["P1"]' in case and "kleefsman2005_test2.csv" in case


if __name__ == "__main__":
    failed = 0
    for name in [n for n in globals() if n.startswith("test_")]:
        try:
            globals()[name]()
            print(f"ok   {name}", flush=True)
        except Exception:
            import traceback
            failed += 1
            print(f"FAIL {name}", flush=True)
            traceback.print_exc()
    sys.exit(1 if failed else 0)
