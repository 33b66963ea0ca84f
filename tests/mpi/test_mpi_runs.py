#!/usr/bin/python3
"""A case decomposed over MPI processes gives the single process's results.

`mpirun -np N gridsph run` on 1, 2, 3 and 4 ranks (oversubscribed on CI's two cores, one OpenMP
thread each) against a plain run of the same case:
- every particle's position, velocity and density after a fixed number of steps: bit-identical
  in every mode, 2D and 3D (the sums run in an order fixed by cell and particle, and every chunk
  of a pair loop is the same code wherever its row lies in the arrays); the requirement is RMS/dx
  <= 1e-12 in double, and the test reports both;
- the gauges (measured on each rank's backend, reduced over ranks) are bit-identical: maxima,
  integer sums and points summed by their owner;
- a long run with load balancing: no particle lost or duplicated by migration (every frame's id
  set and count), and still bit-identical at the end;
- halo neighbour sets: after one step the density of every particle, a sum of W over all of its
  neighbours within the kernel's support (W > 0 there), is the serial one to the bit, so no rank
  misses or doubles a neighbour across a cut;
- a rerun on the same rank count is bit-identical; a checkpoint written on 2 ranks resumes on 3
  (and one written by 1 process on 2);
- SIGTERM to mpirun: every rank stops after its step, one checkpoint, every rank exits 130 (mpirun
  reports its own status), and the resumed run ends where an uninterrupted one does;
- the parallel frame (.pvtp) reads back with vtkXMLPPolyDataReader with all particles in it;
- the CUDA backend's own code on 2 ranks (the emulated device): the GPU path's halo selection
  and packing, against the CPU;
- dynamic walls (dbc, mdbc) next to the cuts, mdbc's wider halo included, bit-identical on 2
  and 3 ranks.
Environment (set by ctest): GRIDSPH_BIN, MPIEXEC, GRIDSPH_EMULATED_BIN (optional: the program
linked with the emulated device). Prints 'N passed, M failed'.
"""
import csv
import filecmp
import glob
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import traceback

import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy

BIN = os.environ.get("GRIDSPH_BIN", "build/gridsph")
EMU = os.environ.get("GRIDSPH_EMULATED_BIN", "")
SRC = os.environ.get("GRIDSPH_SOURCE_DIR", ".")
MPIEXEC = os.environ.get("MPIEXEC", "mpirun") or "mpirun"
TMP = tempfile.mkdtemp(prefix="gridsph_mpi_")
CASE3D = os.path.join(SRC, "cases", "dam_break_3d.toml")
DX2D = 0.0017859375


def env():
    e = dict(os.environ)
    e.setdefault("OMP_NUM_THREADS", "1")
    e.setdefault("OMPI_ALLOW_RUN_AS_ROOT", "1")
    e.setdefault("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
    e["GRIDSPH_EMU_PROTECT"] = "0"  # the emulated device's long runs: no page protection per launch
    return e


def mpirun(np_, args, binary=BIN, **kw):
    cmd = [MPIEXEC, "--oversubscribe", "-np", str(np_), binary] + args
    return subprocess.run(cmd, capture_output=True, text=True, env=env(), **kw)


def serial(args, binary=BIN):
    return subprocess.run([binary] + args, capture_output=True, text=True, env=env())


def run_case(np_, out, extra, binary=BIN):
    """A run into `out` on np_ ranks (0: a plain process, no mpirun)."""
    args = ["run", "--out", out, "--overwrite", "--quiet", "--threads", "1"] + extra
    r = serial(args, binary) if np_ == 0 else mpirun(np_, args, binary)
    ok = (0, 130) if "--max-steps" in extra else (0,)  # --max-steps stops as an interruption does
    assert r.returncode in ok, (np_, r.returncode, r.stdout[-2000:], r.stderr[-2000:])
    return out


def last_frame(out):
    files = sorted(glob.glob(os.path.join(out, "frames", "last_step_*.pvtp")))
    files = files or sorted(glob.glob(os.path.join(out, "frames", "last_step_*.vtp")))
    assert files, f"no last_step frame in {out}"
    return files[-1]


def load(path):
    if path.endswith(".hdf"):
        r = vtk.vtkHDFReader()
    else:
        r = vtk.vtkXMLPPolyDataReader() if path.endswith(".pvtp") else vtk.vtkXMLPolyDataReader()
    r.SetFileName(path)
    r.Update()
    o = r.GetOutput()
    pd = o.GetPointData()
    ids = vtk_to_numpy(pd.GetArray("id"))
    order = np.argsort(ids, kind="stable")
    return {"n": o.GetNumberOfPoints(), "id": ids[order],
            "pos": vtk_to_numpy(o.GetPoints().GetData())[order],
            "vel": vtk_to_numpy(pd.GetArray("velocity"))[order],
            "rho": vtk_to_numpy(pd.GetArray("density"))[order]}


def agreement(a_out, b_out, dx):
    """(bit-identical?, RMS position difference / dx) of two runs' last frames."""
    a, b = load(last_frame(a_out)), load(last_frame(b_out))
    assert a["n"] == b["n"], (a["n"], b["n"])
    assert (a["id"] == b["id"]).all(), "the id sets differ"
    same = all((a[k] == b[k]).all() for k in ("pos", "vel", "rho"))
    d = (a["pos"].astype(np.float64) - b["pos"].astype(np.float64))
    rms = float(np.sqrt((d * d).sum(axis=1).mean())) / dx
    return same, rms


def gauges(out):
    return list(csv.DictReader(open(os.path.join(out, "gauges.csv"))))


def check_gauges_agree(a_out, b_out):
    ga, gb = gauges(a_out), gauges(b_out)
    assert len(ga) == len(gb) and len(ga) > 0, (len(ga), len(gb))
    assert list(ga[0].keys()) == list(gb[0].keys()), "gauges.csv columns differ"
    worst = 0.0
    for ra, rb in zip(ga, gb):
        for k in ra:
            x, y = float(ra[k]), float(rb[k])
            if x != y:
                worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1e-300))
    assert worst == 0, f"gauges differ by {worst:.3g} (relative)"
    return worst


