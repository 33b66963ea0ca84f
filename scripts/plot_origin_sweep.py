#!/usr/bin/python3
"""Collects an origin sweep (scripts/origin_sweep.sh) into OUT/origin_sweep.csv and plots it
against the chaos floor.

Usage: /usr/bin/python3 scripts/plot_origin_sweep.py OUT

Reads OUT/origin_<k>/compare.csv (k = the translation in units of a; every MSE there is against
the untranslated double run), each run's run.json, and OUT/origin_0/ensemble.csv (the floor's
perturbed double runs at the origin). Writes
  OUT/origin_sweep.csv  k,origin_m,mode,status,particles,steps,elapsed_s,mse,mse_pre_impact,
                        max_abs_dev,mse_H,mse_xcom,n_times,message, then mse_rel_floor (mse / the
                        floor's mean), on_floor (1 if mse <= the largest member's mse, i.e. inside
                        or below the floor band; empty without a floor), perr_rms_dx,
                        perr_rate_per_s (the precision error before chaos, against double at the
                        same translation). Rows: every mode at every k ("refused": the mode cannot
                        represent the case there; "no_compare": gridsph compare wrote no
                        compare.csv), the floor's members (mode floor_<i>, k = 0) and their mean
                        (mode floor).
  OUT/origin_sweep.png  left: MSE of Z against k, log-log (k = 0 drawn at the left edge), the
                        floor band (min to max of the members, grey; their mean dashed), refused
                        modes marked at the top, a run that did not complete with an x at its
                        value over the output times it reached; right: the precision error
                        against k (double itself at k > 0 is measured against double at that
                        translation, so it is 0 and not drawn).
Prints, per mode, the translations at which it stays on the floor.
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
ORDER = list(COLORS)
FIELDS = ["k", "origin_m", "mode", "status", "particles", "steps", "elapsed_s", "mse", "mse_pre_impact",
          "max_abs_dev", "mse_H", "mse_xcom", "n_times", "message", "mse_rel_floor", "on_floor", "perr_rms_dx",
          "perr_rate_per_s"]


def fnum(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


def collect(out):
    rows = []
    members = []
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
                origin = run.get("case", {}).get("origin", [k * float("nan")])[0]
                row = {key: r.get(key, "") for key in FIELDS if key in r}
                msg = run.get("message") or r.get("message") or ""
                row.update({"k": k, "origin_m": origin, "status": run.get("status", r.get("status", "")),
                            "message": msg.replace(",", ";").replace("\n", " ")})
                if r.get("status") == "refused":
                    row["status"] = "refused"
                rows.append(row)
        ens = os.path.join(d, "ensemble.csv")
        if k == 0 and os.path.isfile(ens):
            with open(ens, newline="") as f:
                for r in csv.DictReader(f):
                    members.append({"k": 0.0, "mode": f"floor_{r['member']}", "status": r["status"],
                                    "steps": r["steps"], "mse": r["mse"], "mse_pre_impact": r["mse_pre_impact"],
                                    "max_abs_dev": r["max_abs_dev"], "mse_H": r["mse_H"], "mse_xcom": r["mse_xcom"],
                                    "n_times": r["n_times"], "elapsed_s": r["elapsed_s"]})
    rows.sort(key=lambda r: (r["k"], ORDER.index(r["mode"]) if r.get("mode") in ORDER else 9, r.get("mode", "")))
    return rows, members


def main(argv):
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    out = argv[0]
    rows, members = collect(out)
    if not rows:
        print(f"plot_origin_sweep: no {out}/origin_*/compare.csv", file=sys.stderr)
        return 1
    floor_row = next((r for r in rows if r.get("mode") == "floor" and r["k"] == 0), None)
    member_mse = [fnum(m["mse"]) for m in members if math.isfinite(fnum(m["mse"]))]
    f_mean = fnum(floor_row["mse"]) if floor_row else float("nan")
    f_hi = max(member_mse) if member_mse else f_mean
    f_lo = min(member_mse) if member_mse else f_mean
    for r in rows:
        v = fnum(r.get("mse"))
        if math.isfinite(f_mean) and f_mean > 0 and r.get("mode") not in ("", None):
            r["mse_rel_floor"] = v / f_mean if math.isfinite(v) else ""
            r["on_floor"] = (1 if v <= f_hi else 0) if math.isfinite(v) else ""
    with open(os.path.join(out, "origin_sweep.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, extrasaction="ignore")
        w.writeheader()
        for r in rows + members:
            w.writerow({k: ("" if r.get(k) is None else r.get(k, "")) for k in FIELDS})

    ks = sorted({r["k"] for r in rows if r["k"] > 0})
    k0 = (min(ks) / 10) if ks else 1.0  # where k = 0 is drawn
    xs = [k0] + ks
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    if math.isfinite(f_mean) and f_mean > 0:
        ax.fill_between([xs[0] / 2, xs[-1] * 2], [f_lo] * 2, [f_hi] * 2, color="0.7", alpha=0.6, lw=0.8,
                        edgecolor="0.4", label=f"floor band ({len(member_mse)} perturbed double runs at the origin)")
        ax.set_xlim(xs[0] / 2, xs[-1] * 2)
        ax.axhline(f_mean, color="k", ls="--", lw=1, label=f"floor (mean) {f_mean:.2g}")
    modes = sorted({r["mode"] for r in rows if r.get("mode") and r["mode"] in COLORS}, key=ORDER.index)
    top = max([fnum(r.get("mse")) for r in rows if math.isfinite(fnum(r.get("mse")))] + [f_hi if f_hi == f_hi else 1])
    for mode in modes:
        mine = [r for r in rows if r.get("mode") == mode]
        pts = [(r["k"] if r["k"] > 0 else k0, fnum(r["mse"]), r["status"]) for r in mine
               if math.isfinite(fnum(r.get("mse"))) and fnum(r["mse"]) > 0]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], "o-", color=COLORS.get(mode), label=mode)
            bad = [p for p in pts if p[2] != "completed"]
            if bad:
                ax.plot([p[0] for p in bad], [p[1] for p in bad], "x", color="k", ms=10, mew=2)
        for r in mine:
            if r["status"] == "refused":
                x = r["k"] if r["k"] > 0 else k0
                ax.plot([x], [top * 3], "v", color=COLORS.get(mode), ms=9)
                ax.annotate(f"{mode}: refused", (x, top * 3), textcoords="offset points", xytext=(-10, 8),
                            fontsize=7, color=COLORS.get(mode), ha="right")
        per = [(r["k"], fnum(r.get("perr_rms_dx"))) for r in mine]
        per = [(k if k > 0 else k0, v) for k, v in per if math.isfinite(v) and v > 0]
        if per:
            bx.plot([p[0] for p in per], [p[1] for p in per], "o-", color=COLORS.get(mode), label=mode)
    if floor_row and math.isfinite(fnum(floor_row.get("perr_rms_dx"))):
        bx.axhline(fnum(floor_row["perr_rms_dx"]), color="k", ls="--", lw=1,  # noqa: E501
                   label="floor (one ulp) at the origin")
    labels = ["0"] + [f"1e{int(round(math.log10(k)))}" if abs(math.log10(k) - round(math.log10(k))) < 1e-9
                      else f"{k:g}" for k in ks]
    for a in (ax, bx):
        a.set_xscale("log")
        a.set_yscale("log")
        a.set_xticks(xs, labels)
        a.minorticks_off()
        a.set_xlabel("translation of the case [a]")
        a.grid(alpha=0.3, which="both")
        a.legend(fontsize=7)
    ax.set_ylabel("MSE of Z against the untranslated double run")
    ax.set_title("MSE of Z (x: run did not complete)")
    bx.set_ylabel("RMS distance to double after the fixed steps [dx]")
    bx.set_title("Precision error before chaos (vs double at the same k)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "origin_sweep.png"), dpi=120)
    plt.close(fig)

    if math.isfinite(f_mean):
        print(f"floor: mean {f_mean:.3g}, band {f_lo:.3g} .. {f_hi:.3g} ({len(member_mse)} members)")
        for mode in modes:
            parts = []
            for r in rows:
                if r.get("mode") != mode:
                    continue
                v = fnum(r.get("mse"))
                state = "refused" if r["status"] == "refused" else (
                    "on" if math.isfinite(v) and v <= f_hi else ("above" if math.isfinite(v) else "-"))
                parts.append(f"{r['k']:g}: {state}" + (f" ({v / f_mean:.3g} x)" if math.isfinite(v) else ""))
            print(f"  {mode}: " + ", ".join(parts))
    print(os.path.join(out, "origin_sweep.csv"))
    print(os.path.join(out, "origin_sweep.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
