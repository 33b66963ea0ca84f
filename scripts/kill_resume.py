#!/usr/bin/python3
"""Kill a `gridsph run` with SIGKILL at random moments, resume it each time, and check that the
result is bit-identical to an uninterrupted run of the same case and options.

Used by the CI robustness test (tests/cli/test_cli_robustness.py, a 0.06 s run) and, by hand, at
the paper's horizon:

  /usr/bin/python3 scripts/kill_resume.py --bin build/gridsph --out runs/kill_100s \\
      --reference runs/table2_100s/grid --kills 3 --seed 20261216 -- \\
      cases/dam_break_2d.toml --precision grid --threads 1 --t-end 100 \\
      --set time.output_interval=0.01 --set time.frame_every=500 --set time.checkpoint_interval=5

With --reference the uninterrupted run is an existing folder made with the same case and options
(for example the grid run of a `gridsph compare`, whose runs are plain `run`s); without it the
script makes one first (OUT_ref). The kills fall at uniform random fractions of the expected
duration (the reference's wall time from run.json when known, else --duration), so that each kill loses the
time since the last periodic checkpoint (time.checkpoint_interval) and nothing else.

Compared byte for byte: gauges.csv, lost_particles.csv and every frame of the reference.
Exit 0 when identical, 1 when a file differs, 2 on bad use. Prints one line per kill.
"""
import argparse
import filecmp
import json
import os
import random
import shutil
import subprocess
import sys
import time


def compared_files(ref):
    names = ["gauges.csv", "lost_particles.csv"]
    frames = os.path.join(ref, "frames")
    if os.path.isdir(frames):
        names += ["frames/" + f for f in sorted(os.listdir(frames)) if f.startswith("frame_")]
    return [n for n in names if os.path.exists(os.path.join(ref, n))]


def differing_files(ref, out, names=None):
    """The files of `names` (default: compared_files(ref)) that are missing in out or differ."""
    return [n for n in (compared_files(ref) if names is None else names)
            if not os.path.exists(os.path.join(out, n)) or
            not filecmp.cmp(os.path.join(ref, n), os.path.join(out, n), shallow=False)]


def wall_seconds(run_dir):
    """The whole run's wall time from run.json (wall_time_s.total): it sets when the kills fall."""
    try:
        with open(os.path.join(run_dir, "run.json")) as f:
            return float(json.load(f)["wall_time_s"]["total"])
    except (OSError, KeyError, ValueError):
        return None


def kill_and_resume(binary, out, run_args, duration, kills, rng, log=print, lo=0.1, hi=0.3):
    """Start `binary run --out OUT RUN_ARGS`, SIGKILL it `kills` times at rng.uniform(lo, hi) x
    duration after each (re)start, resume it each time, and wait for it to end. Returns
    (exit code of the last part, number of kills)."""
    quiet = ["--quiet"]
    start = [binary, "run", "--out", out] + run_args
    p = subprocess.Popen(start, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    done = 0
    while done < kills:
        wait = rng.uniform(lo, hi) * duration
        t0 = time.time()
        while time.time() - t0 < wait and p.poll() is None:
            time.sleep(min(0.05, wait))
        if p.poll() is not None:
            break
        p.kill()
        p.wait()
        done += 1
        if os.path.exists(os.path.join(out, "checkpoint.bin")):
            log("kill %d after %.1f s: resumed from its checkpoint" % (done, wait))
            p = subprocess.Popen([binary, "run", "--resume", out] + quiet, stdout=subprocess.DEVNULL,
                                 stderr=subprocess.DEVNULL)
        else:  # killed before the first checkpoint: nothing to resume, start again
            log("kill %d after %.1f s: before the first checkpoint, started again" % (done, wait))
            shutil.rmtree(out)
            p = subprocess.Popen(start, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return p.wait(), done


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="build/gridsph")
    ap.add_argument("--out", required=True, help="folder of the killed and resumed run (replaced)")
    ap.add_argument("--reference", help="uninterrupted run folder with the same case and options")
    ap.add_argument("--kills", type=int, default=3)
    ap.add_argument("--seed", type=int, default=20261216)
    ap.add_argument("--duration", type=float, help="expected run time [s] when there is no reference run.json")
    ap.add_argument("--check-only", action="store_true",
                    help="run nothing: compare OUT with --reference (a kill run made before its reference finished)")
    ap.add_argument("run_args", nargs=argparse.REMAINDER, help="-- then the case and options of gridsph run")
    a = ap.parse_args()
    args = [x for x in a.run_args if x != "--"] if a.run_args[:1] == ["--"] else a.run_args
    if a.kills < 1:
        ap.error("--kills must be at least 1")
    ref = a.reference
    if a.check_only:
        if ref is None:
            ap.error("--check-only needs --reference")
        return report(ref, a.out)
    if ref is None:
        ref = a.out.rstrip("/") + "_ref"
        t0 = time.time()
        r = subprocess.run([a.bin, "run", "--out", ref, "--overwrite", "--quiet"] + args)
        if r.returncode != 0:
            print("kill_resume: the uninterrupted run failed (exit %d)" % r.returncode, file=sys.stderr)
            return 1
        print("reference run: %.1f s" % (time.time() - t0))
    duration = (wall_seconds(ref) if os.path.isdir(ref) else None) or a.duration
    if not duration or duration <= 0:
        ap.error("no run.json in the reference with its wall time: give --duration")
    if os.path.exists(a.out):
        shutil.rmtree(a.out)
    t0 = time.time()
    rc, kills = kill_and_resume(a.bin, a.out, args + ["--quiet"], duration, a.kills, random.Random(a.seed))
    print("killed %d times; the last part ended with exit %d after %.1f s in all" % (kills, rc, time.time() - t0))
    if rc != 0:
        return 1
    if not os.path.exists(os.path.join(ref, "run.json")):
        print("the reference %s is not finished: compare later with --check-only" % ref)
        return 0
    return report(ref, a.out)


def report(ref, out):
    names = compared_files(ref)
    if not names:
        print("nothing to compare in %s" % ref)
        return 1
    diff = differing_files(ref, out, names)
    if diff:
        print("DIFFERENT from %s: %s" % (ref, ", ".join(diff[:10])))
        return 1
    frames = sum(n.startswith("frames/") for n in names)
    print("bit-identical to %s: %s and %d frames" % (ref, ", ".join(n for n in names if "/" not in n), frames))
    return 0


if __name__ == "__main__":
    sys.exit(main())
