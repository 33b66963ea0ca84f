#!/usr/bin/python3
"""End-to-end robustness of `gridsph`: bad command-line values, cases a mode cannot represent,
particles that leave the domain, damaged checkpoints, unwritable or full output folders, and runs
killed with SIGKILL and resumed.

Run by ctest with GRIDSPH_BIN and GRIDSPH_SOURCE_DIR set; prints 'N passed, M failed'.
"""
import csv
import filecmp
import json
import os
import random
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import traceback

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
sys.path.insert(0, os.path.join(SRC, "scripts"))
import kill_resume  # noqa: E402  (scripts/kill_resume.py)
TMP = tempfile.mkdtemp(prefix="gridsph_robust_")
SHORT = ["--set", "time.t_end=0.04", "--set", "time.output_interval=0.005", "--set", "time.frame_every=1",
         "--threads", "1", "--quiet"]
# A column in a domain without walls: it falls out of the bottom of the domain within ~0.07 s.
FREE_FALL = """
[case]
name = "free_fall"
dimension = 2
[domain]
min = [-0.05, -0.02]
max = [0.1, 0.15]
[resolution]
dx = 0.005
[[fluid]]
min = [0.0, 0.0]
max = [0.05, 0.1]
[physics]
h_max = 0.1
[time]
t_end = 0.25
output_interval = 0.01
frame_every = 1
[run]
threads = 1
"""


def run(args, **kw):
    return subprocess.run([BIN] + args, capture_output=True, text=True, **kw)


def write(path, text):
    with open(path, "w") as f:
        f.write(text)
    return path


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def same_files(a, b, names):
    for n in names:
        assert filecmp.cmp(os.path.join(a, n), os.path.join(b, n), shallow=False), n


def test_bad_command_line_values_exit_2_naming_the_flag():
    out = os.path.join(TMP, "never")
    cases = [
        (["run", "--t-end", "-1"], "--t-end"), (["run", "--t-end", "nan"], "--t-end"), (["run", "--t-end", "0"], "--t-end"),
        (["run", "--threads", "-1"], "--threads"), (["run", "--max-steps", "-2"], "--max-steps"),
        (["run", "--precision", "quad"], "--precision"), (["run", "--backend", "gpu"], "--backend"),
        (["compare", "--repeat", "0"], "--repeat"), (["compare", "--modes", "double,x"], "--modes"),
        (["compare", "--t-end", "inf"], "--t-end"), (["compare", "--threads", "-4"], "--threads"),
        (["bench", "--steps", "0"], "--steps"), (["bench", "--warmup", "-1"], "--warmup"),
        (["bench", "--particles", "-5"], "--particles"), (["bench", "--particles", "nan"], "--particles"),
        (["bench", "--precision", "x"], "--precision"), (["bench", "--threads", "-3"], "--threads"),
        (["run", "--set", "time.t_end=-1"], "time.t_end"), (["run", "--set", "run.max_lost_fraction=2"], "max_lost_fraction"),
        (["run", "--set", "physics.rho_max=10"], "rho_max"),
    ]
    for args, flag in cases:
        extra = ["--out", out] if args[0] in ("run", "compare") else []
        r = run(args + extra)
        assert r.returncode == 2, (args, r.returncode, r.stderr)
        assert flag in r.stderr and "error" in r.stderr, (args, r.stderr)
        assert not os.path.exists(out), args


def test_case_too_far_from_the_origin_is_refused_per_mode():
    far = ["--set", "case.origin=[5715.0, 5715.0]"]  # 1e5 a: single cannot resolve dx/10 there
    r = run(["check", "--set", 'run.precision="single"'] + far)
    assert r.returncode == 2 and "case.origin" in r.stderr and "single" in r.stderr, r.stderr
    for mode in ("double", "grid", "gridf"):
        r = run(["check", "--set", 'run.precision="%s"' % mode] + far)
        assert r.returncode == 0, (mode, r.stderr)
    r = run(["compare", "--modes", "double,single", "--out", os.path.join(TMP, "far_cmp"), "--no-plots"] + far)
    assert r.returncode == 2 and "case.origin" in r.stderr, r.stderr
    assert not os.path.exists(os.path.join(TMP, "far_cmp", "double")), "nothing may run before the refusal"
    r = run(["check", "--set", "case.origin=[1e13, 0.0]"])
    assert r.returncode == 2 and "case.origin" in r.stderr, r.stderr