# ---- agreement with one process ---------------------------------------------------------------

STEPS_2D = ["--max-steps", "200"]


def test_2d_every_mode_agrees_on_1_to_4_ranks():
    report = []
    for mode in ("double", "grid", "gridf", "single"):
        ref = run_case(0, os.path.join(TMP, f"s2_{mode}"), ["-p", mode] + STEPS_2D)
        for n in (1, 2, 3, 4) if mode == "double" else (3,):
            out = run_case(n, os.path.join(TMP, f"p2_{mode}_{n}"), ["-p", mode] + STEPS_2D)
            same, rms = agreement(ref, out, DX2D)
            g = check_gauges_agree(ref, out)
            report.append(f"{mode} {n} ranks: rms/dx {rms:.3g}, bit-identical {same}, gauges {g:.3g}")
            assert rms <= 1e-12, report[-1]
            assert same, report[-1]
    print("  " + "\n  ".join(report))


def test_3d_agrees_on_2_and_4_ranks():
    dx = 0.003571875
    for mode in ("double", "gridf"):
        ref = run_case(0, os.path.join(TMP, f"s3_{mode}"), [CASE3D, "-p", mode, "--max-steps", "30"])
        for n in (2, 4) if mode == "double" else (3,):
            out = run_case(n, os.path.join(TMP, f"p3_{mode}_{n}"), [CASE3D, "-p", mode, "--max-steps", "30"])
            same, rms = agreement(ref, out, dx)
            print(f"  3D {mode} {n} ranks: rms/dx {rms:.3g}, bit-identical {same}")
            assert rms <= 1e-12 and same, (mode, n, rms)
            check_gauges_agree(ref, out)


def test_halo_neighbour_sets_after_one_step():
    ref = run_case(0, os.path.join(TMP, "s_one"), ["--max-steps", "1"])
    for n in (2, 4):
        out = run_case(n, os.path.join(TMP, f"p_one_{n}"), ["--max-steps", "1"])
        a, b = load(last_frame(ref)), load(last_frame(out))
        assert (a["rho"] == b["rho"]).all(), f"{n} ranks: densities differ after one step"


