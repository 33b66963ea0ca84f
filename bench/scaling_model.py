#!/usr/bin/python3
"""The strong- and weak-scaling model of docs/scaling.md, printed as markdown tables.

Per step and rank:  t = t_compute + t_exchange
  t_compute  = n / R_gpu * (1 + f_ghost * g)          n particles owned, g = ghosts / n
  t_exchange = B / bw_net + B * 2 / bw_pcie (staging through pinned host memory, if staged)
               + M * (latency + t_sync) + 2 log2(P) * latency   (the time step's MPI_Allreduce)
Blocks are cubes of n particles (side L = n^(1/3) spacings) in a px x py x pz grid of P ranks,
as cubic as possible; a rank with a neighbours on an axis receives a layer of w spacings per
neighbour: ghosts = n * prod_axes(1 + a * w / L) - n (faces, edges and corners, as the staged
exchange forwards them). B = ghosts * bytes per ghost (measured: 68 B in double, 60 in grid,
migration and the density/velocity refresh included). M = 3 stages (migration, ghosts, refresh)
x 2 directions per split axis, one after the other.
Every figure below is a parameter; see the doc for where each comes from.
"""
import math

W = 2.83            # ghost layer: one cell = 2h = 2.83 dx (h = 1.414 dx, the reference layouts)
BYTES_PER_GHOST = 68.0
F_GHOST = 0.1       # ghosts' share of the step's work per owned particle (sort and cell lists)
LATENCY = 1.5e-6    # InfiniBand HDR, one message
T_SYNC = 10e-6      # per message stage: pack kernel, stream sync, unpack kernel (assumed)
R_CPU = 1.78e5      # measured: particle-steps/s, one core, dsph3d double (median of 3)
GPUS = {"GPU = 100 x core (Crespo et al. 2011)": 100 * R_CPU,
        "GPU = 1000 x core (a current GPU, assumed)": 1000 * R_CPU}
LINKS = {"IB HDR + PCIe staging": dict(bw_net=25e9, bw_pcie=25e9),
         "IB HDR, GPU-aware MPI": dict(bw_net=25e9, bw_pcie=None),
         "NVLink 4 (one node)": dict(bw_net=450e9, bw_pcie=None)}


def grid_dims(p):
    """px, py, pz with px*py*pz = p, as close to a cube as possible."""
    best = (p, 1, 1)
    for a in range(1, p + 1):
        if p % a:
            continue
        for b in range(a, p // a + 1):
            if (p // a) % b:
                continue
            c = p // a // b
            if c < b:
                continue
            if max(a, b, c) - min(a, b, c) < max(best) - min(best):
                best = (a, b, c)
    return best


def step_time(n, p, r_gpu, link):
    dims = grid_dims(p)
    L = n ** (1.0 / 3.0)
    neigh = [min(2, d - 1) for d in dims]  # an interior rank: 2 neighbours on an axis of 3+ blocks
    ghosts = n * math.prod(1 + a * W / L for a in neigh) - n
    g = ghosts / n
    t_c = n / r_gpu * (1 + F_GHOST * g)
    b = ghosts * BYTES_PER_GHOST
    t_bw = b / link["bw_net"] + (2 * b / link["bw_pcie"] if link["bw_pcie"] else 0)
    split_axes = sum(1 for d in dims if d > 1)
    msgs = 3 * 2 * split_axes
    t_lat = msgs * (LATENCY + T_SYNC) + (2 * math.log2(p) * LATENCY if p > 1 else 0)
    t_x = t_bw + t_lat if p > 1 else 0.0
    return t_c, t_x, ghosts, b


RANKS = [1, 2, 4, 8, 64, 512, 1000]


def weak_table(n, r_gpu, link):
    t1 = step_time(n, 1, r_gpu, link)[0]
    rows = []
    for p in RANKS:
        t_c, t_x, ghosts, b = step_time(n, p, r_gpu, link)
        rows.append((p, ghosts, b, t_c, t_x, t_x / (t_c + t_x), t1 / (t_c + t_x)))
    return rows


def strong_table(n_total, r_gpu, link):
    t1 = step_time(n_total, 1, r_gpu, link)[0]
    rows = []
    for p in RANKS:
        t_c, t_x, ghosts, b = step_time(n_total / p, p, r_gpu, link)
        rows.append((p, n_total / p, t_c, t_x, t_x / (t_c + t_x), t1 / (p * (t_c + t_x))))
    return rows


def main():
    for gname, r in GPUS.items():
        for lname, link in LINKS.items():
            print("\n#### Weak scaling, 1e6 particles per rank: %s, %s\n" % (gname, lname))
            print("| ranks | ghosts/rank | MB sent/step | compute ms | exchange ms | exchange share | efficiency |")
            print("|---:|---:|---:|---:|---:|---:|---:|")
            for p, gh, b, tc, tx, sh, e in weak_table(1e6, r, link):
                print("| %d | %.0f | %.2f | %.2f | %.3f | %.1f %% | %.1f %% |" % (p, gh, b / 1e6, tc * 1e3, tx * 1e3,
                                                                            100 * sh, 100 * e))
    for gname, r in GPUS.items():
        for lname in ("IB HDR + PCIe staging", "IB HDR, GPU-aware MPI"):
            print("\n#### Strong scaling, 1e8 particles: %s, %s\n" % (gname, lname))
            print("| ranks | particles/rank | compute ms | exchange ms | exchange share | efficiency |")
            print("|---:|---:|---:|---:|---:|---:|")
            for p, n, tc, tx, sh, e in strong_table(1e8, r, LINKS[lname]):
                print("| %d | %.3g | %.3f | %.3f | %.1f %% | %.1f %% |" % (p, n, tc * 1e3, tx * 1e3, 100 * sh, 100 * e))
    print("\n#### Strong scaling on 4 ranks (the DualSPHysics multi-GPU anchor: 87-95 %)\n")
    print("| particles | GPU | link | efficiency at 4 ranks |")
    print("|---:|---|---|---:|")
    for n in (1e6, 4e6, 1.6e7):
        for gname, r in GPUS.items():
            lname = "IB HDR + PCIe staging"
            e = strong_table(n, r, LINKS[lname])[2][-1]
            print("| %.3g | %s | %s | %.1f %% |" % (n, gname, lname, 100 * e))


if __name__ == "__main__":
    main()
