#!/usr/bin/python3
"""The GPU machine's one script, bench/cuda_bench.sh, rehearsed end to end on the emulated device.

The first GPU run has minutes, not hours, and brings back only what lies under $OUT: a script
that breaks there wastes it. So CI runs the very same script here, against the CUDA backend on the
emulated device (gridsph_emulated, gridsph_tests_emu), on its small matrix, and checks:
  - it exits 0 and writes only under $OUT, as few files as come back from the device (8 at most,
    16 MiB each, plain names, at most two folders deep);
  - every part reports a summary line, within its time limit, and the whole within the budget;
  - the default test filter selects CUDA tests in the emulated program and none in a program with
    no CUDA device (where a filter such as 'Cuda*' used to select 0 tests and log success, or
    '*Cuda*' would count the no-device tests as passes); the script's own selection is > 0, and
    the merged XML holds exactly the tests that passed;
  - a bench row for every mode, on cuda and on the cpu, with a positive throughput.
Run by ctest (tests/CMakeLists.txt) with GRIDSPH_BIN, GRIDSPH_TESTS, GRIDSPH_SOURCE_DIR and,
optionally, GRIDSPH_HOST_TESTS (gridsph_tests of this build). Prints 'N passed, M failed'.
"""
import csv
import os
import re
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

SRC = os.environ["GRIDSPH_SOURCE_DIR"]
BIN = os.environ["GRIDSPH_BIN"]
TESTS = os.environ["GRIDSPH_TESTS"]
HOST_TESTS = os.environ.get("GRIDSPH_HOST_TESTS", "")
DEFAULT_FILTER = "*/Cuda_*"  # bench/cuda_bench.sh's default
# A few tests in two suites (two processes), cheap on the emulated device; the full selection
# already runs in CI as ctest's emu.* tests.
REHEARSAL_FILTER = ("Device/CudaBackend.InitialStateIsTheCpuState/*:Device/CudaBackend.CheckpointsMoveBetweenBackends/*"
                    ":Emulated/CudaBlockOrder.*/Cuda_grid_2D")
BUDGET = 540
results = []


def check(ok, what):
    results.append(bool(ok))
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    return ok


def listed(program, flt):
    out = subprocess.run([program, "--gtest_list_tests", f"--gtest_filter={flt}"], capture_output=True, text=True,
                         timeout=120).stdout
    names, suite = [], ""
    for line in out.splitlines():
        if line and not line.startswith(" "):
            suite = line.split()[0]
        elif line.startswith("  ") and line.strip():
            names.append(suite + line.split()[0])
    return names


# The default filter, on both kinds of test program.
emu = listed(TESTS, DEFAULT_FILTER)
check(len(emu) > 0, f"the default filter '{DEFAULT_FILTER}' selects {len(emu)} tests in the emulated test program")
check(any(n.startswith("Device/CudaBackend.") for n in emu) and any(n.startswith("Backends/Physics.") for n in emu),
      "... among them Device/CudaBackend.* and Backends/Physics.*/Cuda_*")
check(all(re.search(r"/Cuda_", n) for n in emu), "... and only CUDA combos")
if HOST_TESTS:
    host = listed(HOST_TESTS, DEFAULT_FILTER)
    check(len(host) == 0, f"it selects no test ({len(host)}) in gridsph_tests without a CUDA device "
          "(the script then fails instead of reporting success)")
    nodev = listed(HOST_TESTS, "*Cuda*")
    print(f"     (for comparison, '*Cuda*' selects {len(nodev)} there: the no-device tests)")