def test_long_run_with_rebalancing_conserves_particles():
    extra = ["--t-end", "0.08", "--set", "time.output_interval=0.01", "--set", "time.frame_every=1"]
    ref = run_case(0, os.path.join(TMP, "s_long"), extra)
    out = run_case(3, os.path.join(TMP, "p_long"), extra)
    info = json.load(open(os.path.join(out, "run.json")))
    par = info["parallel"]
    assert par["ranks"] == 3 and par["rebalances"] >= 1, par
    assert len(par["per_rank"]) == 3 and all(r["halo_particles_per_step"] > 0 for r in par["per_rank"]), par
    n_all = info["particles"]["fluid"] + info["particles"]["boundary"]
    frames = sorted(glob.glob(os.path.join(out, "frames", "frame_*.pvtp")))
    assert len(frames) == 9, len(frames)  # t = 0, 0.01, ..., 0.08
    first = None
    for f in frames:
        d = load(f)
        assert d["n"] == n_all, (f, d["n"], n_all)  # vtkXMLPPolyDataReader: every piece, all particles
        assert len(np.unique(d["id"])) == d["n"], f"{f}: an id appears twice"
        first = d["id"] if first is None else first
        assert (d["id"] == first).all(), f"{f}: the id set changed"
    a = load(os.path.join(ref, "frames", os.path.basename(frames[-1]).replace(".pvtp", ".vtp")))
    b = load(frames[-1])
    assert all((a[k] == b[k]).all() for k in ("pos", "vel", "rho")), "the last frames differ"
    check_gauges_agree(ref, out)
    print(f"  3 ranks to t = 0.08 s: {par['rebalances']} rebalances, {par['decomposition']}")


def test_hdf5_frames_are_one_file_on_1_and_3_ranks():
    """[output] format = "hdf5": the processes write each frame into one file together (parallel
    HDF5, one piece each); vtkHDFReader reads every particle, and by id the positions, velocities
    and densities equal the single process's."""
    extra = ["-p", "grid", "--t-end", "0.02", "--set", "output.format=hdf5", "--set", "output.position=exact"]
    ref = run_case(0, os.path.join(TMP, "h5_s"), extra)
    names = sorted(os.listdir(os.path.join(ref, "frames")))
    assert names and all(n.endswith(".hdf") for n in names), names
    for n, level in ((1, 3), (3, 3), (3, 0)):  # deflated: collective writes; plain: independent ones
        out = run_case(n, os.path.join(TMP, f"h5_p{n}_{level}"), extra + ["--set", f"output.compression={level}"])
        assert sorted(os.listdir(os.path.join(out, "frames"))) == names, f"{n} ranks: one file per frame"
        with open(os.path.join(ref, "frames.hdf.series")) as f, open(os.path.join(out, "frames.hdf.series")) as g:
            assert json.load(f) == json.load(g)
        for name in names:
            a, b = load(os.path.join(ref, "frames", name)), load(os.path.join(out, "frames", name))
            assert a["n"] == b["n"] and (a["id"] == b["id"]).all(), (n, level, name, a["n"], b["n"])
            assert all((a[k] == b[k]).all() for k in ("pos", "vel", "rho")), (n, level, name)
    # A decomposed run's vtp pieces (.pvtp) converted to HDF5: one file per frame, the same values.
    vtp = run_case(3, os.path.join(TMP, "h5_vtp3"), extra[:4])
    r = serial(["convert", vtp, "--to", "hdf5"], BIN)
    assert r.returncode == 0, r.stderr
    for name in names:
        a, b = load(os.path.join(ref, "frames", name)), load(os.path.join(vtp, "frames", name))
        assert a["n"] == b["n"] and all((a[k] == b[k]).all() for k in ("id", "pos", "vel", "rho")), name
    print(f"  {len(names)} frames, one file each on 1 and 3 ranks")


def test_rerun_on_same_rank_count_is_bit_identical():
    a = run_case(3, os.path.join(TMP, "rerun_a"), ["-p", "grid"] + STEPS_2D)
    b = run_case(3, os.path.join(TMP, "rerun_b"), ["-p", "grid"] + STEPS_2D)
    pa = sorted(glob.glob(os.path.join(a, "frames", "last_step_*_p*.vtp")))
    pb = sorted(glob.glob(os.path.join(b, "frames", "last_step_*_p*.vtp")))
    assert len(pa) == 3 and len(pb) == 3
    for x, y in zip(pa, pb):
        assert open(x, "rb").read() == open(y, "rb").read(), (x, y)
    assert open(os.path.join(a, "gauges.csv")).read() == open(os.path.join(b, "gauges.csv")).read()


def test_resume_on_another_rank_count():
    ref = run_case(0, os.path.join(TMP, "s_res"), ["--max-steps", "300"])
    part = run_case(2, os.path.join(TMP, "p_res"), ["--max-steps", "150"])
    r = mpirun(3, ["run", "--resume", part, "--quiet", "--threads", "1", "--max-steps", "150"])
    assert r.returncode == 130, r.stderr[-2000:]
    same, rms = agreement(ref, part, DX2D)
    assert same, f"2 -> 3 ranks: rms/dx {rms:.3g}"
    # and a single process's checkpoint on 2 ranks
    part1 = run_case(0, os.path.join(TMP, "s_res1"), ["--max-steps", "150"])
    r = mpirun(2, ["run", "--resume", part1, "--quiet", "--threads", "1", "--max-steps", "150"])
    assert r.returncode == 130, r.stderr[-2000:]
    same, rms = agreement(ref, part1, DX2D)
    assert same, f"1 -> 2 ranks: rms/dx {rms:.3g}"


