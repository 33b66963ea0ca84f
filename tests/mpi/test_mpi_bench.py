#!/usr/bin/python3
"""End-to-end tests of `mpirun -np N gridsph bench` and of the commands that refuse mpirun.

- `mpirun -np 2 gridsph bench --json` prints one JSON object (from the root) with the totals
  over both ranks (as many particles as the one-process bench) and a "ranks" array with each
  rank's halo, bytes and exchange figures;
- `mpirun -np 2 gridsph compare` / `check` exit 2 on every rank with one message.
Reads GRIDSPH_BIN (the program) and MPIEXEC (default "mpirun"); prints 'N passed, M failed'.
Skips (passes, saying so) when the program was built without MPI.
"""
import json
import os
import subprocess
import sys
import traceback

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
MPIEXEC = os.environ.get("MPIEXEC", "mpirun")
BENCH = ["bench", "--steps", "5", "--warmup", "2", "--json", "-j", "1"]
# Open MPI refuses root without these; one thread per rank on a small machine.
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMP_NUM_THREADS="1",
           OMPI_MCA_rmaps_base_oversubscribe="1")


def mpirun(n, args, timeout=600):
    return subprocess.run([MPIEXEC, "--oversubscribe", "-np", str(n), BIN] + args, capture_output=True, text=True,
                          env=ENV, timeout=timeout)


def last_json(stdout):
    lines = [l for l in stdout.splitlines() if l.startswith("{")]
    assert len(lines) == 1, "expected one JSON line (from the root only), got %d:\n%s" % (len(lines), stdout)
    return json.loads(lines[0])


def skip_reason():
    """Why these tests cannot run here, or None. Only the two definite cases skip: no mpirun, or
    a gridsph built without MPI (it runs N independent copies, each printing its own JSON
    without "ranks_count"); any other failure is left to the tests to report."""
    try:
        r = mpirun(2, BENCH)
    except FileNotFoundError:
        return "%s not found" % MPIEXEC
    lines = [l for l in r.stdout.splitlines() if l.startswith("{")]
    if r.returncode == 0 and len(lines) == 2 and all("ranks_count" not in json.loads(l) for l in lines):
        return "gridsph was built without MPI"
    return None


def test_bench_two_ranks_reports_per_rank_and_totals():
    single = subprocess.run([BIN] + BENCH, capture_output=True, text=True, env=ENV, timeout=600)
    assert single.returncode == 0, single.stderr
    one = last_json(single.stdout)
    assert "ranks" not in one and "ranks_count" not in one, "a one-process bench's JSON must be unchanged"

    r = mpirun(2, BENCH)
    assert r.returncode == 0, r.stdout + r.stderr
    j = last_json(r.stdout)
    assert j["ranks_count"] == 2
    assert j["fixed_decomposition"] is True
    assert j["particles"] == one["particles"], (j["particles"], one["particles"])
    assert j["particles_fluid"] == one["particles_fluid"]
    assert j["particles_boundary"] == one["particles_boundary"]
    assert j["steps"] == 5 and j["warmup"] == 2
    ranks = j["ranks"]
    assert [x["rank"] for x in ranks] == [0, 1]
    assert sum(x["particles_fluid"] for x in ranks) == one["particles_fluid"]
    for x in ranks:
        for key in ("particles_boundary", "seconds", "particle_steps_per_s", "halo_particles_per_step",
                    "migrated_per_step", "bytes_sent_per_step", "exchange_seconds", "exchange_share"):
            assert key in x, key
        assert x["steps"] == 5
        assert x["halo_particles_per_step"] > 0 and x["bytes_sent_per_step"] > 0, x
        assert 0 <= x["exchange_share"] <= 1, x
        assert x["seconds"] <= j["seconds"] + 1e-12  # the total's time is the slowest rank's
    for key in ("fluid", "step_time", "compute_time"):
        assert j["imbalance"][key] >= 1.0, j["imbalance"]
    # the human-readable block and the table come from the root only
    assert r.stdout.count("bench       ") == 1, r.stdout
    assert "fixed decomposition" in r.stdout and "imbalance" in r.stdout


def test_bench_two_modes_under_mpirun():
    r = mpirun(2, BENCH + ["-p", "double,grid"])
    assert r.returncode == 0, r.stdout + r.stderr
    j = last_json(r.stdout)
    assert j["ranks_count"] == 2 and len(j["modes"]) == 2
    for m in j["modes"]:
        assert len(m["ranks"]) == 2 and "imbalance" in m


def refuses(command_args, name):
    r = mpirun(2, command_args, timeout=120)
    assert r.returncode == 2, (r.returncode, r.stdout, r.stderr)
    msg = "gridsph %s runs in one process; under mpirun only `gridsph run` and `gridsph bench` are decomposed" % name
    assert r.stderr.count(msg) == 1, r.stderr  # one message, from the root


def test_compare_refuses_under_mpirun():
    refuses(["compare", "--threads", "1"], "compare")


def test_check_refuses_under_mpirun():
    refuses(["check"], "check")


def main():
    why = skip_reason()
    if why:
        print("skipped: %s\n0 passed, 0 failed" % why)
        return 0
    tests = [(k, v) for k, v in sorted(globals().items()) if k.startswith("test_") and callable(v)]
    passed = failed = 0
    for name, fn in tests:
        try:
            fn()
            passed += 1
            print("PASS", name)
        except Exception:
            failed += 1
            print("FAIL", name)
            traceback.print_exc()
    print("%d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
