"""gridsph.Simulation: stepping, its state, particles and gauges as NumPy arrays, out=None
writing nothing, and the same bytes as `gridsph run` with out=DIR."""
import filecmp
import os
import subprocess

import numpy as np
import pytest

import gridsph
from conftest import BIN, tiny_case


def test_step_run_and_state(tiny):
    sim = gridsph.Simulation(tiny, precision="grid")
    assert sim.time == 0 and sim.steps == 0 and sim.dt == 0 and sim.status == "running"
    assert sim.step(5) == 5 and sim.steps == 5 and sim.time > 0 and sim.dt > 0
    assert sim.precision == "grid" and sim.backend == "cpu" and sim.threads == 1 and sim.out is None
    t_mid = 0.01
    sim.run(t_end=t_mid)
    assert sim.time >= t_mid and not sim.finished
    sim.run()
    assert sim.finished and sim.status == "completed" and sim.time == 0.02
    assert sim.step(10) == 0  # nothing after the end
    assert "completed" in repr(sim)


def test_run_with_callback(tiny):
    sim = gridsph.Simulation(tiny)
    seen = []
    sim.run(every=50, callback=lambda s: seen.append((s.steps, len(s.gauges()["t"]))))
    assert len(seen) >= 2 and seen[-1][0] == sim.steps
    assert all(b[0] - a[0] == 50 for a, b in zip(seen[:-2], seen[1:-1]))
    assert [n for _, n in seen] == sorted(n for _, n in seen)  # gauges grow while it runs
    stopped = gridsph.Simulation(tiny)
    stopped.run(every=10, callback=lambda s: s.steps < 30)
    assert stopped.steps == 30 and not stopped.finished


def test_particles_as_numpy(tiny):
    sim = gridsph.Simulation(tiny, precision="gridf")
    sim.step(3)
    p = sim.particles()
    n = sim.n_fluid + sim.n_boundary
    assert p["position"].shape == (n, 2) and p["position"].dtype == np.float64
    assert p["velocity"].shape == (n, 2) and p["velocity"].dtype == np.float64
    assert p["density"].shape == (n,) and p["pressure"].dtype == np.float64
    assert p["id"].dtype == np.uint32 and p["type"].dtype == np.uint8
    assert p["n_fluid"] == sim.n_fluid == 512
    assert (p["type"][:512] == 0).all() and (p["type"][512:] == 1).all()
    assert (np.diff(p["id"][:512].astype(np.int64)) > 0).all()
    assert np.isfinite(p["position"]).all() and (p["velocity"][:128, 1] < 0).any()  # falling
    p["position"][:] = 0  # a copy: the simulation is untouched
    assert (sim.particles()["position"] != 0).any()


def test_gauges_and_measures_as_arrays(tiny):
    sim = gridsph.Simulation(tiny)
    sim.run()
    g = sim.gauges()
    assert list(g)[:3] == ["t", "T", "x_front"]
    assert np.array_equal(g["t"], [0, 0.005, 0.01, 0.015, 0.02])
    assert g["x_front"].dtype == np.float64 and (np.diff(g["x_front"]) >= 0).all()
    assert isinstance(sim.measures(), dict)


def test_out_none_writes_nothing(tiny, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    tiny["time.checkpoint_interval"] = 0.005
    sim = gridsph.Simulation(tiny)
    sim.run()
    assert sim.finished and os.listdir(tmp_path) == []


def test_bit_identical_to_the_program(tmp_path):
    cli, py = tmp_path / "cli", tmp_path / "py"
    r = subprocess.run([BIN, "run", "--out", str(cli), "--quiet", "--threads", "1", "-p", "grid",
                        "--set", "time.t_end=0.03"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    case = gridsph.Case.builtin()
    case["time.t_end"] = 0.03
    sim = gridsph.Simulation(case, precision="grid", threads=1, out=py)
    assert sim.out == str(py)
    sim.run()
    frames = sorted(os.listdir(cli / "frames"))
    assert frames == sorted(os.listdir(py / "frames")) and len(frames) >= 2
    same = ["case.toml", "gauges.csv", "lost_particles.csv", "frames.pvd", "checkpoint.bin"]
    same += [os.path.join("frames", f) for f in frames]
    match, mismatch, errors = filecmp.cmpfiles(cli, py, same, shallow=False)
    assert mismatch == [] and errors == [], (mismatch, errors)
    assert (py / "run.json").exists()


def test_the_same_in_every_thread_count():
    runs = []
    for threads in (1, 2):
        sim = gridsph.Simulation(tiny_case(t_end=0.005), threads=threads)
        sim.run()
        runs.append(sim.particles()["position"])
    assert np.array_equal(runs[0], runs[1])


def test_initial_conditions_from_python(tiny):
    ref = gridsph.Simulation(tiny)
    p0 = ref.particles()
    n = ref.n_fluid
    sim = gridsph.Simulation(tiny)
    # The case's own state given back changes nothing.
    sim.set_velocities(p0["velocity"][:n])
    sim.step(20)
    ref.step(20)
    assert np.array_equal(sim.particles()["position"], ref.particles()["position"])
    # A sideways push moves the column.
    pushed = gridsph.Simulation(tiny)
    v = np.zeros((n, 2))
    v[:, 0] = 0.5
    pushed.set_velocities(v)
    pushed.step(20)
    assert pushed.particles()["position"][:n, 0].mean() > ref.particles()["position"][:n, 0].mean() + 1e-4
    # Positions: the column shifted up by a tenth of dx falls from there.
    lifted = gridsph.Simulation(tiny)
    pos = p0["position"][:n].copy()
    pos[:, 1] += 0.1 * tiny["resolution.dx"]
    lifted.set_positions(pos)
    assert np.array_equal(lifted.particles()["position"][:n], pos)
    lifted.step(5)


def test_initial_conditions_are_checked(tiny):
    sim = gridsph.Simulation(tiny)
    n = sim.n_fluid
    with pytest.raises(gridsph.InputError, match=r"shape = \(3, 2\)"):
        sim.set_velocities(np.zeros((3, 2)))
    with pytest.raises(gridsph.InputError, match="dtype = float32"):
        sim.set_velocities(np.zeros((n, 2), dtype=np.float32))
    with pytest.raises(gridsph.InputError, match="not finite"):
        sim.set_positions(np.full((n, 2), np.nan))
    sim.set_velocities([[0.0, 0.0]] * n)  # a list is taken as float64
    sim.step(1)
    with pytest.raises(gridsph.InputError, match="before the first step"):
        sim.set_velocities(np.zeros((n, 2)))


def test_measures_as_arrays_and_as_csv(tmp_path):
    from conftest import SRC
    case = gridsph.Case(os.path.join(SRC, "cases", "hydrostatic_tank_2d.toml"))
    case["time.t_end"] = 0.01
    case["time.frame_every"] = 0
    sim = gridsph.Simulation(case, threads=1, out=tmp_path / "run")
    counts = []
    sim.run(every=20, callback=lambda s: counts.append(sum(len(t["t"]) for t in s.measures().values())))
    assert counts == sorted(counts) and counts[0] < counts[-1]  # they grow while it runs
    m = sim.measures()
    files = sorted(f[:-4] for f in os.listdir(tmp_path / "run" / "measure"))
    assert sorted(m) == files and files
    for name, table in m.items():
        lines = open(tmp_path / "run" / "measure" / f"{name}.csv").read().splitlines()
        assert lines[0].split(",") == list(table)
        rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
        assert rows.shape == (len(table["t"]), len(table))
        for c, col in enumerate(table):
            assert np.array_equal(rows[:, c], table[col], equal_nan=True), (name, col)