def test_sigterm_stops_all_ranks_with_one_checkpoint():
    # long enough (0.3 s, about 11,000 steps) that the signal lands mid-run on a fast machine
    extra = ["--t-end", "0.3", "--set", "time.output_interval=0.01", "--set", "time.frame_every=1"]
    ref = run_case(0, os.path.join(TMP, "s_term"), extra)
    out = os.path.join(TMP, "p_term")
    cmd = [MPIEXEC, "--oversubscribe", "-np", "2", BIN, "run", "--out", out, "--overwrite", "--quiet",
           "--threads", "1"] + extra
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env())
    deadline = time.time() + 60
    while time.time() < deadline and len(gauges_rows(out)) < 3:
        time.sleep(0.05)
    p.send_signal(signal.SIGTERM)
    _, err = p.communicate(timeout=120)
    # Every rank exits 130 after its checkpoint; OpenMPI's mpirun, itself signalled, then reports
    # its own status 1 for the job (MPICH passes 130 through): either is the interruption here.
    assert p.returncode in (130, 1), (p.returncode, err[-2000:])
    # (the ranks' own "interrupted at step ..." line may be lost with mpirun's forwarding of
    # their output as it ends: run.json is the record)
    info = json.load(open(os.path.join(out, "run.json")))
    assert info["status"] == "interrupted", info["status"]
    assert os.path.exists(os.path.join(out, "checkpoint.bin"))
    r = mpirun(2, ["run", "--resume", out, "--quiet", "--threads", "1"])
    assert r.returncode == 0, r.stderr[-2000:]
    a = load(os.path.join(ref, "frames", "frame_000030.vtp"))
    b = load(os.path.join(out, "frames", "frame_000030.pvtp"))
    assert all((a[k] == b[k]).all() for k in ("pos", "vel", "rho")), "the resumed run ends elsewhere"
    check_gauges_agree(ref, out)


def gauges_rows(out):
    try:
        return open(os.path.join(out, "gauges.csv")).read().splitlines()[1:]
    except OSError:
        return []


def test_cuda_backend_on_two_ranks_emulated_device():
    assert EMU and os.path.exists(EMU), "GRIDSPH_EMULATED_BIN is not set: the build has no emulated device"
    for mode in ("double", "grid"):
        cpu = run_case(0, os.path.join(TMP, f"cpu_{mode}"), ["-p", mode, "--max-steps", "100"])
        one = run_case(0, os.path.join(TMP, f"cuda1_{mode}"), ["-p", mode, "-b", "cuda", "--max-steps", "100"], EMU)
        two = run_case(2, os.path.join(TMP, f"cuda2_{mode}"), ["-p", mode, "-b", "cuda", "--max-steps", "100"], EMU)
        info = json.load(open(os.path.join(two, "run.json")))
        assert info["backend"] == "cuda" and info["parallel"]["ranks"] == 2, info.get("parallel")
        same12, rms12 = agreement(one, two, DX2D)
        same_cpu, rms_cpu = agreement(cpu, two, DX2D)
        print(f"  cuda (emulated) {mode}, 2 ranks: vs 1 rank rms/dx {rms12:.3g} (bit-identical {same12}), "
              f"vs cpu rms/dx {rms_cpu:.3g}")
        assert same12, f"{mode}: 2 ranks differ from 1 on the device path: {rms12:.3g}"
        limit = 1e-12 if mode == "double" else 1e-4
        assert rms_cpu <= limit, (mode, rms_cpu)


def migrated(out):
    """Particles that changed process over the run (every rank's exchanges)."""
    info = json.load(open(os.path.join(out, "run.json")))
    return sum(r["migrated_per_step"] for r in info["parallel"]["per_rank"]) * info["steps"]


