#!/usr/bin/python3
"""Predicted cost of the CPU solver's pair loops on CPUs this machine does not have.

Compiles src/cpu/cpu_solver.cpp with its own build command (read from a build tree's
compile_commands.json) to assembly, once per target -march, with the row loops' SIMD chunks
marked (GRIDSPH_MCA_MARKERS, src/cpu/row_chunks.hpp), and hands each marked chunk of the paper
scheme's density and force passes to llvm-mca (Debian's llvm-19) with that CPU's scheduling
model. A chunk is W candidates (the policy's cpu_lanes: 8, or 16 for grid), so cycles per chunk
/ W is the cost of one candidate; grid/double and gridf/single of those are the model's ratios.

  near: the reach test of a chunk (every chunk runs it);
  pair: the physics of a chunk with a lane in reach.

Each pass has three chunk loops: the own row's and the other rows' fluid candidates (the same
code, twice) and the wall candidates; the table gives the fluid rows' figures (the first) and
the wall's. -fno-reorder-blocks keeps each marked chunk in one piece of text (without it GCC
rotates the loop and splits the chunk); it changes the layout, not the instructions.

Usage: bench/mca/pair_loops_mca.py BUILD_DIR [--targets skylake-avx512,...] [--extra FLAGS]
       [--out DIR] [--dims 2,3]
"""
import argparse
import json
import os
import re
import shlex
import subprocess
import sys

# -march for the compiler, -mcpu for llvm-mca (the same names but x86-64-v3: no model of its
# own; haswell is the oldest CPU it describes).
TARGETS = {
    "skylake-avx512": "skylake-avx512",
    "icelake-server": "icelake-server",
    "sapphirerapids": "sapphirerapids",
    "znver2": "znver2",
    "znver3": "znver3",
    "znver4": "znver4",
    "x86-64-v3": "haswell",
}
POLICIES = {"double": "DoublePolicy", "single": "SinglePolicy", "grid": "GridPolicy", "gridf": "GridFloatPolicy"}


def lanes(src, march, extra):
    """Each mode's chunk width for this target: cpu_lanes in src/core/precision.hpp, where grid's
    is GRIDSPH_GRID_LANES (16 with AVX-512, 8 without, or as -D in the extra flags)."""
    text = open(os.path.join(src, "src/core/precision.hpp")).read()
    m = re.search(r"-DGRIDSPH_GRID_LANES=(\d+)", " ".join(extra))
    if m:
        grid = int(m.group(1))
    else:
        macros = subprocess.run(["g++", "-march=" + march, *extra, "-dM", "-E", "-x", "c++", "/dev/null"],
                                capture_output=True, text=True, check=True).stdout
        grid = 16 if "__AVX512F__" in macros else 8
    out = {}
    for mode, p in POLICIES.items():
        m = re.search(r"struct %s\b[^{]*\{[^}]*?cpu_lanes\s*=\s*(\w+)" % p, text)
        out[mode] = grid if m.group(1) == "GRIDSPH_GRID_LANES" else int(m.group(1))
    return out


def compile_command(build):
    for e in json.load(open(os.path.join(build, "compile_commands.json"))):
        if e["file"].endswith("src/cpu/cpu_solver.cpp"):
            return e["directory"], shlex.split(e["command"])
    sys.exit("pair_loops_mca: src/cpu/cpu_solver.cpp is not in %s/compile_commands.json" % build)


def assemble(build, march, extra, out):
    cwd, cmd = compile_command(build)
    args = []
    skip = False
    for a in cmd:
        if skip:
            skip = False
            continue
        if a in ("-o", "-c"):
            skip = True
            continue
        if a.startswith("-march=") or a.startswith("-mtune="):
            continue
        args.append(a)
    src = [a for a in cmd if a.endswith("cpu_solver.cpp")][-1]
    args = [a for a in args if a != src]
    args += ["-march=" + march, "-fno-reorder-blocks", "-DGRIDSPH_MCA_MARKERS", *extra, "-S", "-o", out, src]
    subprocess.run(args, cwd=cwd, check=True)


def regions(asm_path):
    """(function, region name, lines, whole) for every marked region, in text order. whole is
    False where the next marker is not the region's END, or where a jump inside the region goes
    back to a label inside it: GCC compiled the chunk as a loop (16 lanes of grid without
    AVX-512 become a loop of two 8-lane halves), and the text is not one chunk. Forward jumps
    stay: llvm-mca reads the text as one block, every branch not taken, so a block that GCC
    moved out of line (the masked scatter of the Newton's-third-law update when lanes are
    masked) is not counted: the same for every mode."""
    fn = None
    cur = None
    for line in open(asm_path):
        if re.match(r"^[A-Za-z_$][\w.$]*:$", line):
            fn = line[:-2]
        m = re.search(r"# LLVM-MCA-(BEGIN|END) (\w+)", line)
        if m:
            if cur is not None:
                whole = m.group(1) == "END" and m.group(2) == cur[1]
                seen = set()
                for l in cur[2]:
                    if re.match(r"^\.L\w+:", l):
                        seen.add(l.split(":")[0])
                    j = re.match(r"\tj\w+\s+(\.L\w+)", l)
                    if j and j.group(1) in seen:
                        whole = False
                yield (*cur, whole)
                cur = None
            if m.group(1) == "BEGIN":
                cur = (fn, m.group(2), [])
            continue
        if cur is not None and (re.match(r"^\.L\w+:", line) or
                                (line.startswith("\t") and not line.startswith("\t.") and not line.startswith("\t#"))):
            cur[2].append(line)


