#!/usr/bin/python3
"""Still water against its walls: the wall particles' own pressure (scheme.walls = "dbc" or
"mdbc") against hydrostatic, the gap between the fluid and the walls, and the residual motion,
from a run folder's last frame (read with python3-vtk9, as ParaView reads it).

    scripts/still_water_walls.py RUN [RUN ...]

For a 2D tank case with one [[fluid]] box resting on the floor (cases/still_water_2d.toml):
- the side walls' first layer (both walls) in five depth bands of the initial water depth H,
  each band's mean pressure against rho0 g (H - z) (the top band is the free surface's);
- the gap: the fluid's nearest approach to the walls' inner faces, in dx;
- the largest fluid speed against sqrt(g H).
"""
import argparse
import math
import os
import sys
import tomllib

import numpy as np

from frame_arrays import read_frame, run_frames


def last_frame(run):
    t, path = run_frames(run)[-1]
    return path, t


def read(path):
    f = read_frame(path)
    return f["Points"], f["velocity"], f["pressure"], f["type"]


def analyse(run):
    case = tomllib.load(open(os.path.join(run, "case.toml"), "rb"))
    dx = case["resolution"]["dx"]
    x0, z0 = case["tank"]["min"][:2]
    x1 = case["tank"]["max"][0]
    H = case["fluid"][0]["max"][1] - z0
    rho0 = case.get("physics", {}).get("rho0", 1000.0)
    g = 9.81
    path, t = last_frame(run)
    pos, vel, p, kind = read(path)
    x, z = pos[:, 0], pos[:, 1]
    wall = kind == 1
    side = wall & (((x < x0) & (x > x0 - dx)) | ((x > x1) & (x < x1 + dx)))
    print(f"{run}: t = {t:g} s, dx = {dx:g} m, H = {H:g} m ({os.path.basename(path)})")
    worst = 0.0
    for band in range(5):
        lo, hi = z0 + H * band / 5, z0 + H * (band + 1) / 5
        sel = side & (z >= lo) & (z < hi)
        if not sel.any():
            continue
        expect = rho0 * g * (z0 + H - z[sel])
        err = p[sel].sum() / expect.sum() - 1
        if band < 4:
            worst = max(worst, abs(err))
        print(f"  wall band {band} (depth {H - (hi - z0):.3f}-{H - (lo - z0):.3f} m): p / hydrostatic - 1 = {err:+.4f}"
              f" ({sel.sum()} wall particles)")
    fluid = kind == 0
    gap = min((x[fluid] - x0).min(), (x1 - x[fluid]).min(), (z[fluid] - z0).min())
    vmax = np.linalg.norm(vel[fluid], axis=1).max()
    print(f"  worst band below the surface: {100 * worst:.2f} %; gap {gap / dx:.3f} dx; largest speed {vmax:.3g} m/s"
          f" = {vmax / math.sqrt(g * H):.2e} sqrt(gH)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    args = ap.parse_args()
    for r in args.runs:
        analyse(r)


if __name__ == "__main__":
    sys.exit(main())