def test_a_scheme_without_extra_state_agrees_on_3_ranks():
    """[scheme] with the summation density and leapfrog, the quintic kernel (support 3h: cells of
    3h), laminar viscosity and DualSPHysics' time step: bit-identical on 1 and 3 ranks (CPU), and
    on 2 ranks of the emulated device against one."""
    scheme = ["--set", "scheme.kernel=quintic", "--set", "scheme.viscosity=laminar", "--set", "scheme.nu=1e-4",
              "--set", "scheme.time_step=dualsphysics", "--max-steps", "150"]
    for mode in ("double", "grid"):
        ref = run_case(0, os.path.join(TMP, f"sch_s_{mode}"), ["-p", mode] + scheme)
        out = run_case(3, os.path.join(TMP, f"sch_p_{mode}"), ["-p", mode] + scheme)
        same, rms = agreement(ref, out, DX2D)
        print(f"  scheme (quintic, laminar) {mode}, 3 ranks: rms/dx {rms:.3g}, bit-identical {same}")
        assert same and rms <= 1e-12, (mode, rms)
        check_gauges_agree(ref, out)
    if EMU and os.path.exists(EMU):
        one = run_case(0, os.path.join(TMP, "sch_cuda1"), ["-b", "cuda"] + scheme, EMU)
        two = run_case(2, os.path.join(TMP, "sch_cuda2"), ["-b", "cuda"] + scheme, EMU)
        same, rms = agreement(one, two, DX2D)
        print(f"  scheme on the emulated device, 2 ranks: rms/dx {rms:.3g}, bit-identical {same}")
        assert same, rms


# The schemes whose particles carry state beyond the field list: a continuity density (with
# leapfrog: its last drho/dt), Verlet's previous-step values, the symplectic step's start values
# (which move with a particle that changes process at the half step). 1000 steps (0.03 - 0.04 s)
# so that particles do change process, at the step's start and at its half.
STATEFUL = [
    # with particle shifting: the owned particles move on after the corrector, from grad C over the halo
    ("modern_shifting", "grid", 3, ["--set", "scheme.preset=modern", "--set", "scheme.shifting=fickian"]),
    ("verlet", "grid", 3, ["--set", "scheme.integrator=verlet", "--set", "scheme.density=continuity",
                           "--set", "scheme.diffusion=fourtakas"]),
    ("leapfrog_continuity", "single", 2, ["--set", "scheme.density=continuity", "--set", "scheme.diffusion=molteni"]),
    ("symplectic_summation", "double", 2, ["--set", "scheme.integrator=symplectic"]),
    # not state, but derived values a ghost takes from its owner within the force pass
    ("antuono", "double", 3, ["--set", "scheme.preset=modern", "--set", "scheme.diffusion=antuono"]),
]


def test_schemes_with_state_agree_on_2_and_3_ranks():
    for name, mode, ranks, scheme in STATEFUL:
        extra = ["-p", mode, "--max-steps", "1000"] + scheme
        ref = run_case(0, os.path.join(TMP, f"st_s_{name}"), extra)
        out = run_case(ranks, os.path.join(TMP, f"st_p_{name}"), extra)
        same, rms = agreement(ref, out, DX2D)
        moved = migrated(out)
        print(f"  {name} ({mode}) on {ranks} ranks: bit-identical {same}, rms/dx {rms:.3g}, {moved:.0f} migrations")
        assert moved > 10, f"{name}: no particle changed process: the test proves nothing"
        assert same, f"{name} on {ranks} ranks differs from one process: rms/dx {rms:.3g}"
        check_gauges_agree(ref, out)


def test_schemes_with_state_resume_on_another_rank_count():
    """The carried state is in the merged checkpoint: 2 -> 3 ranks and 1 -> 2 ranks continue bit
    for bit (Verlet's previous-step values and step count; leapfrog's last drho/dt)."""
    for name, scheme in (("verlet", ["--set", "scheme.integrator=verlet"]),
                         ("continuity", ["--set", "scheme.density=continuity"])):
        ref = run_case(0, os.path.join(TMP, f"str_ref_{name}"), ["--max-steps", "600"] + scheme)
        for first, then in ((2, 3), (0, 2)):
            part = run_case(first, os.path.join(TMP, f"str_{first}_{name}"), ["--max-steps", "300"] + scheme)
            r = mpirun(then, ["run", "--resume", part, "--quiet", "--threads", "1", "--max-steps", "300"])
            assert r.returncode == 130, r.stderr[-2000:]
            same, rms = agreement(ref, part, DX2D)
            assert same, f"{name}: {first} -> {then} ranks: rms/dx {rms:.3g}"


