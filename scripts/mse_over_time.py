#!/usr/bin/python3
"""MSE of each mode against double over time windows, with the chaos floor, from a
`gridsph compare` folder.

Usage: /usr/bin/python3 scripts/mse_over_time.py COMPARE_DIR [--window 0.5] [--a A]
Reads COMPARE_DIR/<mode>/gauges.csv (or <mode>/rep1/gauges.csv) for double, grid, gridf and
single, and the floor's perturbed double runs COMPARE_DIR/floor, floor_2, ... when present, and
prints a markdown table: for each time window (t_lo, t_hi], each mode's mean squared deviation
from double of Z, H, E_kin / max E_kin(double) and x_com / a; with a floor, also the floor (the
mean over its runs) and each mode / floor. A mode / floor near 1 is as close to double as
double perturbed by one ulp: the flow has forgotten the difference. gridsph compare writes the
same per window into compare_windows.csv; this script redoes it for any window width.
a: --a, else gauges.a of COMPARE_DIR/case.toml (or double/case.toml), else 0.05715.
"""
import argparse
import csv
import math
import os
import tomllib


def load(folder):
    for sub in ("gauges.csv", os.path.join("rep1", "gauges.csv")):
        p = os.path.join(folder, sub)
        if os.path.exists(p):
            with open(p) as f:
                return list(csv.DictReader(f))
    return None


def case_a(d):
    for p in (os.path.join(d, "case.toml"), os.path.join(d, "double", "case.toml"),
              os.path.join(d, "double", "rep1", "case.toml")):
        if os.path.isfile(p):
            with open(p, "rb") as f:
                return float(tomllib.load(f).get("gauges", {}).get("a", 0.05715))
    return 0.05715


def fmt(v):
    return "-" if v is None or v != v else f"{v:.2e}"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir")
    ap.add_argument("--window", type=float, default=0.5)
    ap.add_argument("--a", type=float, default=None)
    a = ap.parse_args()
    length = a.a if a.a else case_a(a.dir)
    ref = load(os.path.join(a.dir, "double"))
    if not ref:
        raise SystemExit(f"mse_over_time: no {a.dir}/double/gauges.csv")
    modes = [m for m in ("grid", "gridf", "single") if load(os.path.join(a.dir, m))]
    runs = {m: load(os.path.join(a.dir, m)) for m in modes}
    members = []
    k = 1
    while True:
        r = load(os.path.join(a.dir, "floor" if k == 1 else f"floor_{k}"))
        if not r:
            break
        members.append(r)
        k += 1
    ek_max = max(float(r["E_kin"]) for r in ref)
    t_end = float(ref[-1]["t"])
    nwin = int(math.ceil(t_end / a.window - 1e-9))
    qty = [("Z", lambda r: float(r["Z"])), ("H", lambda r: float(r["H"])),
           ("E_kin", lambda r: float(r["E_kin"]) / ek_max), ("x_com/a", lambda r: float(r["x_com"]) / length)]

    def mse(run, f, lo, hi):
        d = [(f(x) - f(y)) ** 2 for x, y in zip(run, ref)
             if lo < float(y["t"]) <= hi + 1e-12 and not math.isnan(f(x) - f(y))]
        return sum(d) / len(d) if d else None

    cols = []
    for q, _ in qty:
        cols += [f"{q} {m}" for m in modes]
        if members:
            cols += [f"{q} floor"] + [f"{q} {m}/floor" for m in modes]
    print("| window [s] | " + " | ".join(cols) + " |")
    print("|" + "---|" * (1 + len(cols)))
    for w in range(nwin):
        lo, hi = w * a.window, min((w + 1) * a.window, t_end)
        cells = []
        for _, f in qty:
            vals = [mse(runs[m], f, lo, hi) for m in modes]
            cells += [fmt(v) for v in vals]
            if members:
                fv = [v for v in (mse(r, f, lo, hi) for r in members) if v is not None]
                floor = sum(fv) / len(fv) if fv else None
                cells.append(fmt(floor))
                cells += ["-" if v is None or not floor else f"{v / floor:.3g}" for v in vals]
        print(f"| {lo:g}-{hi:g} | " + " | ".join(cells) + " |")
    if members:
        print(f"\nfloor: the mean over {len(members)} perturbed double run(s) (floor, floor_2, ...)")


if __name__ == "__main__":
    main()
