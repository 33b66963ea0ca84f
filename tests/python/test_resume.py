"""Checkpoint and resume from Python, and Ctrl-C: each continues bit for bit."""
import _thread
import os
import threading

import numpy as np

import gridsph
from conftest import tiny_case


def final_state(sim):
    p = sim.particles()
    return sim.time, sim.steps, p["position"], p["velocity"], sim.gauges()


def uninterrupted(t_end=0.02):
    sim = gridsph.Simulation(tiny_case(t_end), precision="grid")
    sim.run()
    return final_state(sim)


def same(a, b):
    assert a[0] == b[0] and a[1] == b[1]
    assert np.array_equal(a[2], b[2]) and np.array_equal(a[3], b[3])


def test_checkpoint_and_resume(tmp_path):
    ref = uninterrupted()
    sim = gridsph.Simulation(tiny_case(), precision="grid")
    sim.step(120)
    sim.checkpoint(tmp_path / "c.bin")
    del sim
    back = gridsph.Simulation.resume(tmp_path / "c.bin", case=tiny_case(), precision="grid")
    assert back.steps == 120 and back.precision == "grid"
    back.run()
    same(final_state(back), ref)
    # The gauges after the checkpoint are those of the uninterrupted run.
    g, g_ref = back.gauges(), ref[4]
    k = len(g["t"])
    assert np.array_equal(g["x_front"], g_ref["x_front"][-k:])


def test_resume_a_run_folder(tmp_path):
    ref = uninterrupted()
    out = tmp_path / "run"
    sim = gridsph.Simulation(tiny_case(), precision="grid", out=out)
    sim.step(150)
    sim.checkpoint(out / "checkpoint.bin")
    del sim
    back = gridsph.Simulation.resume(out / "checkpoint.bin", out=out)  # the folder's case.toml
    back.run()
    same(final_state(back), ref)
    full = tmp_path / "full"
    gridsph.Simulation(tiny_case(), precision="grid", out=full).run()
    assert open(out / "gauges.csv").read() == open(full / "gauges.csv").read()


def test_ctrl_c_raises_keyboard_interrupt_with_the_state_intact(tmp_path):
    # 0.3 s of simulated time: about 0.3 s of stepping on a 2020s core, so that the Ctrl-C after
    # 0.05 s comes while it steps (the default 0.02 s of the tiny case ran in 0.03 s)
    ref = uninterrupted(0.3)
    sim = gridsph.Simulation(tiny_case(0.3), precision="grid", out=tmp_path / "run")
    # Ctrl-C as the terminal sends it, while the simulation steps (the GIL released).
    timer = threading.Timer(0.05, _thread.interrupt_main)
    timer.start()
    try:
        sim.step(10**9)
        raise AssertionError("not interrupted")
    except KeyboardInterrupt:
        pass
    timer.join()
    assert 0 < sim.steps and not sim.finished
    assert os.path.exists(tmp_path / "run" / "checkpoint.bin")  # resumable from the folder too
    back = gridsph.Simulation.resume(tmp_path / "run" / "checkpoint.bin")  # the folder's case.toml
    assert back.steps == sim.steps
    sim.run()
    same(final_state(sim), ref)
    back.run()
    same(final_state(back), ref)


def test_resumed_measures_continue_the_uninterrupted_ones(tmp_path):
    from conftest import SRC
    case = gridsph.Case(os.path.join(SRC, "cases", "hydrostatic_tank_2d.toml"))
    case["time.t_end"] = 0.01
    ref = gridsph.Simulation(case, threads=1)
    ref.run()
    sim = gridsph.Simulation(case, threads=1)
    sim.step(37)
    sim.checkpoint(tmp_path / "c.bin")
    back = gridsph.Simulation.resume(tmp_path / "c.bin", case=case, threads=1)
    back.run()
    before, after, whole = sim.measures(), back.measures(), ref.measures()
    assert whole and sorted(after) == sorted(whole)
    for name, table in whole.items():
        for col, values in table.items():
            joined = np.concatenate([before[name][col], after[name][col]])
            assert np.array_equal(joined, values, equal_nan=True), (name, col, len(joined), len(values))
