#!/usr/bin/python3
"""Figures of a `gridsph compare` output folder (Figs. 5-7 of the paper).

Usage: /usr/bin/python3 scripts/plot_compare.py OUT [--validation DIR] [--time T]
                                                    [--color speed|pressure]

Reads OUT/compare.csv (modes, and the run folder of each, column `dir`) and each run's
gauges.csv, run.json, case.toml and frames.pvd; writes into OUT:
  fig5_surge_front.png  Z = x_front/a against T = t sqrt(2g/a) for every mode, with the
                        Martin & Moyce (1952) points (martin_moyce_1952_front_n2.csv)
  fig6_mse_time.png     bars per mode: elapsed time (the loop) and MSE of Z against double
  fig7_particles.png    the particles at time T (default: each run's last frame), one panel per
                        mode, fluid coloured by speed (or pressure), boundary grey
The Martin & Moyce folder: --validation DIR, else $GRIDSPH_VALIDATION_DIR, else
<repo>/validation, else <repo>/../shared/validation (the folder `shared` next to the
repository root), whichever holds martin_moyce_1952_front_n2.csv; without it
fig5 has no experimental points (a note is printed). Needs matplotlib and python3-vtk9.
Exits 1 with a message if OUT has no compare.csv or a figure cannot be made.
"""
import argparse
import csv
import json
import math
import os
import sys
import tomllib
import xml.etree.ElementTree as ET

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"double": "tab:blue", "grid": "tab:green", "single": "tab:red", "gridf": "tab:orange"}


def read_table(path):
    """A CSV with '#' comment lines -> dict of column -> list of floats (or strings)."""
    with open(path, newline="") as f:
        rows = [r for r in csv.reader(line for line in f if not line.startswith("#")) if r]
    header, data = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        col = [r[i] if i < len(r) else "" for r in data]
        try:
            out[name] = [float(v) for v in col]
        except ValueError:
            out[name] = col
    return out


def validation_dir(arg):
    if arg:
        return arg
    env = os.environ.get("GRIDSPH_VALIDATION_DIR")
    if env:
        return env
    repo = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    for d in (os.path.join(repo, "validation"), os.path.join(os.path.dirname(repo), "shared", "validation")):
        if os.path.isfile(os.path.join(d, "martin_moyce_1952_front_n2.csv")):
            return d
    return os.path.join(repo, "validation")


def read_compare(out):
    path = os.path.join(out, "compare.csv")
    if not os.path.isfile(path):
        raise RuntimeError(f"{path} not found (run gridsph compare first)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["dir"] = os.path.join(out, r.get("dir") or r["mode"])
    return rows


def case_info(run_dir):
    info = {"a": float("nan"), "origin": [0.0, 0.0, 0.0], "x_wall": None}
    case_toml = os.path.join(run_dir, "case.toml")
    if os.path.isfile(case_toml):
        with open(case_toml, "rb") as f:
            c = tomllib.load(f)
        info["a"] = float(c.get("gauges", {}).get("a", float("nan")))
        o = c.get("case", {}).get("origin", [0.0, 0.0, 0.0])
        info["origin"] = [float(v) for v in o] + [0.0] * (3 - len(o))
        if "tank" in c:
            info["x_wall"] = float(c["tank"]["max"][0])
    return info


def fig5(rows, out, vdir):
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for r in rows:
        g = read_table(os.path.join(r["dir"], "gauges.csv"))
        ax.plot(g["T"], g["Z"], "-", color=COLORS.get(r["mode"]), label=f"{r['mode']} ({r['status']})", lw=1.4)
    front = os.path.join(vdir, "martin_moyce_1952_front_n2.csv")
    if os.path.isfile(front):
        mm = read_table(front)
        ax.plot(mm["T"], mm["Z"], "ks", mfc="none", label="Martin & Moyce (1952)")
    else:
        print(f"plot_compare: no Martin & Moyce data at {front} (use --validation DIR or GRIDSPH_VALIDATION_DIR)",
              file=sys.stderr)
    info = case_info(rows[0]["dir"])
    if info["x_wall"] and info["a"] == info["a"]:
        ax.axhline(info["x_wall"] / info["a"], color="0.6", ls=":", lw=1, label="far wall")
    ax.set_xlabel(r"$T = t\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_title("Surge front (Fig. 5)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_surge_front.png"), dpi=120)
    plt.close(fig)


def fig6(rows, out):
    modes = [r["mode"] for r in rows]
    elapsed = [float(r["elapsed_s"]) for r in rows]
    mse = [float(r["mse"]) for r in rows]
    colors = [COLORS.get(m, "0.5") for m in modes]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 4))
    b = a1.bar(modes, elapsed, color=colors)
    a1.bar_label(b, fmt="%.3g")
    a1.set_ylabel("elapsed time of the loop [s]")
    a1.set_title("Elapsed time")
    shown = [v if math.isfinite(v) else 0.0 for v in mse]
    b = a2.bar(modes, shown, color=colors)
    a2.bar_label(b, labels=["" if m == "double" and v == 0 else f"{v:.3g}" for m, v in zip(modes, mse)])
    for i, (m, v) in enumerate(zip(modes, mse)):
        if m == "double" and v == 0:
            a2.annotate("reference", (i, 0.02), xycoords=("data", "axes fraction"), ha="center")
    positive = [v for v in shown if v > 0]
    if positive and max(positive) / min(positive) > 100:
        a2.set_yscale("log")
    a2.set_ylabel(r"MSE of $Z$ against double")
    a2.set_title("MSE of the surge front")
    fig.suptitle("MSE and elapsed time (Fig. 6)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig6_mse_time.png"), dpi=120)
    plt.close(fig)


