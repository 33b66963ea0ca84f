#!/usr/bin/python3
"""Draw one gridsph frame (.vtp) as a particle picture, coloured by a point array.

Usage: /usr/bin/python3 scripts/plot_frame.py FRAME.vtp OUT.png [--color speed|pressure|density]
Fluid particles are coloured, boundary particles grey. Needs python3-vtk9 and python3-matplotlib.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from frame_arrays import read_frame


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("frame")
    ap.add_argument("out")
    ap.add_argument("--color", default="speed")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    frame = read_frame(a.frame)
    pts, kind, val = frame["Points"], frame["type"], frame[a.color]
    fluid, wall = kind == 0, kind == 1
    fig, ax = plt.subplots(figsize=(8, 4.2), dpi=110)
    ax.scatter(pts[wall, 0], pts[wall, 1], s=2, c="0.6", marker="s", linewidths=0)
    sc = ax.scatter(pts[fluid, 0], pts[fluid, 1], s=3, c=val[fluid], cmap="viridis", linewidths=0)
    fig.colorbar(sc, ax=ax, label=a.color)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    top = pts[fluid, 1].max() if fluid.any() else pts[:, 1].max()
    ax.set_ylim(pts[:, 1].min() - 0.005, max(top, pts[wall, 1].max() * 0.6) + 0.01)
    if a.title:
        ax.set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.out)


if __name__ == "__main__":
    main()
