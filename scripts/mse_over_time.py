#!/usr/bin/python3
"""MSE of each mode against double over time windows, from a `gridsph compare` folder.

Usage: /usr/bin/python3 scripts/mse_over_time.py COMPARE_DIR [--window 0.5]
Reads COMPARE_DIR/<mode>/gauges.csv (or rep1/gauges.csv) and prints a markdown table: for each
time window, each mode's mean squared deviation from double of Z, H, E_kin / max E_kin(double)
and x_com / a. Shows how the modes' (chaotic) divergence from double grows after the impact.
"""
import argparse
import csv
import math
import os


def load(folder):
    for sub in ("gauges.csv", os.path.join("rep1", "gauges.csv")):
        p = os.path.join(folder, sub)
        if os.path.exists(p):
            with open(p) as f:
                return list(csv.DictReader(f))
    return None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--window", type=float, default=0.5)
    ap.add_argument("--a", type=float, default=0.05715)
    a = ap.parse_args()
    ref = load(os.path.join(a.dir, "double"))
    modes = [m for m in ("grid", "gridf", "single") if load(os.path.join(a.dir, m))]
    runs = {m: load(os.path.join(a.dir, m)) for m in modes}
    ek_max = max(float(r["E_kin"]) for r in ref)
    t_end = float(ref[-1]["t"])
    nwin = int(math.ceil(t_end / a.window - 1e-9))
    qty = [("Z", lambda r: float(r["Z"])), ("H", lambda r: float(r["H"])),
           ("E_kin", lambda r: float(r["E_kin"]) / ek_max), ("x_com/a", lambda r: float(r["x_com"]) / a.a)]
    head = "| window [s] | " + " | ".join(f"{q} {m}" for q, _ in qty for m in modes) + " |"
    print(head)
    print("|" + "---|" * (1 + len(qty) * len(modes)))
    for w in range(nwin):
        lo, hi = w * a.window, (w + 1) * a.window
        cells = []
        for _, f in qty:
            for m in modes:
                d = [(f(x) - f(y)) ** 2 for x, y in zip(runs[m], ref)
                     if lo < float(y["t"]) <= hi + 1e-12 and not math.isnan(f(x) - f(y))]
                cells.append(f"{sum(d) / len(d):.2e}" if d else "-")
        print(f"| {lo:.1f}-{hi:.1f} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