with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out")
    env = dict(os.environ, OUT=out, MATRIX="small", REHEARSAL="1", BUDGET=str(BUDGET), TEST_FILTER=REHEARSAL_FILTER,
               GRIDSPH_BIN=BIN, GRIDSPH_TESTS=TESTS, GRIDSPH_EMU_PROTECT="0", OMP_NUM_THREADS="2")
    t = time.monotonic()
    p = subprocess.run(["bash", os.path.join(SRC, "bench", "cuda_bench.sh")], env=env, capture_output=True, text=True,
                       timeout=BUDGET + 60, cwd=tmp)
    took = time.monotonic() - t
    print(p.stdout[-6000:])
    if p.returncode != 0:
        print(p.stderr[-3000:])
    check(p.returncode == 0, f"bench/cuda_bench.sh exits 0 on the emulated device (exit {p.returncode}, {took:.0f} s)")
    check(took <= BUDGET, f"it took {took:.0f} s, within its {BUDGET} s budget")

    # Only under $OUT, and only what the device's transport brings back.
    others = [f for f in os.listdir(tmp) if f != "out"]
    check(not others, f"nothing written outside $OUT in its working folder ({others})")
    files = []
    for d, _, fs in os.walk(out):
        files += [os.path.relpath(os.path.join(d, f), out) for f in fs]
    check(sorted(files) == ["bench.csv", "cuda_bench.log", "summary.txt", "tests.xml"], f"the files under $OUT: {sorted(files)}")
    check(len(files) <= 8 and all(re.fullmatch(r"[A-Za-z0-9._-]+(/[A-Za-z0-9._-]+){0,2}", f) for f in files)
          and all(os.path.getsize(os.path.join(out, f)) < 16 << 20 for f in files),
          "at most 8 files, plain names, at most two folders deep, each under 16 MiB")

    summary = open(os.path.join(out, "summary.txt")).read() if "summary.txt" in files else ""
    parts = re.findall(r"^PART (\d) (\w+): (\w+) in (\d+) s \(limit (\d+) s\)", summary, re.M)
    check([p[0] for p in parts] == ["1", "2", "3", "4", "5"], f"a summary line for each part: {[p[1] for p in parts]}")
    for no, name, status, sec, lim in parts:
        check(status == "ok", f"part {no} {name}: {status}")
        check(int(sec) <= int(lim), f"part {no} {name} took {sec} s, within its limit of {lim} s")
    check(sum(int(p[4]) for p in parts) <= BUDGET, "the parts' limits add up to at most the budget")
    m = re.search(r"^TESTS selected (\d+)", summary, re.M)
    selected = int(m.group(1)) if m else 0
    check(selected > 0, f"the script's test part selects {selected} tests (> 0)")
    m = re.search(r"^TESTS passed (\d+) failed (\d+) unfinished (\d+) of (\d+)", summary, re.M)
    check(m and int(m.group(1)) == selected and m.group(2) == "0" and m.group(3) == "0",
          f"all of them passed: {m.group(0) if m else 'no TESTS line'}")
    groups = re.findall(r"^  group (\S+): ", summary, re.M)
    check(len(groups) >= 2, f"one process per suite: {groups}")
    check(re.search(r"^DONE in \d+ s", summary, re.M), "the summary's last line")

    if "tests.xml" in files:
        root = ET.parse(os.path.join(out, "tests.xml")).getroot()
        cases = root.findall(".//testcase")
        bad = [c for c in cases if c.find("failure") is not None]
        check(root.tag == "testsuites" and len(cases) == selected and not bad,
              f"tests.xml: one <testsuites>, {len(cases)} test cases, {len(bad)} failures")

    rows = list(csv.DictReader(open(os.path.join(out, "bench.csv")))) if "bench.csv" in files else []
    for part, backend, dims in (("smoke", "cuda", "23"), ("bench", "cuda", "23"), ("bench", "cpu", "2")):
        for dim in dims:
            for mode in ("double", "single", "grid", "gridf"):
                r = [x for x in rows if (x["part"], x["backend"], x["mode"], x["dim"]) == (part, backend, mode, dim)]
                ok = len(r) == 1 and r[0]["rc"] == "0" and float(r[0]["particle_steps_per_s"] or 0) > 0
                check(ok, f"bench.csv: {part} {backend} {mode} {dim}D has a throughput")
    check(re.search(r"^RATIO cuda/cpu double 2D", summary, re.M), "the summary gives the cuda / cpu ratio")