def test_modern_scheme_on_two_ranks_of_the_emulated_device():
    assert EMU and os.path.exists(EMU), "GRIDSPH_EMULATED_BIN is not set: the build has no emulated device"
    extra = ["-b", "cuda", "-p", "grid", "--max-steps", "800", "--set", "scheme.preset=modern"]
    one = run_case(0, os.path.join(TMP, "stc_1"), extra, EMU)
    two = run_case(2, os.path.join(TMP, "stc_2"), extra, EMU)
    same, rms = agreement(one, two, DX2D)
    moved = migrated(two)
    print(f"  modern on 2 ranks of the emulated device: bit-identical {same}, rms/dx {rms:.3g}, {moved:.0f} migrations")
    assert moved > 0, "no particle changed process: the test proves nothing"
    assert same, rms
    # Antuono's diffusion: the ghosts' density gradients come from their owners on the device too
    extra = ["-b", "cuda", "-p", "double", "--max-steps", "300", "--set", "scheme.preset=modern",
             "--set", "scheme.diffusion=antuono"]
    one = run_case(0, os.path.join(TMP, "stc_ant_1"), extra, EMU)
    two = run_case(2, os.path.join(TMP, "stc_ant_2"), extra, EMU)
    same, rms = agreement(one, two, DX2D)
    print(f"  modern + antuono on 2 ranks of the emulated device: bit-identical {same}, rms/dx {rms:.3g}")
    assert same, rms


CHANNEL = os.path.join(SRC, "cases", "periodic_channel_2d.toml")
DX_CHANNEL = 0.0025


def test_periodic_channel_agrees_on_1_2_and_3_ranks():
    """A periodic axis split among processes: the end blocks are neighbours across the wrap, the
    particles crossing it migrate there and keep their ids, and the images are the same ghosts a
    single process makes of itself: bit-identical on 2 and 3 ranks (CPU, grid and double), and on
    2 ranks of the emulated device against one; a checkpoint of 1 process resumes on 2."""
    # a steep slope (45 degrees), so that within 1000 steps the layer moves a few cells: across the
    # cuts and the wrap
    steps = ["--max-steps", "1000", "--set", "physics.gravity=[9.81,-9.81]"]
    for mode in ("grid", "double"):
        ref = run_case(0, os.path.join(TMP, f"per_s_{mode}"), [CHANNEL, "-p", mode] + steps)
        for ranks in (2, 3):
            out = run_case(ranks, os.path.join(TMP, f"per_p{ranks}_{mode}"), [CHANNEL, "-p", mode] + steps)
            same, rms = agreement(ref, out, DX_CHANNEL)
            moved = migrated(out)
            print(f"  periodic channel {mode} on {ranks} ranks: bit-identical {same}, rms/dx {rms:.3g}, "
                  f"{moved:.0f} migrations")
            assert moved > 10, "no particle changed process: the test proves nothing"
            assert same, f"periodic channel on {ranks} ranks differs from one process: rms/dx {rms:.3g}"
            check_gauges_agree(ref, out)
    part = run_case(0, os.path.join(TMP, "per_res"), [CHANNEL, "-p", "grid"] + steps[2:] + ["--max-steps", "500"])
    r = mpirun(2, ["run", "--resume", part, "--quiet", "--threads", "1", "--max-steps", "500"])
    assert r.returncode == 130, r.stderr[-2000:]
    same, rms = agreement(os.path.join(TMP, "per_s_grid"), part, DX_CHANNEL)
    assert same, f"periodic 1 -> 2 ranks resumed: rms/dx {rms:.3g}"
    if EMU and os.path.exists(EMU):
        cuda = [CHANNEL, "-b", "cuda"] + steps[2:] + ["--max-steps", "300"]
        one = run_case(0, os.path.join(TMP, "per_cuda1"), cuda, EMU)
        two = run_case(2, os.path.join(TMP, "per_cuda2"), cuda, EMU)
        same, rms = agreement(one, two, DX_CHANNEL)
        print(f"  periodic channel on the emulated device, 2 ranks: rms/dx {rms:.3g}, bit-identical {same}")
        assert same, rms


def test_a_grid_too_small_for_the_ranks_is_refused():
    # dx = 0.03 m: 6 x 9 search cells, and no way to give 5 blocks two cells each
    coarse = ["--set", "resolution.dx=0.03", "--set", "tank.layers=1", "--set", "domain.min=[-0.1,-0.1]",
              "--set", "domain.max=[0.35,0.6]"]
    r = serial(["check", "--ranks", "5"] + coarse)
    assert r.returncode == 2 and "--ranks" in r.stderr and "cannot split" in r.stderr, (r.returncode, r.stderr)
    r = mpirun(5, ["run", "--out", os.path.join(TMP, "refused"), "--quiet"] + coarse)
    assert r.returncode == 2 and "cannot split" in r.stderr, (r.returncode, r.stderr[-2000:])
    assert r.stderr.count("cannot split") == 1, "one message, from the root"
    assert not os.path.exists(os.path.join(TMP, "refused", "run.json"))


