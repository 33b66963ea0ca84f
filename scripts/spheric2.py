#!/usr/bin/python3
"""Runs of cases/spheric2_3d.toml against the SPHERIC Test 2 experiment (Kleefsman et al. 2005).

Usage: /usr/bin/python3 scripts/spheric2.py RUN [RUN ...] [--data FILE] [--out DIR] [--plot]
                                            [--json FILE] [--frame-at T]

Each RUN is the output folder of `gridsph run cases/spheric2_3d.toml` (any resolution, precision
or backend; its label is its dx and precision from case.toml). The experiment is
validation/spheric2/kleefsman2005_test2.csv next to this script (--data). For every run it prints
and writes to OUT/spheric2.csv, per sensor (the measures P1..P8, H1..H4 of measure/):
  arrival   P: the first t at which p exceeds 1000 Pa; H: the first t at which the height exceeds
            0.02 m (H4, in the reservoir, has none); linear between samples; and its error against
            the experiment's in %
  peak      the largest value over the run and its t, and the largest mean over 1 ms (peak_1ms:
            the experiment's sampling interval; a run sampled every step catches acoustic spikes
            a sensor sampled at 1 kHz smooths away)
  windows   P1..P4: the mean pressure in 1 s windows from the experiment's arrival (the last window
            cut at the run's end, if at least 0.5 s long), against the experiment's mean over the
            same window: the largest relative error |sim - exp| / exp
  rms       H: the RMS difference from the experiment over the run (both piecewise linear, on the
            experiment's 1 kHz times; a dry gauge, NaN, is height 0)
The issue's goals: P1's arrival within 5 %, its window means within 20 %.
--plot writes OUT/spheric2_pressure.png (P1..P4), OUT/spheric2_heights.png (H1..H4) and, with
--frame-at T, OUT/spheric2_frame.png: the fluid of the run's frame nearest T in 3D, coloured by
speed, with the box (the first RUN's). --json FILE writes the metrics as JSON. Needs matplotlib
for --plot and python3-vtk9 for --frame-at.
"""
import argparse
import bisect
import csv
import json
import math
import os
import sys
import tomllib

PRESSURES = ["P1", "P2", "P3", "P4", "P5", "P6", "P7", "P8"]
HEIGHTS = ["H1", "H2", "H3", "H4"]
ARRIVAL = {"P": 1000.0, "H": 0.02}
WINDOW = 1.0


def read_csv(path):
    """The columns of a CSV by name (plot_measures.read_table's reading: NaN where not a number)."""
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from plot_measures import read_table

    header, cols = read_table(path)
    return dict(zip(header, cols))


def dry_is_zero(values):
    return [0.0 if math.isnan(v) else v for v in values]


def arrival(t, v, level):
    if not v or v[0] > level:
        return None  # wet from the start (the reservoir's gauge)
    for k in range(1, len(t)):
        if v[k] > level >= v[k - 1]:
            return t[k - 1] + (level - v[k - 1]) / (v[k] - v[k - 1]) * (t[k] - t[k - 1])
    return None


def interp(t, v, x):
    k = bisect.bisect_left(t, x)
    if k <= 0:
        return v[0]
    if k >= len(t):
        return v[-1]
    a = (x - t[k - 1]) / (t[k] - t[k - 1]) if t[k] > t[k - 1] else 0.0
    return v[k - 1] + a * (v[k] - v[k - 1])


def mean_over(t, v, a, b, n=2000):
    """The mean of the piecewise-linear curve (t, v) over [a, b] (midpoint rule, n samples)."""
    return sum(interp(t, v, a + (i + 0.5) * (b - a) / n) for i in range(n)) / n


def peak_mean(t, v, width):
    """The largest mean of the samples in any window [t_k, t_k + width) (a sliding window)."""
    best, total, j = None, 0.0, 0
    for k in range(len(t)):
        total += v[k]
        while t[k] - t[j] >= width:
            total -= v[j]
            j += 1
        if t[k] - t[0] >= width:
            m = total / (k - j + 1)
            best = m if best is None else max(best, m)
    return best


def run_label(run):
    with open(os.path.join(run, "case.toml"), "rb") as f:
        case = tomllib.load(f)
    dx = case["resolution"]["dx"]
    return f"dx={dx:g} {case.get('run', {}).get('precision', 'double')}", case