# A budget too short for the work: the script must still end within it (plus the 5 s a timed-out
# command gets to exit), report every part, and say what it skipped instead of running past.
SHORT = 27  # part limits 1, 3, 5, 8, 8 s
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out")
    env = dict(os.environ, OUT=out, MATRIX="small", REHEARSAL="1", BUDGET=str(SHORT),
               TEST_FILTER=REHEARSAL_FILTER + ":Device/CudaBackend.MatchesCpuAfter200Steps/*",
               GRIDSPH_BIN=BIN, GRIDSPH_TESTS=TESTS, GRIDSPH_EMU_PROTECT="0", OMP_NUM_THREADS="2")
    t = time.monotonic()
    p = subprocess.run(["bash", os.path.join(SRC, "bench", "cuda_bench.sh")], env=env, capture_output=True, text=True,
                       timeout=SHORT + 120, cwd=tmp)
    took = time.monotonic() - t
    summary = open(os.path.join(out, "summary.txt")).read()
    print(summary[-3000:])
    parts = re.findall(r"^PART (\d) (\w+): (\w+) in (\d+) s \(limit (\d+) s\)", summary, re.M)
    check(p.returncode in (0, 1), f"with a {SHORT} s budget it ends by itself (exit {p.returncode}, {took:.0f} s)")
    check(took <= SHORT + 5 * len(parts) + 5, f"... within the budget and the commands' kill grace ({took:.0f} s)")
    check([x[0] for x in parts] == ["1", "2", "3", "4", "5"], "... with a summary line for every part")
    check(all(int(x[3]) <= int(x[4]) + 6 for x in parts), "... each part within its limit")
    skipped = len(re.findall(r"SKIPPED", summary))
    rows = list(csv.DictReader(open(os.path.join(out, "bench.csv"))))
    check(skipped > 0 and sum(r["rc"] == "skipped" for r in rows) == len(re.findall(r"^  (smoke|bench) .*SKIPPED", summary, re.M)),
          f"... saying what it skipped ({skipped} lines), the CSV alike")
    check(re.search(r"^DONE in \d+ s", summary, re.M), "... and its last line")

# A group that runs out of its time (GROUP_MAX, as a hung kernel would make it): its unfinished
# tests are re-run one by one, alone, with CUDA_LAUNCH_BLOCKING=1, and count by that result.
with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out")
    env = dict(os.environ, OUT=out, MATRIX="small", REHEARSAL="1", BUDGET=str(BUDGET), GROUP_MAX="1", RERUN_MAX="120",
               TEST_FILTER="Device/CudaBackend.MatchesCpuAfter200Steps/*",  # ~6 s in all, each 3D one ~1 s
               GRIDSPH_BIN=BIN, GRIDSPH_TESTS=TESTS, GRIDSPH_EMU_PROTECT="0", OMP_NUM_THREADS="2")
    p = subprocess.run(["bash", os.path.join(SRC, "bench", "cuda_bench.sh")], env=env, capture_output=True, text=True,
                       timeout=BUDGET + 60, cwd=tmp)
    summary = open(os.path.join(out, "summary.txt")).read()
    print("\n".join(l for l in summary.splitlines() if "group" in l or "rerun" in l or l.startswith("TESTS")))
    log = open(os.path.join(out, "cuda_bench.log")).read()
    reruns = re.findall(r"^  rerun (\S+) alone \(lost\), CUDA_LAUNCH_BLOCKING=1: (\w+)", summary, re.M)
    check(re.search(r"^  group Device/CudaBackend: .*out of time", summary, re.M), "a group past GROUP_MAX is stopped")
    check(reruns and all(r[1] == "passed" for r in reruns), f"its {len(reruns)} unfinished tests re-run alone and pass")
    check(log.count("$ env CUDA_LAUNCH_BLOCKING=1 ") == len(reruns), "... each in a process of its own, CUDA_LAUNCH_BLOCKING=1")
    m = re.search(r"^TESTS passed (\d+) failed (\d+) unfinished (\d+) of (\d+)", summary, re.M)
    check(m and m.group(1) == m.group(4) == "8" and m.group(2) == m.group(3) == "0", f"they count as passed: {m and m.group(0)}")
    cases = ET.parse(os.path.join(out, "tests.xml")).getroot().findall(".//testcase")
    check(len(cases) == len(reruns), f"tests.xml holds the re-runs' results ({len(cases)} test cases)")
    check(p.returncode == 0, f"and the script exits 0 (exit {p.returncode})")

n_ok = sum(results)
print(f"{n_ok} passed, {len(results) - n_ok} failed")
sys.exit(0 if n_ok == len(results) else 1)