def test_particles_leaving_the_domain_are_removed_and_recorded():
    case = write(os.path.join(TMP, "free_fall.toml"), FREE_FALL)
    out = os.path.join(TMP, "fall_all")
    r = run(["run", case, "--out", out, "--quiet", "--set", "run.max_lost_fraction=1"])
    assert r.returncode == 0, r.stderr
    info = json.load(open(os.path.join(out, "run.json")))
    lost = rows(os.path.join(out, "lost_particles.csv"))
    n0 = info["particles"]["fluid_initial"]
    assert info["status"] == "completed" and info["particles_lost"] == n0 == len(lost), (info, len(lost))
    assert info["particles"]["fluid"] == 0
    ids = [int(float(x["id"])) for x in lost]
    assert sorted(ids) == list(range(n0)), "every particle exactly once"
    assert all(float(x["y"]) < -0.02 and x["reason"] == "1" for x in lost)
    steps = [int(float(x["step"])) for x in lost]
    assert steps == sorted(steps), "in step order"
    # Past run.max_lost_fraction (default 1 %) the run stops with exit 3, everything kept.
    out2 = os.path.join(TMP, "fall_default")
    r = run(["run", case, "--out", out2, "--quiet"])
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "max_lost_fraction" in r.stderr and "lost_particles.csv" in r.stderr, r.stderr
    info = json.load(open(os.path.join(out2, "run.json")))
    assert info["status"] == "failed" and 0 < info["particles_lost"] <= n0
    assert len(rows(os.path.join(out2, "lost_particles.csv"))) == info["particles_lost"]
    assert len(rows(os.path.join(out2, "gauges.csv"))) >= 1


def test_density_out_of_range_removes_particles():
    # The hydrostatic tank's bottom is compressed by 0.14 %: a ceiling below that removes it.
    out = os.path.join(TMP, "rho_max")
    r = run(["run", os.path.join(SRC, "cases", "hydrostatic_tank_2d.toml"), "--out", out, "--quiet", "--t-end", "0.01",
             "--set", "physics.rho_max=1000.5", "--set", "run.max_lost_fraction=1", "--threads", "1"])
    assert r.returncode == 0, r.stderr
    lost = rows(os.path.join(out, "lost_particles.csv"))
    assert lost and all(x["reason"] == "2" and float(x["rho"]) > 1000.5 for x in lost), lost[:3]


def test_resume_with_particles_lost_is_bit_identical():
    case = write(os.path.join(TMP, "free_fall_r.toml"), FREE_FALL.replace("t_end = 0.25", "t_end = 0.12"))
    sets = ["--set", "run.max_lost_fraction=1", "--quiet"]
    ref = os.path.join(TMP, "fall_ref")
    assert run(["run", case, "--out", ref] + sets).returncode == 0
    nref = len(rows(os.path.join(ref, "lost_particles.csv")))
    assert nref > 0
    part = os.path.join(TMP, "fall_part")
    # stop in the middle of the losses
    r = run(["run", case, "--out", part, "--max-steps", "1000"] + sets)
    assert r.returncode == 130, r.stderr
    assert 0 < len(rows(os.path.join(part, "lost_particles.csv"))) < nref
    assert run(["run", "--resume", part, "--quiet"]).returncode == 0
    same_files(ref, part, ["gauges.csv", "lost_particles.csv", "checkpoint.bin"])


def test_resuming_a_completed_run_changes_nothing():
    """A run killed after its last checkpoint, before it exits, is resumed from the checkpoint of
    a completed run: that must end exactly as the run did (the checkpoint was once taken after
    the last density pass, whose half kick a resume then applied again)."""
    sets = ["--precision", "grid", "--set", "time.t_end=0.03", "--set", "time.output_interval=0.005",
            "--set", "time.frame_every=2", "--set", "time.checkpoint_interval=0.004", "--threads", "1", "--quiet"]
    ref = os.path.join(TMP, "done_ref")
    assert run(["run", "--out", ref] + sets).returncode == 0
    again = os.path.join(TMP, "done_again")
    shutil.copytree(ref, again)
    assert run(["run", "--resume", again, "--quiet"]).returncode == 0
    same_files(ref, again, ["checkpoint.bin", "gauges.csv", "lost_particles.csv"])
    assert kill_resume.differing_files(ref, again) == []