def sensor_metrics(name, t, v, te, ve, t_end):
    kind = name[0]
    out = {"sensor": name}
    a_sim = arrival(t, v, ARRIVAL[kind])
    a_exp = arrival(te, ve, ARRIVAL[kind])
    out["arrival"] = a_sim
    out["arrival_exp"] = a_exp
    out["arrival_err_pct"] = (100.0 * (a_sim - a_exp) / a_exp) if (a_sim is not None and a_exp) else None
    k = max(range(len(v)), key=lambda i: v[i]) if v else 0
    out["peak"], out["peak_t"] = (v[k], t[k]) if v else (None, None)
    out["peak_1ms"] = peak_mean(t, v, 0.001)
    ke = max((i for i in range(len(te)) if te[i] <= t_end), key=lambda i: ve[i])
    out["peak_exp"], out["peak_exp_t"] = ve[ke], te[ke]
    if kind == "P" and a_exp is not None and name in ("P1", "P2", "P3", "P4"):
        windows = []
        a = a_exp
        while a + 0.5 <= t_end:
            b = min(a + WINDOW, t_end)
            sim, exp = mean_over(t, v, a, b), mean_over(te, ve, a, b)
            windows.append({"from": a, "to": b, "sim": sim, "exp": exp, "err_pct": 100.0 * (sim - exp) / exp})
            a += WINDOW
        out["windows"] = windows
        out["window_worst_pct"] = max((abs(w["err_pct"]) for w in windows), default=None)
    if kind == "H":
        xs = [x for x in te if x <= t_end]
        out["rms"] = math.sqrt(sum((interp(t, v, x) - interp(te, ve, x)) ** 2 for x in xs) / len(xs))
    return out


def fmt(x, spec=".3f"):
    return "-" if x is None else format(x, spec)


