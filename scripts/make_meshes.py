#!/usr/bin/env python3
"""Writes the meshes of the shipped mesh cases (cases/meshes/), so that their provenance is this
script and nothing downloaded. Needs NumPy (python3-numpy).

    /usr/bin/python3 scripts/make_meshes.py [--out cases/meshes]

tank.stl (binary STL): the 3D dam break's tank (cases/dam_break_3d.toml: 4a x a x 5a inside,
  a = 0.05715 m) as one closed solid, walls `wall` thick, open at the top: outer box, a rim at the
  top, the cavity's sides and floor; 28 triangles on 16 shared vertices.
beach_tank.stl, beach.asc: cases/beach_3d.toml's wave tank (0.8 x 0.1 x 0.3 m inside, walls
  6 dx and floor 8 dx thick at dx = 0.01 m) and its sloping beach as an ESRI ASCII height map:
  flat for x < 0.3 m, then rising 1 in 2.5 to z = 0.2 m at the far wall; its cell centres span
  the tank's floor exactly (xllcenter, yllcenter 0).
spheric2_obstacle.stl (ASCII STL): SPHERIC Test 2's box (Kleefsman et al. 2005), 0.161 x 0.403 x
  0.161 m on the tank floor at x = 2.3955 m, cases/spheric2_3d.toml's [[wall]] box as a mesh
  (cases/spheric2_mesh_3d.toml).
cylinder.ply (ASCII PLY): a vertical cylinder standing on the tank's floor, the obstacle the
  surge hits; `segments` sides and two capped ends (fans around a centre vertex).
ramp.obj (OBJ): a wedge across the tank (cases/dam_break_ramp_3d.toml) that the surge runs up:
  its slope rises from the floor at x = 2a to a/2 at x = 3a, where it drops vertically; the prism
  reaches into the tank's walls and floor, so its only faces in the water are the slope and the
  drop (the wall particles in the tank's solid are the tank's).
Each mesh is checked before it is written: every edge is used by exactly two triangles (closed),
and its volume is the analytic one.
"""
import argparse
import math
import os
import struct

import numpy as np

A = 0.05715               # Martin & Moyce's column width [m]
DX = A / 16               # the case's dx
L, W, H = 4 * A, A, 5 * A  # tank inside
WALL = 6 * DX             # twice the 3 layers of dx, so each face keeps its own layers


def tank(L=L, W=W, H=H, t=WALL, floor=WALL):
    """A closed solid: the box [-t, L+t] x [-t, W+t] x [-floor, H] less the cavity [0, L] x [0, W] x [0, H]."""
    o = [(-t, -t), (L + t, -t), (L + t, W + t), (-t, W + t)]  # outer rectangle, counter-clockwise from +z
    i = [(0, 0), (L, 0), (L, W), (0, W)]                       # inner rectangle
    v = [(x, y, -floor) for x, y in o] + [(x, y, H) for x, y in o] + [(x, y, 0) for x, y in i] + [(x, y, H) for x, y in i]
    ob, ot, ib, it = 0, 4, 8, 12  # first index of each ring
    f = []

    def quad(a, b, c, d):  # a b c d counter-clockwise seen from the side the normal points to
        f.extend([(a, b, c), (a, c, d)])

    quad(ob + 0, ob + 3, ob + 2, ob + 1)  # outer bottom, facing -z
    quad(ib + 0, ib + 1, ib + 2, ib + 3)  # cavity floor, facing +z (into the cavity, out of the solid)
    for k in range(4):
        n = (k + 1) % 4
        quad(ob + k, ob + n, ot + n, ot + k)  # outer side, facing out
        quad(ib + n, ib + k, it + k, it + n)  # cavity side, facing into the cavity
        quad(ot + k, ot + n, it + n, it + k)  # rim at z = H, facing +z
    volume = (L + 2 * t) * (W + 2 * t) * (H + floor) - L * W * H
    return np.array(v, float), np.array(f, int), volume


def cylinder(centre, radius, height, segments=96):
    cx, cy, z0 = centre
    ang = 2 * np.pi * np.arange(segments) / segments
    ring = np.stack([cx + radius * np.cos(ang), cy + radius * np.sin(ang)], axis=1)
    v = [(x, y, z0) for x, y in ring] + [(x, y, z0 + height) for x, y in ring] + [(cx, cy, z0), (cx, cy, z0 + height)]
    b, t = 2 * segments, 2 * segments + 1
    f = []
    for k in range(segments):
        n = (k + 1) % segments
        f += [(k, n, segments + n), (k, segments + n, segments + k)]  # side, facing out
        f += [(b, n, k), (t, segments + k, segments + n)]             # caps, facing -z and +z
    # The polygon's area (the mesh's own volume), not pi r^2.
    volume = 0.5 * segments * radius * radius * math.sin(2 * math.pi / segments) * height
    return np.array(v, float), np.array(f, int), volume


def check(name, v, f, volume):
    edges = {}
    for tri in f:
        for a, b in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            edges[(min(a, b), max(a, b))] = edges.get((min(a, b), max(a, b)), 0) + 1
    bad = [e for e, n in edges.items() if n != 2]
    assert not bad, f"{name}: {len(bad)} edges not used twice, first {bad[0]}"
    p = v[f]
    signed = np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2])).sum() / 6
    assert abs(signed - volume) < 1e-9 * volume, f"{name}: volume {signed} (orientation?), expected {volume}"
    print(f"{name}: {len(f)} triangles, {len(v)} vertices, closed, volume {signed:.9g} m^3")