def test_damaged_checkpoints_exit_2_naming_the_file():
    base = os.path.join(TMP, "ckpt")
    r = run(["run", "--out", base, "--max-steps", "50"] + SHORT)
    assert r.returncode == 130
    good = open(os.path.join(base, "checkpoint.bin"), "rb").read()
    variants = {
        "truncated": good[: len(good) // 2],
        "flipped": good[:200] + bytes([good[200] ^ 0x40]) + good[201:],
        "version": good[:8] + bytes([99, 0, 0, 0]) + good[12:],
        "not a checkpoint": b"hello world, not a checkpoint at all" * 4,
        "empty": b"",
    }
    for what, data in variants.items():
        d = os.path.join(TMP, "ckpt_" + what.replace(" ", "_"))
        shutil.copytree(base, d)
        with open(os.path.join(d, "checkpoint.bin"), "wb") as f:
            f.write(data)
        before = open(os.path.join(d, "run.json")).read()
        r = run(["run", "--resume", d, "--quiet"])
        assert r.returncode == 2, (what, r.returncode, r.stderr)
        assert "checkpoint.bin" in r.stderr, (what, r.stderr)
        assert open(os.path.join(d, "run.json")).read() == before, what  # nothing already written is lost


def test_unwritable_output_folder_is_refused_before_the_run():
    for out in ("/proc/gridsph_cannot_be_here", "/dev/null/sub"):
        r = run(["run", "--out", out] + SHORT)
        assert r.returncode == 2 and "output folder" in r.stderr, (out, r.stderr)


def test_full_disk_mid_run_exits_3_with_complete_rows():
    out = os.path.join(TMP, "full")

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # writes past the limit fail with EFBIG
        resource.setrlimit(resource.RLIMIT_FSIZE, (8192, 8192))

    r = subprocess.run([BIN, "run", "--out", out, "--set", "time.frame_every=0", "--t-end", "0.3", "--quiet",
                        "--threads", "1"], capture_output=True, text=True, preexec_fn=limit, restore_signals=False)
    assert r.returncode == 3, (r.returncode, r.stderr)
    assert "writing the output failed" in r.stderr, r.stderr
    text = open(os.path.join(out, "gauges.csv")).read()
    assert text.endswith("\n"), "no half row"
    g = rows(os.path.join(out, "gauges.csv"))
    assert len(g) > 10 and all(len(x) == len(g[0]) for x in g)
    assert json.load(open(os.path.join(out, "run.json")))["status"] == "failed"


def test_killed_runs_resume_bit_identical():
    """grid mode, periodic checkpoints, SIGKILL three times at random moments, resume each time
    (scripts/kill_resume.py, which also makes the 100 s version of this test)."""
    sets = ["--precision", "grid", "--set", "time.t_end=0.06", "--set", "time.output_interval=0.005",
            "--set", "time.frame_every=2", "--set", "time.checkpoint_interval=0.004", "--threads", "1", "--quiet"]
    ref = os.path.join(TMP, "kill_ref")
    t0 = time.time()
    assert run(["run", "--out", ref] + sets).returncode == 0
    duration = time.time() - t0
    out = os.path.join(TMP, "kill")
    rc, kills = kill_resume.kill_and_resume(BIN, out, sets, duration, 3, random.Random(20261216),
                                            log=lambda s: None, lo=0.25, hi=0.6)
    assert rc == 0
    assert kills >= 1, "the run was never killed"
    assert kill_resume.differing_files(ref, out) == []
    same_files(ref, out, ["checkpoint.bin"])
    print("  killed %d times" % kills)


def test_check_estimates_the_steps_within_20_percent():
    short = ["--set", "time.t_end=0.2", "--set", "run.threads=1"]
    r = run(["check"] + short)
    est = float(r.stdout.split("about")[2].split("steps")[0])
    out = os.path.join(TMP, "steps")
    assert run(["run", "--out", out, "--quiet", "--set", "time.frame_every=0"] + short).returncode == 0
    steps = json.load(open(os.path.join(out, "run.json")))["steps"]
    print("  estimated %d, took %d" % (est, steps))
    assert abs(est / steps - 1) <= 0.2, (est, steps)


if __name__ == "__main__":
    passed = failed = 0
    only = sys.argv[1:]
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
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