def frame_picture(run, case, when, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from frame_arrays import read_frame, run_frames

    t, name = min(run_frames(run), key=lambda s: abs(s[0] - when))
    frame = read_frame(name)
    pts, kind, speed = frame["Points"], frame["type"], frame["speed"]
    f = kind == 0
    fig = plt.figure(figsize=(11, 4.6))
    ax = fig.add_axes([-0.06, -0.12, 0.98, 1.2], projection="3d")
    sc = ax.scatter(pts[f, 0], pts[f, 1], pts[f, 2], c=speed[f], s=1.5, cmap="viridis", vmin=0,
                    vmax=max(1e-9, float(speed[f].max())), depthshade=False, linewidths=0)
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    for w in case.get("wall", []):  # the box, translucent
        (x0, y0, z0), (x1, y1, z1) = w["min"], w["max"]
        faces = [[(x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)],
                 [(x0, y0, z0), (x0, y1, z0), (x0, y1, z1), (x0, y0, z1)],
                 [(x1, y0, z0), (x1, y1, z0), (x1, y1, z1), (x1, y0, z1)],
                 [(x0, y0, z0), (x1, y0, z0), (x1, y0, z1), (x0, y0, z1)],
                 [(x0, y1, z0), (x1, y1, z0), (x1, y1, z1), (x0, y1, z1)]]
        ax.add_collection3d(Poly3DCollection(faces, facecolor=(0.8, 0.3, 0.2, 0.35), edgecolor="0.2", lw=0.8))
    tank = case.get("tank", {})
    if tank:
        (x0, y0, z0), (x1, y1, z1) = tank["min"], tank["max"]
        for xs, ys in (([x0, x1], [y0, y0]), ([x0, x1], [y1, y1]), ([x0, x0], [y0, y1]), ([x1, x1], [y0, y1])):
            ax.plot(xs, ys, [z0, z0], color="0.6", lw=0.8)
    ax.set_box_aspect((3.22, 1.0, 0.6), zoom=1.25)
    ax.set_xlim(0, 3.22)
    ax.set_ylim(0, 1.0)
    ax.set_zlim(0, 0.6)
    ax.view_init(elev=28, azim=-62)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    fig.colorbar(sc, cax=fig.add_axes([0.92, 0.22, 0.015, 0.56]), label="speed [m/s]")
    fig.suptitle(f"SPHERIC Test 2, {os.path.basename(os.path.normpath(run))}: t = {t:.3f} s, fluid particles", y=0.96)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def plot_sensors(runs, exp, names, ylabel, path, t_end):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(names), 1, figsize=(8, 2.3 * len(names) + 0.5), sharex=True)
    for ax, n in zip(axes, names):
        te = [x for x in exp["t"] if x <= t_end]
        ax.plot(te, exp[n][:len(te)], color="k", lw=0.8, label="experiment (Kleefsman et al. 2005)")
        for label, data in runs:
            if n in data:
                ax.plot(data[n][0], data[n][1], lw=0.9, label=label)
        ax.set_ylabel(f"{n} {ylabel}")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7, loc="upper right")
    axes[-1].set_xlabel("t [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--data", default=os.path.join(here, "..", "validation", "spheric2", "kleefsman2005_test2.csv"))
    ap.add_argument("--out", default=".")
    ap.add_argument("--plot", action="store_true")
    ap.add_argument("--json", default=None)
    ap.add_argument("--frame-at", type=float, default=None)
    a = ap.parse_args()
    exp = read_csv(a.data)
    os.makedirs(a.out, exist_ok=True)
    rows, plotted, result = [], [], {}
    for run in a.runs:
        label, case = run_label(run)
        t_end = float(case["time"]["t_end"])
        data = {}
        for n in PRESSURES + HEIGHTS:
            path = os.path.join(run, "measure", n + ".csv")
            if not os.path.exists(path):
                continue
            m = read_csv(path)
            col = "p" if n[0] == "P" else "eta"
            t = m["t"]
            v = dry_is_zero(m[col])
            t_stop = min(t_end, t[-1]) if t else 0.0
            data[n] = (t, v)
            r = sensor_metrics(n, t, v, exp["t"], exp[n], t_stop)
            r["run"] = run
            r["label"] = label
            rows.append(r)
        plotted.append((label, data))
        result[run] = [r for r in rows if r["run"] == run]
    print(f"{'run':<22} {'sensor':<6} {'arrival':>8} {'exp':>7} {'err %':>7} {'peak':>9} {'1 ms':>9} {'exp peak':>9} "
          f"{'window worst %':>14} {'rms':>7}")
    for r in rows:
        print(f"{r['label']:<22} {r['sensor']:<6} {fmt(r['arrival'])} {fmt(r['arrival_exp']):>7} "
              f"{fmt(r['arrival_err_pct'], '+.1f'):>7} {fmt(r['peak'], '.4g'):>9} {fmt(r['peak_1ms'], '.4g'):>9} "
              f"{fmt(r['peak_exp'], '.4g'):>9} "
              f"{fmt(r.get('window_worst_pct'), '.1f'):>14} {fmt(r.get('rms'), '.4f'):>7}")
        for w in r.get("windows", []):
            print(f"{'':<22} {'':<6}   window {w['from']:.3f}-{w['to']:.3f} s: mean {w['sim']:.0f} Pa, "
                  f"experiment {w['exp']:.0f} Pa ({w['err_pct']:+.1f} %)")
    with open(os.path.join(a.out, "spheric2.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["run", "sensor", "arrival", "arrival_exp", "arrival_err_pct", "peak", "peak_t", "peak_1ms", "peak_exp",
                    "window_worst_pct", "rms"])
        for r in rows:
            w.writerow([r["run"], r["sensor"], r["arrival"], r["arrival_exp"], r["arrival_err_pct"], r["peak"],
                        r["peak_t"], r["peak_1ms"], r["peak_exp"], r.get("window_worst_pct"), r.get("rms")])
    if a.json:
        with open(a.json, "w") as f:
            json.dump(result, f, indent=1)
    if a.plot:
        t_end = max(max(d[n][0][-1] for n in d) for _, d in plotted if d)
        print(plot_sensors(plotted, exp, PRESSURES[:4], "[Pa]", os.path.join(a.out, "spheric2_pressure.png"), t_end))
        print(plot_sensors(plotted, exp, HEIGHTS, "[m]", os.path.join(a.out, "spheric2_heights.png"), t_end))
        if a.frame_at is not None:
            _, case = run_label(a.runs[0])
            print(frame_picture(a.runs[0], case, a.frame_at, os.path.join(a.out, "spheric2_frame.png")))
    if not rows:
        sys.exit("spheric2: no measure/P*.csv or H*.csv in the runs given")


if __name__ == "__main__":
    main()
