#!/usr/bin/python3
"""Figures of a run's measures: RUN_DIR/measure/NAME.csv -> RUN_DIR/plots/NAME.png (or --out).

Called by `gridsph plot RUN_DIR [NAME...]`. Each measure gets one PNG with a panel per quantity
(p, rho, velocity; eta; Q and mass_flow), every point or line of the measure a curve. A measure
whose case table names `reference = "file.csv"` (the case as run: RUN_DIR/case.toml) has that
file drawn over it: its first column is t, and each other column goes to the panel of the
measure's column of the same name (or of the same quantity: "p_2" -> the p panel), else to the
first panel; `reference_columns = ["P1", ...]` draws only those columns (one file of an experiment's
sensors serving each sensor's measure). Rows with NaN (a dry point, a gauge above the water) leave gaps.
"""
import argparse
import csv
import math
import os
import re
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNITS = {"p": "Pa", "rho": "kg/m^D", "v": "m/s", "eta": "m", "Q": "m^3/s (2D: m^2/s)",
         "mass_flow": "kg/s (2D: kg/(m s))"}


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise SystemExit(f"plot_measures: {path} is empty")
    header = [h.strip() for h in rows[0]]
    cols = [[] for _ in header]
    for r in rows[1:]:
        if len(r) != len(header):
            continue  # an incomplete last line
        for k, v in enumerate(r):
            try:
                cols[k].append(float(v))
            except ValueError:
                cols[k].append(math.nan)
    return header, cols


def quantity(column):
    """The panel of a column: p_3 -> p, vx_0 -> v, eta -> eta, Q -> Q."""
    base = re.sub(r"_\d+$", "", column)
    return "v" if base in ("vx", "vy", "vz") else base


def references(run_dir):
    path = os.path.join(run_dir, "case.toml")
    if not os.path.exists(path):
        return {}
    with open(path, "rb") as f:
        case = tomllib.load(f)
    refs = {}
    for tables in case.get("measure", {}).values():
        for t in tables:
            if t.get("reference"):
                refs[t["name"]] = (t["reference"], t.get("reference_columns"))
    return refs


def plot_one(run_dir, name, out_dir, reference):
    header, cols = read_table(os.path.join(run_dir, "measure", name + ".csv"))
    t = cols[0]
    panels = []
    for k, c in enumerate(header):
        if c in ("t", "step"):
            continue
        q = quantity(c)
        if q not in panels:
            panels.append(q)
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels) + 0.6), sharex=True, squeeze=False)
    axes = [a[0] for a in axes]
    for k, c in enumerate(header):
        if c in ("t", "step"):
            continue
        ax = axes[panels.index(quantity(c))]
        ax.plot(t, cols[k], lw=0.9, label=c)
    if reference:
        path, only = reference
        rh, rc = read_table(path)
        for k, c in enumerate(rh[1:], start=1):
            if only and c not in only:
                continue
            q = quantity(c)
            ax = axes[panels.index(q)] if q in panels else axes[0]
            ax.plot(rc[0], rc[k], "k.", ms=2.5, label=f"{c} (reference)")
    for q, ax in zip(panels, axes):
        ax.set_ylabel(f"{q} [{UNITS.get(q, '')}]")
        ax.grid(alpha=0.3)
        if len(ax.get_lines()) <= 12:
            ax.legend(fontsize=7, loc="best")
    axes[-1].set_xlabel("t [s]")
    every = f"{len(t)} rows" if t else "no rows"
    axes[0].set_title(f"{name} ({every})" + (f", reference {os.path.basename(reference[0])}" if reference else ""))
    fig.tight_layout()
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name + ".png")
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    ap.add_argument("names", nargs="*")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    mdir = os.path.join(a.run_dir, "measure")
    names = a.names or sorted(f[:-4] for f in os.listdir(mdir) if f.endswith(".csv"))
    if not names:
        sys.exit(f"plot_measures: {mdir} holds no measure")
    refs = references(a.run_dir)
    out = a.out or os.path.join(a.run_dir, "plots")
    for n in names:
        print(f"gridsph plot: {plot_one(a.run_dir, n, out, refs.get(n))}")


if __name__ == "__main__":
    main()