SHELF = """
[[wall]]
# a shelf across the column near the height where the cuts of 2 and 3 processes lie: mdbc's ghost
# nodes of its top face reach across them (a wall owned below a cut gathers fluid 2 cells above it)
min = [0.008, 0.051]
max = [0.048, 0.0566]
"""


def test_dynamic_walls_agree_on_2_and_3_ranks():
    """dbc and mdbc walls on several processes (LayerExchange::refresh_walls): a wall next to a cut
    takes the state its owner computed; dbc's integrated density survives the moved cuts of load
    balancing (the rebuilt walls keep it); mdbc's halo is wider (3 cells: its ghost nodes' fluid
    lies up to 2 cells beyond a wall), which the shelf makes necessary: with the exchange's one
    layer the 2-rank mdbc run left one process at the step after a cut moved next to the shelf.
    Bit-identical on 2 and 3 ranks through cut moves and migrations, the measures (wall forces)
    too; a dbc run on 2 ranks resumes on 3; and on 2 ranks of the emulated device against one."""
    case = os.path.join(TMP, "dam_break_shelf.toml")
    with open(os.path.join(SRC, "cases", "dam_break_2d.toml")) as f:
        text = f.read()
    with open(case, "w") as f:
        f.write(text + SHELF)
    for walls in ("dbc", "mdbc"):
        extra = [case, "-p", "grid", "--set", "scheme.preset=modern", "--set", f'scheme.walls="{walls}"']
        ref = run_case(0, os.path.join(TMP, f"dw_s_{walls}"), extra + ["--max-steps", "2000"])
        for ranks in (2, 3):
            out = run_case(ranks, os.path.join(TMP, f"dw_p{ranks}_{walls}"), extra + ["--max-steps", "2000"])
            same, rms = agreement(ref, out, DX2D)
            info = json.load(open(os.path.join(out, "run.json")))["parallel"]
            moved = migrated(out)
            print(f"  {walls} walls on {ranks} ranks: bit-identical {same}, rms/dx {rms:.3g}, {moved:.0f} migrations, "
                  f"{info['rebalances']} rebalances, {info['decomposition']}")
            assert moved > 10 and info["rebalances"] > 0, "no particle changed process or no cut moved: proves nothing"
            assert ("halo 3 x 3 cells" in info["decomposition"]) == (walls == "mdbc"), info["decomposition"]
            assert same, f"{walls} walls on {ranks} ranks differ from one process: rms/dx {rms:.3g}"
            check_gauges_agree(ref, out)
    ref = os.path.join(TMP, "dw_s_dbc")
    extra = [case, "-p", "grid", "--set", "scheme.preset=modern", "--set", 'scheme.walls="dbc"']
    part = run_case(2, os.path.join(TMP, "dw_resume"), extra + ["--max-steps", "1000"])
    r = mpirun(3, ["run", "--resume", part, "--quiet", "--threads", "1", "--max-steps", "1000"])
    assert r.returncode == 130, r.stderr[-2000:]
    same, rms = agreement(ref, part, DX2D)
    assert same, f"dbc walls, 2 -> 3 ranks resumed: rms/dx {rms:.3g}"
    # The measures with dynamic walls: a wall part's force is its pairs with the fluid, whose
    # pressure is the walls' own now (their owners'): every file bit-identical on 3 ranks.
    case = os.path.join(TMP, "dam_break_measures_mdbc.toml")
    with open(os.path.join(SRC, "cases", "dam_break_2d.toml")) as f:
        text = f.read()
    with open(case, "w") as f:
        f.write(text + MEASURES)
    extra = [case, "-p", "grid", "--set", "scheme.preset=modern", "--set", 'scheme.walls="mdbc"', "--max-steps", "2500"]
    one = run_case(0, os.path.join(TMP, "dw_meas_1"), extra)
    three = run_case(3, os.path.join(TMP, "dw_meas_3"), extra)
    names = sorted(os.listdir(os.path.join(one, "measure")))
    assert "far_wall.csv" in names and "floor.csv" in names, names
    for n in names:
        assert filecmp.cmp(os.path.join(one, "measure", n), os.path.join(three, "measure", n), shallow=False), n
    if EMU and os.path.exists(EMU):
        # The CUDA backend's own gather and scatter of the walls' state (the emulated device): 2
        # ranks against one process of it (the exchange's layers are the same code as the CPU's).
        for walls in ("dbc", "mdbc"):
            cuda = [os.path.join(TMP, "dam_break_shelf.toml"), "-b", "cuda", "-p", "grid", "--set",
                    "scheme.preset=modern", "--set", f'scheme.walls="{walls}"', "--max-steps", "150"]
            one = run_case(0, os.path.join(TMP, f"dw_cuda1_{walls}"), cuda, EMU)
            two = run_case(2, os.path.join(TMP, f"dw_cuda2_{walls}"), cuda, EMU)
            same, rms = agreement(one, two, DX2D)
            print(f"  {walls} walls on 2 ranks of the emulated device: bit-identical {same}, rms/dx {rms:.3g}")
            assert same, f"{walls} walls on 2 ranks of the emulated device: rms/dx {rms:.3g}"