def pvd_frames(run_dir):
    path = os.path.join(run_dir, "frames.pvd")
    if not os.path.isfile(path):
        return []
    root = ET.parse(path).getroot()
    return [(float(d.get("timestep")), os.path.join(run_dir, d.get("file"))) for d in root.iter("DataSet")]


def read_vtp(path):
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    reader = vtk.vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    poly = reader.GetOutput()
    if poly.GetNumberOfPoints() == 0:
        raise RuntimeError(f"vtk read no points from {path}")
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    pd = poly.GetPointData()
    arrays = {pd.GetArrayName(i): vtk_to_numpy(pd.GetArray(i)) for i in range(pd.GetNumberOfArrays())}
    return pts, arrays


def fig7(rows, out, t_want, color_by):
    fig, axes = plt.subplots(1, len(rows), figsize=(4.2 * len(rows), 3.6), squeeze=False)
    sc = None
    for ax, r in zip(axes[0], rows):
        frames = pvd_frames(r["dir"])
        if not frames:
            ax.set_title(f"{r['mode']}: no frames")
            continue
        t, path = frames[-1] if t_want is None else min(frames, key=lambda f: abs(f[0] - t_want))
        pts, arr = read_vtp(path)
        info = case_info(r["dir"])
        a = info["a"] if info["a"] == info["a"] and info["a"] > 0 else 1.0
        x = (pts[:, 0] - info["origin"][0]) / a
        y = (pts[:, 1] - info["origin"][1]) / a
        fluid = arr["type"] == 0 if "type" in arr else slice(None)
        wall = arr["type"] != 0 if "type" in arr else None
        if wall is not None:
            ax.scatter(x[wall], y[wall], s=1, c="0.7", linewidths=0)
        values = arr.get(color_by)
        sc = ax.scatter(x[fluid], y[fluid], s=2, c=None if values is None else values[fluid], cmap="viridis",
                        linewidths=0)
        ax.set_aspect("equal")
        ax.set_title(f"{r['mode']}, t = {t:.3f} s")
        ax.set_xlabel("x / a")
        ax.set_ylabel("y / a")
        if values is not None:
            fig.colorbar(sc, ax=ax, shrink=0.8, label="speed [m/s]" if color_by == "speed" else "pressure [Pa]")
    fig.suptitle("Particle distribution (Fig. 7)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig7_particles.png"), dpi=120)
    plt.close(fig)


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", help="gridsph compare output folder")
    p.add_argument("--validation", help="folder of martin_moyce_1952_*.csv")
    p.add_argument("--time", type=float, default=None, help="time of fig7 [s] (nearest frame; default: last)")
    p.add_argument("--color", choices=["speed", "pressure"], default="speed", help="colouring of fig7")
    args = p.parse_args(argv)
    try:
        rows = read_compare(args.out)
        if not rows:
            raise RuntimeError(f"{args.out}/compare.csv has no rows")
        fig5(rows, args.out, validation_dir(args.validation))
        fig6(rows, args.out)
        fig7(rows, args.out, args.time, args.color)
    except Exception as e:  # one line, not a traceback, for the caller
        print(f"plot_compare: error: {e}", file=sys.stderr)
        return 1
    for name in ("fig5_surge_front.png", "fig6_mse_time.png", "fig7_particles.png"):
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
