#!/usr/bin/env python3
"""Times the filling of mesh parts at scale: a torus of about 10^5 triangles filled with fluid
(about 10^7 particles by default) and a sphere of about 10^5 triangles walled with 3 layers, in
one case, through `gridsph check` (which builds the case's particles exactly as a run does and
prints each part's particles, seconds and the process' peak memory after it). The whole
process' wall time and peak memory come from /usr/bin/time -v.

    /usr/bin/python3 bench/mesh_fill.py BUILD_DIR/gridsph [--particles 1e7] [--threads N] [--keep DIR]

Issue 29's goal: 10^7 particles from a 10^5-triangle mesh in under 60 s on 2 cores. Needs NumPy.
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
from make_meshes import write_stl  # noqa: E402  (the shipped meshes' writer: binary STL)


def torus(R, r, n, m):
    """n x m quads about the z axis, two triangles each, outward."""
    u = 2 * np.pi * np.arange(n) / n
    w = 2 * np.pi * np.arange(m) / m
    U, W = np.meshgrid(u, w, indexing="ij")
    v = np.stack([(R + r * np.cos(W)) * np.cos(U), (R + r * np.cos(W)) * np.sin(U), r * np.sin(W)], -1).reshape(-1, 3)
    i, j = np.meshgrid(np.arange(n), np.arange(m), indexing="ij")
    a, b = i * m + j, ((i + 1) % n) * m + j
    c, d = ((i + 1) % n) * m + (j + 1) % m, i * m + (j + 1) % m
    f = np.concatenate([np.stack([a, b, c], -1).reshape(-1, 3), np.stack([a, c, d], -1).reshape(-1, 3)])
    return v, f


def uv_sphere(centre, radius, n_lat, n_lon):
    """Rings of latitude between two poles, outward."""
    verts = [(0.0, 0.0, radius)]
    for k in range(1, n_lat):
        th = math.pi * k / n_lat
        for q in range(n_lon):
            ph = 2 * math.pi * q / n_lon
            verts.append((radius * math.sin(th) * math.cos(ph), radius * math.sin(th) * math.sin(ph), radius * math.cos(th)))
    verts.append((0.0, 0.0, -radius))
    v = np.array(verts) + np.asarray(centre)
    south = len(verts) - 1
    ring = lambda k, q: 1 + (k - 1) * n_lon + q % n_lon  # noqa: E731
    f = [(0, ring(1, q), ring(1, q + 1)) for q in range(n_lon)]
    for k in range(1, n_lat - 1):
        for q in range(n_lon):
            f += [(ring(k, q), ring(k + 1, q), ring(k + 1, q + 1)), (ring(k, q), ring(k + 1, q + 1), ring(k, q + 1))]
    f += [(ring(n_lat - 1, q), south, ring(n_lat - 1, q + 1)) for q in range(n_lon)]
    return v, np.array(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("gridsph")
    ap.add_argument("--particles", type=float, default=1e7, help="fluid particles in the torus (default 1e7)")
    ap.add_argument("--threads", type=int, default=0, help="OMP_NUM_THREADS (0: all cores)")
    ap.add_argument("--keep", help="write the meshes and case here and keep them")
    args = ap.parse_args()
    folder = args.keep or tempfile.mkdtemp(prefix="gridsph_mesh_fill_")
    os.makedirs(folder, exist_ok=True)
    R, r = 0.3, 0.1
    tv, tf = torus(R, r, 224, 224)  # 100,352 triangles
    sv, sf = uv_sphere((0.0, 0.0, 0.35), 0.15, 160, 316)  # 100,488 triangles
    write_stl(os.path.join(folder, "torus.stl"), tv, tf)
    write_stl(os.path.join(folder, "sphere.stl"), sv, sf)
    dx = (2 * math.pi ** 2 * R * r * r / args.particles) ** (1 / 3)
    case = os.path.join(folder, "mesh_fill.toml")
    with open(case, "w") as o:
        o.write(f"""# bench/mesh_fill.py: a torus of fluid and a walled sphere, {len(tf)} and {len(sf)} triangles
[case]
name = "mesh_fill"
dimension = 3
[domain]
min = [-0.45, -0.45, -0.15]
max = [0.45, 0.45, 0.55]
[resolution]
dx = {dx:.9g}
[physics]
gravity = [0.0, 0.0, -9.81]
[[geometry]]
name = "torus"
file = "torus.stl"
role = "fluid"
[[geometry]]
name = "sphere"
file = "sphere.stl"
role = "wall"
layers = 3
""")
    env = dict(os.environ)
    if args.threads:
        env["OMP_NUM_THREADS"] = str(args.threads)
    p = subprocess.run(["/usr/bin/time", "-v", args.gridsph, "check", case], capture_output=True, text=True, env=env)
    if p.returncode:
        sys.exit(f"gridsph check failed ({p.returncode}):\n{p.stdout}\n{p.stderr}")
    rows = [l.split() for l in p.stdout.splitlines() if re.match(r"\s+(torus|sphere)\s+(fluid|wall)\s", l)]
    wall = re.search(r"Elapsed \(wall clock\) time.*: (\S+)", p.stderr).group(1)
    rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", p.stderr).group(1)) / 1024
    mins, secs = wall.split(":")[-2:]
    print(f"dx = {dx:.4g} m, threads = {args.threads or os.cpu_count()}")
    print("| part | role | triangles | particles | fill/mesh | seconds | peak MiB after it |")
    print("|---|---|---|---|---|---|---|")
    for c in rows:  # name role triangles particles particle_m3 mesh_m3 ratio [%] seconds peak
        ratio = f"{c[6]} %" if c[6] != "-" else "-"
        tail = c[8:] if c[6] != "-" else c[7:]
        print(f"| {c[0]} | {c[1]} | {c[2]} | {c[3]} | {ratio} | {tail[0]} | {tail[1]} |")
    print(f"whole `gridsph check` process: {float(mins) * 60 + float(secs):.1f} s, peak {rss:.0f} MiB")
    if not args.keep:
        for f in os.listdir(folder):
            os.remove(os.path.join(folder, f))
        os.rmdir(folder)


if __name__ == "__main__":
    main()
