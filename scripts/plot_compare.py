#!/usr/bin/python3
"""Figures of a `gridsph compare` output folder (Figs. 5-7 of the paper).

Usage: /usr/bin/python3 scripts/plot_compare.py OUT [--validation DIR] [--time T]
                                                    [--color speed|pressure]

Reads OUT/compare.csv (modes, and the run folder of each, column `dir`; the row `floor` and
rows with status `refused` have no figure of their own) and each run's gauges.csv, run.json,
case.toml and frames.pvd; writes into OUT:
  fig5_surge_front.png  Z = x_front/a against T = t sqrt(2g/a) for every mode, with the
                        Martin & Moyce (1952) points (martin_moyce_1952_front_n2.csv) and, when
                        OUT/band.csv exists, the band of double's perturbed runs (grey; an inset
                        zooms on the band where it is widest)
  fig6_mse_time.png     bars per mode: elapsed time (the loop) and MSE of Z against double, with
                        the chaos floor (dashed) when compare.csv has a floor row
  fig7_particles.png    the particles at time T (default: each run's last frame), one panel per
                        mode, fluid coloured by speed (or pressure), boundary grey
  precision_error.png   (with OUT/precision_error.csv) RMS distance to double in dx against the
                        step, every mode and the floor's perturbed double, log scale
  floor_windows.png     (with OUT/compare_windows.csv and a floor) the MSE of Z, H, E_kin and
                        x_com per time window: every mode, the floor (the members' mean) and the
                        range of the members (grey)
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
    """The mode rows of compare.csv (with a run folder), and the floor row (or None)."""
    path = os.path.join(out, "compare.csv")
    if not os.path.isfile(path):
        raise RuntimeError(f"{path} not found (run gridsph compare first)")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        r["dir"] = os.path.join(out, r.get("dir") or r["mode"])
    floor = next((r for r in rows if r["mode"] == "floor"), None)
    modes = [r for r in rows if r["mode"] != "floor" and r.get("status") not in ("refused", "not_run")
             and os.path.isfile(os.path.join(r["dir"], "gauges.csv"))]
    return modes, floor


def read_csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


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
    band_path = os.path.join(out, "band.csv")
    band = read_table(band_path) if os.path.isfile(band_path) else None
    if band:
        n_members = 0
        ens = os.path.join(out, "ensemble.csv")
        if os.path.isfile(ens):
            n_members = len(read_csv_rows(ens))
        ax.fill_between(band["T"], band["Z_lo"], band["Z_hi"], color="0.6", alpha=0.5, lw=0, zorder=0,
                        label=f"double + {n_members} perturbed (band)")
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
    ax.legend(loc="lower right", fontsize=8)
    if band:
        band_inset(ax, band, rows)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5_surge_front.png"), dpi=120)
    plt.close(fig)


def band_inset(ax, band, rows):
    """An inset around the time where the band is widest relative to the modes' spread, so that a
    band of a few dx (invisible at full scale) can be told apart from the modes."""
    width = [hi - lo for lo, hi in zip(band["Z_lo"], band["Z_hi"])]
    finite = [(w, i) for i, w in enumerate(width) if math.isfinite(w)]
    if not finite or max(finite)[0] <= 0:
        return
    i = max(finite)[1]
    lo_i, hi_i = max(0, i - 6), min(len(width), i + 7)
    ins = ax.inset_axes([0.08, 0.55, 0.38, 0.38])
    ins.fill_between(band["T"][lo_i:hi_i], band["Z_lo"][lo_i:hi_i], band["Z_hi"][lo_i:hi_i], color="0.6", alpha=0.5,
                     lw=0)
    ys = band["Z_lo"][lo_i:hi_i] + band["Z_hi"][lo_i:hi_i]
    for r in rows:
        g = read_table(os.path.join(r["dir"], "gauges.csv"))
        n = min(hi_i, len(g["T"]))
        if n <= lo_i:
            continue
        ins.plot(g["T"][lo_i:n], g["Z"][lo_i:n], ".-", color=COLORS.get(r["mode"]), lw=1, ms=3)
        ys += g["Z"][lo_i:n]
    ys = [y for y in ys if math.isfinite(y)]
    if ys:
        pad = 0.1 * (max(ys) - min(ys) or 1e-3)
        ins.set_ylim(min(ys) - pad, max(ys) + pad)
    ins.tick_params(labelsize=6)
    ins.set_title("zoom: widest band", fontsize=7)
    ins.grid(alpha=0.3)


def fig6(rows, out, floor=None):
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
    f_mse = fnum(floor["mse"]) if floor else float("nan")
    if math.isfinite(f_mse) and f_mse > 0:
        a2.axhline(f_mse, color="k", ls="--", lw=1, label=f"chaos floor {f_mse:.3g}")
        a2.legend(fontsize=8)
        positive.append(f_mse)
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
        if t_want is not None:
            print(f"plot_compare: fig7 {r['mode']}: frame at t = {t:g} s (asked for {t_want:g} s)")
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


def fig_precision_error(out):
    path = os.path.join(out, "precision_error.csv")
    if not os.path.isfile(path):
        return False
    t = read_table(path)
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for name, col in t.items():
        if not name.startswith("rms_dx_"):
            continue
        mode = name[len("rms_dx_"):]
        pts = [(s, v) for s, v in zip(t["step"], col) if v > 0 and math.isfinite(v)]
        if not pts:
            continue
        style = dict(color="k", ls="--") if mode == "floor" else dict(color=COLORS.get(mode))
        label = "floor (perturbed double)" if mode == "floor" else mode
        ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1.5, label=label, **style)
    ax.set_yscale("log")
    ax.set_xlabel("step (fixed dt, all modes in lockstep)")
    ax.set_ylabel("RMS distance to double [dx]")
    ax.set_title("Precision error before chaos")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "precision_error.png"), dpi=120)
    plt.close(fig)
    return True


def fig_floor_windows(out, modes):
    path = os.path.join(out, "compare_windows.csv")
    if not os.path.isfile(path):
        return False
    rows = [r for r in read_csv_rows(path) if r["window"] != "pre_impact"]
    if not any(r["mode"] == "floor" for r in rows):
        return False
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    qty = [("mse", "Z"), ("mse_H", "H"), ("mse_ekin_rel", "E_kin / peak"), ("mse_xcom", "x_com / a")]
    names = [m for m in modes if m != "double"] + ["floor"]
    members = sorted({r["mode"] for r in rows if r["mode"].startswith("member_")})
    for ax, (col, label) in zip(axes.flat, qty):
        if len(members) > 1:  # the members' range around the floor (their mean)
            spans = {}
            for r in rows:
                if r["mode"] in members and math.isfinite(fnum(r[col])) and fnum(r[col]) > 0:
                    x = 0.5 * (fnum(r["t_lo"]) + fnum(r["t_hi"]))
                    spans.setdefault(x, []).append(fnum(r[col]))
            xs = sorted(spans)
            if xs:
                ax.fill_between(xs, [min(spans[x]) for x in xs], [max(spans[x]) for x in xs], color="0.75",
                                alpha=0.6, lw=0, label=f"{len(members)} floor runs (range)")
        for name in names:
            pts = [(0.5 * (fnum(r["t_lo"]) + fnum(r["t_hi"])), fnum(r[col])) for r in rows if r["mode"] == name]
            pts = [p for p in pts if math.isfinite(p[1]) and p[1] > 0]
            if not pts:
                continue
            style = dict(color="k", ls="--", marker="s") if name == "floor" else dict(color=COLORS.get(name), marker="o")
            ax.plot([p[0] for p in pts], [p[1] for p in pts], lw=1.2, ms=3, label=name, **style)
        ax.set_yscale("log")
        ax.set_title(f"MSE of {label} per window")
        ax.grid(alpha=0.3, which="both")
    for ax in axes[1]:
        ax.set_xlabel("t [s] (window centre)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Each mode against double, and the chaos floor (double against perturbed double)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "floor_windows.png"), dpi=120)
    plt.close(fig)
    return True


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out", help="gridsph compare output folder")
    p.add_argument("--validation", help="folder of martin_moyce_1952_*.csv")
    p.add_argument("--time", type=float, default=None, help="time of fig7 [s] (nearest frame; default: last)")
    p.add_argument("--color", choices=["speed", "pressure"], default="speed", help="colouring of fig7")
    args = p.parse_args(argv)
    names = ["fig5_surge_front.png", "fig6_mse_time.png", "fig7_particles.png"]
    try:
        rows, floor = read_compare(args.out)
        if not rows:
            raise RuntimeError(f"{args.out}/compare.csv has no mode with gauges")
        fig5(rows, args.out, validation_dir(args.validation))
        fig6(rows, args.out, floor)
        fig7(rows, args.out, args.time, args.color)
        if fig_precision_error(args.out):
            names.append("precision_error.png")
        if fig_floor_windows(args.out, [r["mode"] for r in rows]):
            names.append("floor_windows.png")
    except Exception as e:  # one line, not a traceback, for the caller
        print(f"plot_compare: error: {e}", file=sys.stderr)
        return 1
    for name in names:
        print(os.path.join(args.out, name))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