def demangle(names):
    res = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True, text=True, check=True)
    return dict(zip(names, res.stdout.split("\n")))


def mca(mcpu, lines, path):
    with open(path, "w") as f:
        f.writelines(lines)
    res = subprocess.run(["llvm-mca-19", "-mcpu=" + mcpu, "-iterations=100", path],
                         capture_output=True, text=True)
    if res.returncode != 0:
        sys.exit("llvm-mca failed on %s:\n%s" % (path, res.stderr[-2000:]))
    cyc = float(re.search(r"Total Cycles:\s+(\d+)", res.stdout).group(1)) / 100
    insts = int(re.search(r"Instructions:\s+(\d+)", res.stdout).group(1)) // 100
    return cyc, insts


def select(dem, mode, d, passname):
    """The marked chunks of the paper scheme's pass for one policy and dimension."""
    p = POLICIES[mode]
    if passname == "density":
        pat = "gridsph::cpu::density_half_with<gridsph::%s, %d, gridsph::CubicSpline<%d," % (p, d, d)
        return pat in dem
    # force_half itself where it is out of line (flattened, src/cpu/half_stencil.hpp), else the
    # solver's forces() that inlined it
    if ("gridsph::cpu::force_half<gridsph::%s, %d>(" % (p, d)) in dem:
        return True
    pat = "gridsph::(anonymous namespace)::CpuSolver<gridsph::%s, %d>::forces()" % (p, d)
    return dem.startswith(pat) or ("{lambda(int)" in dem and pat in dem)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("build")
    ap.add_argument("--targets", default=",".join(TARGETS))
    ap.add_argument("--extra", default="")
    ap.add_argument("--out", default="/tmp/gridsph-mca")
    ap.add_argument("--dims", default="2,3")
    a = ap.parse_args()
    src = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    os.makedirs(a.out, exist_ok=True)
    print("%-15s %s %-7s %-6s %3s | %9s %9s | %9s %9s | %8s" % (
        "target", "D", "pass", "mode", "W", "near c/ch", "pair c/ch", "fluid c/cand", "wall c/cand", "vs base"))
    for t in a.targets.split(","):
        asm = os.path.join(a.out, "cpu_solver_%s%s.s" % (t, re.sub(r"\W", "", a.extra)))
        if not os.path.exists(asm):
            assemble(a.build, t, a.extra.split(), asm)
        w = lanes(src, t, a.extra.split())
        regs = list(regions(asm))
        dem = demangle(sorted({r[0] for r in regs if r[0]}))
        for d in [int(x) for x in a.dims.split(",")]:
            for passname in ("density", "force"):
                per = {}
                for mode in POLICIES:
                    mine = [r for r in regs if r[0] and select(dem[r[0]], mode, d, passname)]
                    near = [r for r in mine if r[1] == "near"]
                    pair = [r for r in mine if r[1] == "pair"]
                    # the fluid rows' chunks are the first two of each kind (the same code
                    # twice), the wall's the last: time the first whole fluid one, and the wall's
                    fn = [r for r in near[:2] if r[3]]
                    fp = [r for r in pair[:2] if r[3]]
                    if len(near) < 3 or len(pair) < 3 or not fn or not fp:
                        print("%-15s %d %-7s %-6s %3d | not straight-line code: %d of %d chunks are loops or split" % (
                            t, d, passname, mode, w[mode], sum(not r[3] for r in near + pair), len(near + pair)))
                        continue
                    tag = "%s_%dd_%s_%s" % (t, d, passname, mode)
                    cn, _ = mca(TARGETS[t], fn[0][2], os.path.join(a.out, tag + "_near.s"))
                    cp, _ = mca(TARGETS[t], fp[0][2], os.path.join(a.out, tag + "_pair.s"))
                    wall = float("nan")
                    if near[-1][3] and pair[-1][3]:
                        wn, _ = mca(TARGETS[t], near[-1][2], os.path.join(a.out, tag + "_wnear.s"))
                        wp, _ = mca(TARGETS[t], pair[-1][2], os.path.join(a.out, tag + "_wpair.s"))
                        wall = (wn + wp) / w[mode]
                    per[mode] = ((cn + cp) / w[mode], wall, cn, cp)
                for mode, (fc, wc, cn, cp) in per.items():
                    base = {"grid": "double", "gridf": "single"}.get(mode)
                    rel = "%.2fx" % (fc / per[base][0]) if base in per else ""
                    print("%-15s %d %-7s %-6s %3d | %9.1f %9.1f | %12.2f %11.2f | %8s" % (
                        t, d, passname, mode, w[mode], cn, cp, fc, wc, rel))
        sys.stdout.flush()


if __name__ == "__main__":
    main()