MEASURES = """
[[measure.point]]
name = "line"
from = [0.0, 0.01]
to = [0.2286, 0.01]
n = 40
every_steps = 1
[[measure.point]]
name = "sensor"
at = [[0.2286, 0.0085]]
face = "disc"
face_size = 0.005
face_normal = [-1.0, 0.0]
every_steps = 3
[[measure.elevation]]
name = "level"
at = [[0.02], [0.06], [0.1], [0.14], [0.2]]
every = 0.002
[[measure.flow]]
name = "q"
centre = [0.08, 0.05]
normal = [1.0, 0.0]
size = [0.1]
every_steps = 1
[[measure.force]]
name = "far_wall"
min = [0.2286, -0.02]
max = [0.25, 0.3]
every_steps = 1
[[measure.force]]
name = "floor"
min = [-0.02, -0.02]
max = [0.25, 0.0]
every_steps = 2
"""


def test_measures_are_bit_identical_on_1_2_and_3_ranks():
    """[[measure.*]] in a decomposed run: a point is summed by the process owning its cell (its
    ghosts hold every neighbour), a gate's and a wall part's sums are integers: every file
    bit-identical on 1, 2 and 3 ranks, through the surge's crossing of the cuts and its impact on
    the far wall, and on 2 ranks of the emulated device."""
    case = os.path.join(TMP, "dam_break_measures.toml")
    with open(os.path.join(SRC, "cases", "dam_break_2d.toml")) as f:
        text = f.read()
    with open(case, "w") as f:
        f.write(text + MEASURES)
    steps = ["--max-steps", "3000", "-p", "grid"]
    ref = run_case(0, os.path.join(TMP, "meas_1"), [case] + steps)
    names = sorted(os.listdir(os.path.join(ref, "measure")))
    assert names == ["column.csv", "far_wall.csv", "floor.csv", "level.csv", "line.csv", "q.csv", "sensor.csv"], names
    q = list(csv.reader(open(os.path.join(ref, "measure", "q.csv"))))
    assert len(q) == 3001 and max(float(r[2]) for r in q[1:]) > 0, "the surge should pass the gate"
    for ranks in (2, 3):
        out = run_case(ranks, os.path.join(TMP, f"meas_{ranks}"), [case] + steps)
        for n in names:
            assert filecmp.cmp(os.path.join(ref, "measure", n), os.path.join(out, "measure", n), shallow=False), (ranks, n)
        print(f"  measures on {ranks} ranks: bit-identical to one process")
    if EMU and os.path.exists(EMU):
        cuda = [case, "-b", "cuda", "--max-steps", "400"]
        one = run_case(0, os.path.join(TMP, "meas_cuda1"), cuda, EMU)
        two = run_case(2, os.path.join(TMP, "meas_cuda2"), cuda, EMU)
        for n in names:
            assert filecmp.cmp(os.path.join(one, "measure", n), os.path.join(two, "measure", n), shallow=False), n
        print("  measures on 2 ranks of the emulated device: bit-identical to one")

if __name__ == "__main__":
    names = [n for n in sorted(globals()) if n.startswith("test_")]
    if len(sys.argv) > 1:
        names = [n for n in names if any(a in n for a in sys.argv[1:])]
    passed = failed = 0
    for name in names:
        t0 = time.time()
        try:
            globals()[name]()
            passed += 1
            print(f"ok   {name} ({time.time() - t0:.1f} s)", flush=True)
        except Exception:
            failed += 1
            print(f"FAIL {name} ({time.time() - t0:.1f} s)", flush=True)
            traceback.print_exc()
    print(f"{passed} passed, {failed} failed")
    sys.exit(1 if failed else 0)
