#!/usr/bin/python3
"""Collects an origin sweep (scripts/origin_sweep.sh) into OUT/origin_sweep.csv and plots it
against the chaos floor.

Usage: /usr/bin/python3 scripts/plot_origin_sweep.py OUT [--from T]

Reads OUT/origin_<k>/compare.csv (k = the translation in units of a; every MSE there is against
the untranslated double run), each run's run.json, and OUT/origin_0/ensemble.csv (the floor's
perturbed double runs at the origin). Writes
  OUT/origin_sweep.csv  k,origin_m,mode,status,particles,steps,elapsed_s,mse,mse_pre_impact,
                        max_abs_dev,mse_H,mse_xcom,n_times,message (compare.csv's, over the whole
                        run), then from_t, mse_Z_from, mse_H_from, mse_xcom_from (the MSE of Z, H and
                        x_com/a over the output times t > from_t, computed here from the gauges;
                        from_t = 0: the whole run), on_floor_Z, on_floor_H, on_floor_xcom (1 if the
                        value is at most the largest floor member's, i.e. inside or below the floor
                        band; empty without a floor), rel_floor_Z (mse_Z_from / the floor's mean),
                        perr_rms_dx, perr_rate_per_s (the precision error before chaos, against
                        double at the same translation). Rows: every mode at every k ("refused":
                        the mode cannot represent the case there; "no_compare": gridsph compare
                        wrote no compare.csv), the floor's members (mode floor_<i>, k = 0) and their
                        mean (mode floor).
  OUT/origin_sweep.png  MSE of Z, H and x_com/a (over t > from_t) against k, log-log (k = 0 drawn
                        at the left edge), each with the floor band (min to max of the members,
                        grey; their mean dashed), refused modes marked at the top, a run that did
                        not complete with an x at its value over the output times it reached; and
                        the precision error against k (double at k > 0 is measured against double
                        at that translation, so it is 0 and not drawn).
--from T: measure after the flow has had time to forget a one-ulp difference (the floor rises to
the modes' level only after a few tenths of a second in the 2D dam break; see compare's
compare_windows.csv), so that "on the floor" can happen at all.
Prints, per mode, the translations at which it stays on the floor.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"double": "tab:blue", "grid": "tab:green", "single": "tab:red", "gridf": "tab:orange"}
ORDER = list(COLORS)
FIELDS = ["k", "origin_m", "mode", "status", "particles", "steps", "elapsed_s", "mse", "mse_pre_impact",
          "max_abs_dev", "mse_H", "mse_xcom", "n_times", "message", "from_t", "mse_Z_from", "mse_H_from",
          "mse_xcom_from", "on_floor_Z", "on_floor_H", "on_floor_xcom", "rel_floor_Z", "perr_rms_dx",
          "perr_rate_per_s"]
QTY = [("Z", "Z"), ("H", "H"), ("xcom", "x_com")]  # (suffix, gauges.csv column)


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def gauges(folder):
    p = os.path.join(folder, "gauges.csv")
    if not os.path.isfile(p):
        return None
    with open(p, newline="") as f:
        return list(csv.DictReader(f))


def mse_from(run, ref, column, t_from, scale=1.0):
    """Mean of (run - ref)^2 over the common output times t > t_from (t > 0); NaN if none."""
    if not run or not ref:
        return float("nan")
    d = []
    for x, y in zip(run, ref):
        t = fnum(y["t"])
        if not (t > 0 and t > t_from + 1e-12):
            continue
        a, b = fnum(x.get(column)), fnum(y.get(column))
        if math.isnan(a) and math.isnan(b):
            d.append(0.0)
        else:
            d.append(((a - b) * scale) ** 2)
    return sum(d) / len(d) if d else float("nan")


def case_a(folder):
    p = os.path.join(folder, "case.toml")
    if os.path.isfile(p):
        with open(p, "rb") as f:
            return float(tomllib.load(f).get("gauges", {}).get("a", float("nan")))
    return float("nan")


def collect(out, t_from):
    rows, members = [], []
    ref_dir = os.path.join(out, "origin_0", "double")
    ref = gauges(ref_dir)
    a = case_a(ref_dir)
    for d in glob.glob(os.path.join(out, "origin_*")):
        if not os.path.isdir(d):
            continue
        try:
            k = float(os.path.basename(d)[len("origin_"):])
        except ValueError:
            continue
        cmp = os.path.join(d, "compare.csv")
        if not os.path.isfile(cmp):
            rc = open(d + ".rc").read().strip() if os.path.isfile(d + ".rc") else "?"
            rows.append({"k": k, "mode": "", "status": "no_compare", "message": f"gridsph compare exited {rc}"})
            continue
        with open(cmp, newline="") as f:
            for r in csv.DictReader(f):
                run = {}
                if r.get("dir"):
                    rj = os.path.join(d, r["dir"], "run.json")
                    if os.path.isfile(rj):
                        with open(rj) as f2:
                            run = json.load(f2)
                origin = run.get("case", {}).get("origin", [float("nan")])[0]
                row = {key: r.get(key, "") for key in FIELDS if key in r}
                msg = run.get("message") or r.get("message") or ""
                row.update({"k": k, "origin_m": origin, "status": run.get("status", r.get("status", "")),
                            "message": msg.replace(",", ";").replace("\n", " ")})
                if r.get("status") == "refused":
                    row["status"] = "refused"
                if r["mode"] != "floor" and r.get("dir") and r.get("status") != "refused":
                    g = gauges(os.path.join(d, r["dir"]))
                    row["from_t"] = t_from
                    for suffix, col in QTY:
                        row[f"mse_{suffix}_from"] = mse_from(g, ref, col, t_from, 1 / a if col == "x_com" else 1)
                rows.append(row)
        ens = os.path.join(d, "ensemble.csv")
        if k == 0 and os.path.isfile(ens):
            this_double = gauges(os.path.join(d, "double"))
            with open(ens, newline="") as f:
                for r in csv.DictReader(f):
                    m = {"k": 0.0, "mode": f"floor_{r['member']}", "status": r["status"], "steps": r["steps"],
                         "mse": r["mse"], "mse_pre_impact": r["mse_pre_impact"], "max_abs_dev": r["max_abs_dev"],
                         "mse_H": r["mse_H"], "mse_xcom": r["mse_xcom"], "n_times": r["n_times"],
                         "elapsed_s": r["elapsed_s"], "from_t": t_from}
                    g = gauges(os.path.join(d, r["dir"]))
                    for suffix, col in QTY:
                        m[f"mse_{suffix}_from"] = mse_from(g, this_double, col, t_from,
                                                           1 / a if col == "x_com" else 1)
                    members.append(m)
    rows.sort(key=lambda r: (r["k"], ORDER.index(r["mode"]) if r.get("mode") in ORDER else 9, r.get("mode", "")))
    return rows, members


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--from", dest="t_from", type=float, default=0.0,
                   help="measure over the output times t > T [s] (default 0: the whole run)")
    args = p.parse_args(argv)
    out = args.out
    rows, members = collect(out, args.t_from)
    if not rows:
        print(f"plot_origin_sweep: no {out}/origin_*/compare.csv", file=sys.stderr)
        return 1
    floor_row = next((r for r in rows if r.get("mode") == "floor" and r["k"] == 0), None)
    band = {}
    for suffix, _ in QTY:
        v = [fnum(m.get(f"mse_{suffix}_from")) for m in members]
        v = [x for x in v if math.isfinite(x)]
        band[suffix] = (min(v), sum(v) / len(v), max(v)) if v else None
    if floor_row is not None:
        floor_row["from_t"] = args.t_from
        for suffix, _ in QTY:
            if band[suffix]:
                floor_row[f"mse_{suffix}_from"] = band[suffix][1]
    for r in rows:
        if r.get("mode") in ("", None):
            continue
        for suffix, _ in QTY:
            v = fnum(r.get(f"mse_{suffix}_from"))
            if band[suffix] and math.isfinite(v):
                r[f"on_floor_{suffix}"] = 1 if v <= band[suffix][2] else 0
                if suffix == "Z" and band[suffix][1] > 0:
                    r["rel_floor_Z"] = v / band[suffix][1]
    with open(os.path.join(out, "origin_sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows + members:
            w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in FIELDS})

    ks = sorted({r["k"] for r in rows if r["k"] > 0})
    k0 = (min(ks) / 10) if ks else 1.0  # where k = 0 is drawn
    xs = [k0] + ks
    labels = ["0"] + [f"1e{int(round(math.log10(k)))}" if abs(math.log10(k) - round(math.log10(k))) < 1e-9
                      else f"{k:g}" for k in ks]
    modes = sorted({r["mode"] for r in rows if r.get("mode") in COLORS}, key=ORDER.index)
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    span = "whole run" if args.t_from <= 0 else f"t > {args.t_from:g} s"
    titles = {"Z": f"MSE of Z ({span})", "H": f"MSE of H ({span})", "xcom": f"MSE of x_com / a ({span})"}
    for ax, (suffix, _) in zip([axes[0][0], axes[0][1], axes[1][0]], QTY):
        b = band[suffix]
        if b and b[2] > 0:
            ax.fill_between([xs[0] / 2, xs[-1] * 2], [max(b[0], b[2] * 1e-12)] * 2, [b[2]] * 2, color="0.7",
                            alpha=0.6, lw=0.8, edgecolor="0.4", label=f"floor band ({len(members)} perturbed runs)")
            ax.axhline(b[1], color="k", ls="--", lw=1, label=f"floor (mean) {b[1]:.2g}")
        vals = [fnum(r.get(f"mse_{suffix}_from")) for r in rows]
        finite = [v for v in vals if math.isfinite(v) and v > 0] + ([b[2]] if b and b[2] > 0 else [])
        top = max(finite) if finite else 1.0
        for mode in modes:
            mine = [r for r in rows if r.get("mode") == mode]
            pts = [(r["k"] if r["k"] > 0 else k0, fnum(r.get(f"mse_{suffix}_from")), r["status"]) for r in mine]
            pts = [q for q in pts if math.isfinite(q[1]) and q[1] > 0]
            if pts:
                ax.plot([q[0] for q in pts], [q[1] for q in pts], "o-", color=COLORS.get(mode), label=mode)
                bad = [q for q in pts if q[2] != "completed"]
                if bad:
                    ax.plot([q[0] for q in bad], [q[1] for q in bad], "x", color="k", ms=10, mew=2)
            for r in mine:
                if r["status"] == "refused":
                    x = r["k"] if r["k"] > 0 else k0
                    ax.plot([x], [top * 3], "v", color=COLORS.get(mode), ms=9)
                    ax.annotate(f"{mode} refused", (x, top * 3), textcoords="offset points", xytext=(-8, 6),
                                fontsize=7, color=COLORS.get(mode), ha="right")
        ax.set_title(titles[suffix])
        ax.set_ylabel("against the untranslated double run")
    bx = axes[1][1]
    for mode in modes:
        per = [(r["k"] if r["k"] > 0 else k0, fnum(r.get("perr_rms_dx"))) for r in rows if r.get("mode") == mode]
        per = [q for q in per if math.isfinite(q[1]) and q[1] > 0]
        if per:
            bx.plot([q[0] for q in per], [q[1] for q in per], "o-", color=COLORS.get(mode), label=mode)
    if floor_row and math.isfinite(fnum(floor_row.get("perr_rms_dx"))):
        bx.axhline(fnum(floor_row["perr_rms_dx"]), color="k", ls="--", lw=1, label="floor (one ulp), origin")
    bx.set_title("Precision error before chaos (vs double at the same k)")
    bx.set_ylabel("RMS distance after the fixed steps [dx]")
    for ax in axes.flat:
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlim(xs[0] / 2, xs[-1] * 2)
        ax.set_xticks(xs, labels)
        ax.minorticks_off()
        ax.set_xlabel("translation of the case [a]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle("Origin sweep against the chaos floor (x: run did not complete)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "origin_sweep.png"), dpi=110)
    plt.close(fig)

    for suffix, col in QTY:
        b = band[suffix]
        if not b:
            continue
        print(f"{col} ({span}): floor mean {b[1]:.3g}, band {b[0]:.3g} .. {b[2]:.3g} ({len(members)} members)")
        for mode in modes:
            parts = []
            for r in rows:
                if r.get("mode") != mode:
                    continue
                v = fnum(r.get(f"mse_{suffix}_from"))
                state = "refused" if r["status"] == "refused" else (
                    "on" if math.isfinite(v) and v <= b[2] else ("above" if math.isfinite(v) else "-"))
                rel = f" {v / b[1]:.3g}x" if math.isfinite(v) and b[1] > 0 else ""
                parts.append(f"{r['k']:g}: {state}{rel}")
            print(f"  {mode}: " + ", ".join(parts))
    print(os.path.join(out, "origin_sweep.csv"))
    print(os.path.join(out, "origin_sweep.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