def write_stl(path, v, f):
    with open(path, "wb") as o:
        o.write(b"gridsph scripts/make_meshes.py".ljust(80, b" "))
        o.write(struct.pack("<I", len(f)))
        for tri in f:
            p = v[tri]
            n = np.cross(p[1] - p[0], p[2] - p[0])
            n = n / np.linalg.norm(n)
            o.write(struct.pack("<12fH", *n, *p[0], *p[1], *p[2], 0))


def box(lo, hi):
    v = [(hi[0] if k & 1 else lo[0], hi[1] if k & 2 else lo[1], hi[2] if k & 4 else lo[2]) for k in range(8)]
    f = [(0, 2, 3), (0, 3, 1), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
         (2, 6, 7), (2, 7, 3), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)]
    volume = float(np.prod(np.subtract(hi, lo)))
    return np.array(v, float), np.array(f, int), volume


def write_stl_ascii(path, v, f):
    with open(path, "w") as o:
        o.write("solid gridsph_make_meshes\n")
        for tri in f:
            p = v[tri]
            n = np.cross(p[1] - p[0], p[2] - p[0])
            n = n / np.linalg.norm(n)
            o.write(f" facet normal {n[0]!r} {n[1]!r} {n[2]!r}\n  outer loop\n")
            for q in p:
                o.write(f"   vertex {q[0]!r} {q[1]!r} {q[2]!r}\n")
            o.write("  endloop\n endfacet\n")
        o.write("endsolid gridsph_make_meshes\n")


def write_ply(path, v, f):
    with open(path, "w") as o:
        o.write(f"ply\nformat ascii 1.0\ncomment gridsph scripts/make_meshes.py\nelement vertex {len(v)}\n"
                "property double x\nproperty double y\nproperty double z\n"
                f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n")
        for p in v:
            o.write(f"{p[0]!r} {p[1]!r} {p[2]!r}\n")
        for tri in f:
            o.write(f"3 {tri[0]} {tri[1]} {tri[2]}\n")


def ramp(x0, x1, height, W=W, t=WALL):
    """A triangular prism along y over [-t, W + t]: in (x, z) the slope from (x0, 0) to (x1, height)
    continued down to z = -t, the vertical face x = x1, and the base z = -t."""
    xs = x0 - t * (x1 - x0) / height  # where the slope meets z = -t
    tri = [(xs, -t), (x1, -t), (x1, height)]  # counter-clockwise seen from -y
    v = [(x, -t, z) for x, z in tri] + [(x, W + t, z) for x, z in tri]
    f = [(0, 1, 2), (3, 5, 4),           # the ends at y = -t (facing -y) and y = W + t (facing +y)
         (0, 3, 4), (0, 4, 1),           # base, facing -z
         (1, 4, 5), (1, 5, 2),           # the drop x = x1, facing +x
         (2, 5, 3), (2, 3, 0)]           # the slope, facing up and upstream
    volume = 0.5 * (x1 - xs) * (height + t) * (W + 2 * t)
    return np.array(v, float), np.array(f, int), volume


def write_obj(path, v, f):
    with open(path, "w") as o:
        o.write("# gridsph scripts/make_meshes.py\n")
        for p in v:
            o.write(f"v {p[0]!r} {p[1]!r} {p[2]!r}\n")
        for tri in f:
            o.write(f"f {tri[0] + 1} {tri[1] + 1} {tri[2] + 1}\n")


def write_beach(path, length=0.8, width=0.1, cell=0.02):
    nx, ny = int(round(length / cell)) + 1, int(round(width / cell)) + 1
    x = np.arange(nx) * cell
    z = np.maximum(0.0, (x - 0.3) / 2.5)
    with open(path, "w") as o:
        o.write(f"ncols {nx}\nnrows {ny}\nxllcenter 0\nyllcenter 0\ncellsize {cell!r}\nNODATA_value -9999\n")
        for _ in range(ny):  # every row alike (north first)
            o.write(" ".join(f"{h:.6f}" for h in z) + "\n")
    print(f"beach.asc: {nx} x {ny} heights, {z.min():.3f} .. {z.max():.3f} m")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "cases", "meshes"))
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    v, f, vol = tank()
    check("tank.stl", v, f, vol)
    write_stl(os.path.join(args.out, "tank.stl"), v, f)
    v, f, vol = tank(0.8, 0.1, 0.3, 0.06, 0.08)
    check("beach_tank.stl", v, f, vol)
    write_stl(os.path.join(args.out, "beach_tank.stl"), v, f)
    write_beach(os.path.join(args.out, "beach.asc"))
    v, f, vol = box((2.3955, 0.2985, 0.0), (2.5565, 0.7015, 0.161))
    check("spheric2_obstacle.stl", v, f, vol)
    write_stl_ascii(os.path.join(args.out, "spheric2_obstacle.stl"), v, f)
    # Mid-depth, 2.5a from the back wall, a/4 in radius, 1.5a tall.
    v, f, vol = cylinder((2.5 * A, 0.5 * A, 0.0), 0.25 * A, 1.5 * A)
    check("cylinder.ply", v, f, vol)
    write_ply(os.path.join(args.out, "cylinder.ply"), v, f)
    v, f, vol = ramp(2 * A, 3 * A, 0.5 * A)
    check("ramp.obj", v, f, vol)
    write_obj(os.path.join(args.out, "ramp.obj"), v, f)


if __name__ == "__main__":
    main()
