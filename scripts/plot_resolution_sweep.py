#!/usr/bin/python3
"""Collects a resolution sweep (scripts/resolution_sweep.sh) into OUT/resolution_sweep.csv
and plots it against Martin & Moyce (1952).

Usage: /usr/bin/python3 scripts/plot_resolution_sweep.py OUT [--validation DIR] [--t-shift DT]

Reads OUT/dx_a<N>/gauges.csv, run.json and case.toml (and OUT/dx_a<N>.rc, the exit status
of gridsph run, for a run that did not start). For each run the simulated Z(T) and
H(T) are interpolated linearly at the experimental T (T + t_shift, when shifted; only the
experimental points inside the simulated T range count, and for the front only those with
Z_exp < x_wall/a, as the tank's far wall x_wall = tank.max[0] stops the simulated front while
the experiment's ran on). Writes
  OUT/resolution_sweep.csv  n (a/dx),dx,particles,status,steps,elapsed_s,t_shift,
                            z_points,z_mean_abs_dev,z_max_abs_dev,z_rms,
                            h_points,h_mean_abs_dev,h_max_abs_dev,h_rms
                            (deviation = simulated - experimental, in Z resp. H units)
  OUT/resolution_sweep.png  Z(T) and H(T) per resolution with the experimental points
Validation folder: --validation DIR, else $GRIDSPH_VALIDATION_DIR, else <repo>/validation, else
../shared/validation next to the repository root.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_compare import case_info, read_table, validation_dir  # noqa: E402

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

FIELDS = ["n", "dx", "particles", "status", "steps", "elapsed_s", "t_shift", "z_points", "z_mean_abs_dev",
          "z_max_abs_dev", "z_rms", "h_points", "h_mean_abs_dev", "h_max_abs_dev", "h_rms"]


def agreement(T_sim, v_sim, T_exp, v_exp, keep=None):
    T_sim, v_sim = np.asarray(T_sim), np.asarray(v_sim)
    ok = np.isfinite(T_sim) & np.isfinite(v_sim)
    T_sim, v_sim = T_sim[ok], v_sim[ok]
    T_exp, v_exp = np.asarray(T_exp), np.asarray(v_exp)
    sel = (T_exp >= T_sim.min()) & (T_exp <= T_sim.max()) if len(T_sim) else np.zeros(len(T_exp), bool)
    if keep is not None:
        sel &= keep
    if not sel.any():
        return 0, math.nan, math.nan, math.nan
    dev = np.interp(T_exp[sel], T_sim, v_sim) - v_exp[sel]
    return int(sel.sum()), float(np.mean(np.abs(dev))), float(np.max(np.abs(dev))), float(np.sqrt(np.mean(dev ** 2)))


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--validation")
    p.add_argument("--t-shift", type=float, default=0.0, help="added to the simulated T before comparing")
    args = p.parse_args(argv)
    vdir = validation_dir(args.validation)
    try:
        front = read_table(os.path.join(vdir, "martin_moyce_1952_front_n2.csv"))
        height = read_table(os.path.join(vdir, "martin_moyce_1952_height_n2.csv"))
    except OSError as e:
        print(f"plot_resolution_sweep: no Martin & Moyce data in {vdir}: {e}", file=sys.stderr)
        return 1
    names = {os.path.basename(d).removesuffix(".rc") for d in glob.glob(os.path.join(args.out, "dx_a*"))}
    runs = sorted((int(b[len("dx_a"):]), os.path.join(args.out, b)) for b in names if b[len("dx_a"):].isdigit())
    if not runs:
        print(f"plot_resolution_sweep: no {args.out}/dx_a*/ folders", file=sys.stderr)
        return 1
    rows = []
    fig, (az, ah) = plt.subplots(1, 2, figsize=(11, 4.5))
    for n, d in runs:
        run = {}
        if os.path.isfile(os.path.join(d, "run.json")):
            with open(os.path.join(d, "run.json")) as f:
                run = json.load(f)
        status = run.get("status", "missing")
        if not run and os.path.isfile(d + ".rc"):
            status = "exit_" + open(d + ".rc").read().strip()
        row = {"n": n, "status": status, "steps": run.get("steps", ""),
               "elapsed_s": run.get("wall_time_s", {}).get("loop", ""), "t_shift": args.t_shift,
               "particles": sum(run.get("particles", {}).values()) if run else ""}
        info = case_info(d)
        row["dx"] = info["a"] / n if info["a"] == info["a"] else ""
        gpath = os.path.join(d, "gauges.csv")
        if os.path.isfile(gpath):
            g = read_table(gpath)
            T = np.asarray(g["T"]) + args.t_shift
            keep = np.asarray(front["Z"]) < (info["x_wall"] / info["a"]) if info["x_wall"] else None
            row["z_points"], row["z_mean_abs_dev"], row["z_max_abs_dev"], row["z_rms"] = agreement(
                T, g["Z"], front["T"], front["Z"], keep)
            row["h_points"], row["h_mean_abs_dev"], row["h_max_abs_dev"], row["h_rms"] = agreement(
                T, g["H"], height["T"], height["H"])
            az.plot(T, g["Z"], label=f"a/{n} ({row['status']})")
            ah.plot(T, g["H"], label=f"a/{n}")
        rows.append(row)
    az.plot(front["T"], front["Z"], "ks", mfc="none", label="Martin & Moyce (1952)")
    ah.plot(height["T"], height["H"], "ks", mfc="none", label="Martin & Moyce (1952)")
    shift = f" + {args.t_shift:g}" if args.t_shift else ""
    az.set_xlabel(r"$T = t\sqrt{2g/a}$" + shift)
    az.set_ylabel(r"$Z = x_{front}/a$")
    ah.set_xlabel(r"$T = t\sqrt{2g/a}$" + shift)
    ah.set_ylabel(r"$H = h_{column}/(2a)$")
    for ax in (az, ah):
        ax.grid(alpha=0.3)
        ax.legend()
    az.set_title("Surge front")
    ah.set_title("Residual column height")
    fig.tight_layout()
    fig.savefig(os.path.join(args.out, "resolution_sweep.png"), dpi=120)
    plt.close(fig)
    with open(os.path.join(args.out, "resolution_sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: r.get(k, "") for k in FIELDS})
    print(os.path.join(args.out, "resolution_sweep.csv"))
    print(os.path.join(args.out, "resolution_sweep.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
