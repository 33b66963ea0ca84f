#!/usr/bin/python3
"""Collects an origin sweep (scripts/origin_sweep.sh) into OUT/origin_sweep.csv and plots it.

Usage: /usr/bin/python3 scripts/plot_origin_sweep.py OUT

Reads OUT/origin_<k>/compare.csv (k = the translation in units of a; every MSE there is against
the untranslated double run) and each run's run.json. Writes
  OUT/origin_sweep.csv  k,origin_m,mode,status,particles,steps,elapsed_s,mse,mse_pre_impact,
                        max_abs_dev,mse_H,mse_xcom,n_times,message
                        (status from run.json; "no_compare" when gridsph compare wrote no
                        compare.csv for that translation)
  OUT/origin_sweep.png  MSE of Z against k, log-log (k = 0 drawn at the left edge; a run that
                        did not complete, failed or interrupted, is marked with an x at its
                        value over the output times it reached)
"""
import csv
import glob
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"double": "tab:blue", "grid": "tab:green", "single": "tab:red", "gridf": "tab:orange"}
FIELDS = ["k", "origin_m", "mode", "status", "particles", "steps", "elapsed_s", "mse", "mse_pre_impact",
          "max_abs_dev", "mse_H", "mse_xcom", "n_times", "message"]


def collect(out):
    rows = []
    for d in glob.glob(os.path.join(out, "origin_*")):
        if not os.path.isdir(d):
            continue
        k = float(os.path.basename(d)[len("origin_"):])
        cmp = os.path.join(d, "compare.csv")
        if not os.path.isfile(cmp):
            rc = open(d + ".rc").read().strip() if os.path.isfile(d + ".rc") else "?"
            rows.append({"k": k, "mode": "", "status": "no_compare", "message": f"gridsph compare exited {rc}"})
            continue
        with open(cmp, newline="") as f:
            for r in csv.DictReader(f):
                run = {}
                rj = os.path.join(d, r.get("dir") or r["mode"], "run.json")
                if os.path.isfile(rj):
                    with open(rj) as f2:
                        run = json.load(f2)
                origin = run.get("case", {}).get("origin", [float("nan")])[0]
                row = {key: r.get(key, "") for key in FIELDS if key in r}
                row.update({"k": k, "origin_m": origin, "status": run.get("status", r.get("status", "")),
                            "message": (run.get("message") or "").replace(",", ";").replace("\n", " ")})
                rows.append(row)
    rows.sort(key=lambda r: (r["k"], r.get("mode", "")))
    return rows


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[0]
    rows = collect(out)
    if not rows:
        print(f"plot_origin_sweep: no {out}/origin_*/compare.csv", file=sys.stderr)
        return 1
    with open(os.path.join(out, "origin_sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in FIELDS})

    ks = sorted({r["k"] for r in rows if r["k"] > 0})
    k0 = (min(ks) / 10) if ks else 1.0  # where k = 0 is drawn
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for mode in sorted({r["mode"] for r in rows if r["mode"]}, key=lambda m: list(COLORS).index(m) if m in COLORS else 9):
        pts = [(r["k"] if r["k"] > 0 else k0, float(r["mse"]), r["status"]) for r in rows if r["mode"] == mode
               and r.get("mse") not in (None, "", "nan") and float(r["mse"]) > 0]
        if not pts:
            continue
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=COLORS.get(mode), label=mode)
        bad = [p for p in pts if p[2] != "completed"]
        if bad:
            ax.plot([p[0] for p in bad], [p[1] for p in bad], "x", color="k", ms=10, mew=2)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ticks = [k0] + ks
    ax.set_xticks(ticks, ["0"] + [f"1e{int(round(math.log10(k)))}" if k > 0 else "0" for k in ks])
    ax.set_xlabel("translation of the case [a]")
    ax.set_ylabel("MSE of Z against the untranslated double run")
    ax.set_title("Origin sweep (x: run did not complete)")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "origin_sweep.png"), dpi=120)
    plt.close(fig)
    print(os.path.join(out, "origin_sweep.csv"))
    print(os.path.join(out, "origin_sweep.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
