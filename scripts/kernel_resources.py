#!/usr/bin/python3
"""Per-kernel registers, spills and stack of the CUDA backend, as one table.

usage: kernel_resources.py ptxas BUILD_LOG      (a build with -Xptxas=-v: scripts/gpu_carry.sh)
       kernel_resources.py cuobjdump FILE|-     (cuobjdump --dump-resource-usage output)

ptxas reports registers, stack frame and spill stores/loads per compiled function; cuobjdump
reports REG, STACK and LOCAL (local memory: spills and local arrays). The same template kernel is
compiled in several translation units with the same result: each name is listed once. The last
line sums up (most registers, any spill), so a log reader sees at once whether a kernel spills.
"""
import re
import shutil
import subprocess
import sys


def demangle(names):
    tool = shutil.which("c++filt") or shutil.which("cu++filt")
    if not tool or not names:
        return {n: n for n in names}
    out = subprocess.run([tool], input="\n".join(names), capture_output=True, text=True).stdout.splitlines()
    return dict(zip(names, out)) if len(out) == len(names) else {n: n for n in names}


def short(name):
    for ns in ("gridsph::cuda_detail::", "(anonymous namespace)::", "gridsph::"):
        name = name.replace(ns, "")
    # CUB's kernels: the kernel's name and its key type; the policy machinery adds nothing here.
    m = re.match(r"void cub::\S+?::(\w+Kernel)<.*?policy_hub<([^,>]+)", name)
    if m:
        return f"cub {m.group(1)} <{m.group(2)}>"
    m = re.match(r"void cub::\S+?::(\w+Kernel)<", name)
    if m:
        return f"cub {m.group(1)}"
    # Ours: the name and its template arguments (policy, dimension); the parameters follow from them.
    m = re.match(r"(?:void )?(\w+(?:<[^()]*>)?)\(", name)
    return m.group(1) if m else name


def from_ptxas(text):
    rows, current, entry = {}, None, set()
    for line in text.splitlines():
        m = re.search(r"Compiling entry function '([^']+)'", line)
        if m:
            entry.add(m.group(1))
        m = re.search(r"Function properties for (\S+)", line)
        if m:
            current = m.group(1)
            rows.setdefault(current, {})
            continue
        m = re.search(r"(\d+) bytes stack frame, (\d+) bytes spill stores, (\d+) bytes spill loads", line)
        if m and current:
            rows[current].update(stack=int(m.group(1)), spill_st=int(m.group(2)), spill_ld=int(m.group(3)))
            continue
        m = re.search(r"Used (\d+) registers", line)
        if m and current:
            rows[current]["reg"] = int(m.group(1))
            current = None
    # Only kernels (entry functions) have a register count of their own.
    return {k: v for k, v in rows.items() if k in entry and "reg" in v}


def from_cuobjdump(text):
    rows, current = {}, None
    for line in text.splitlines():
        m = re.match(r"\s*Function (\S+):", line)
        if m:
            current = m.group(1)
            continue
        m = re.search(r"REG:(\d+) STACK:(\d+) SHARED:(\d+) LOCAL:(\d+)", line)
        if m and current:
            rows[current] = dict(reg=int(m.group(1)), stack=int(m.group(2)), local=int(m.group(4)))
            current = None
    return rows


def main():
    if len(sys.argv) != 3 or sys.argv[1] not in ("ptxas", "cuobjdump"):
        sys.exit(__doc__)
    text = sys.stdin.read() if sys.argv[2] == "-" else open(sys.argv[2], errors="replace").read()
    rows = from_ptxas(text) if sys.argv[1] == "ptxas" else from_cuobjdump(text)
    if not rows:
        print("  (no kernel found in the report)")
        return
    names = demangle(sorted(rows))
    if sys.argv[1] == "ptxas":
        print(f"  {'reg':>4} {'stack':>6} {'spill st':>8} {'spill ld':>8}  kernel")
        for k in sorted(rows, key=lambda k: (-rows[k]["reg"], names[k])):
            r = rows[k]
            print(f"  {r['reg']:>4} {r.get('stack', 0):>6} {r.get('spill_st', 0):>8} {r.get('spill_ld', 0):>8}  {short(names[k])}")
        spills = sum(1 for r in rows.values() if r.get("spill_st", 0) or r.get("spill_ld", 0))
    else:
        print(f"  {'reg':>4} {'stack':>6} {'local':>6}  kernel")
        for k in sorted(rows, key=lambda k: (-rows[k]["reg"], names[k])):
            r = rows[k]
            print(f"  {r['reg']:>4} {r['stack']:>6} {r['local']:>6}  {short(names[k])}")
        spills = sum(1 for r in rows.values() if r["local"])
    most = max(rows.values(), key=lambda r: r["reg"])["reg"]
    print(f"  SUMMARY {len(rows)} kernels, at most {most} registers, {spills} with spills or local memory")


if __name__ == "__main__":
    main()
