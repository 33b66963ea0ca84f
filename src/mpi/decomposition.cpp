#include "mpi/decomposition.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace gridsph {

namespace {

// Planes splitting cells 0 .. n-1 into `parts` slabs of about equal weight, each >= min_width.
std::vector<int> balanced_planes(const std::vector<double>& w, int n, int parts, int min_width) {
  std::vector<int> cuts(size_t(parts) + 1, 0);
  cuts[size_t(parts)] = n;
  if (parts == 1) return cuts;
  std::vector<double> cum(size_t(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) cum[size_t(i) + 1] = cum[size_t(i)] + (size_t(i) < w.size() ? std::max(0.0, w[size_t(i)]) : 0.0);
  const double total = cum[size_t(n)];
  for (int k = 1; k < parts; ++k) {
    int c = total > 0 ? int(std::lower_bound(cum.begin(), cum.end(), total * k / parts) - cum.begin())
                      : int(std::llround(double(n) * k / parts));
    // room for the slabs before and after this plane
    c = std::max(c, cuts[size_t(k) - 1] + min_width);
    c = std::min(c, n - (parts - k) * min_width);
    cuts[size_t(k)] = c;
  }
  return cuts;
}

}  // namespace

std::array<int, 3> Decomposition::coords(int rank) const {
  return {rank % dims[0], (rank / dims[0]) % dims[1], rank / (dims[0] * dims[1])};
}

int Decomposition::rank_at(const std::array<int, 3>& c) const {
  for (int a = 0; a < 3; ++a)
    if (c[a] < 0 || c[a] >= dims[a]) return -1;
  return (c[2] * dims[1] + c[1]) * dims[0] + c[0];
}

void Decomposition::owned(int rank, int lo[3], int hi[3]) const {
  const auto c = coords(rank);
  for (int a = 0; a < 3; ++a) {
    lo[a] = a < dim ? cuts[a][size_t(c[a])] : 0;
    hi[a] = a < dim ? cuts[a][size_t(c[a]) + 1] - 1 : 0;
  }
}

void Decomposition::held(int rank, int lo[3], int hi[3]) const {
  owned(rank, lo, hi);
  for (int a = 0; a < dim; ++a) {
    lo[a] = period[a] ? lo[a] - halo[a] : std::max(0, lo[a] - halo[a]);
    hi[a] = period[a] ? hi[a] + halo[a] : std::min(ncell[a] - 1, hi[a] + halo[a]);
  }
}

int Decomposition::neighbour(int rank, int axis, int dir) const {
  auto c = coords(rank);
  c[size_t(axis)] += dir;
  if (period[axis]) c[size_t(axis)] = (c[size_t(axis)] + dims[axis]) % dims[axis];
  return rank_at(c);
}

int Decomposition::owner(const int cell[3]) const {
  std::array<int, 3> c{0, 0, 0};
  for (int a = 0; a < dim; ++a) {
    const auto& p = cuts[a];
    c[size_t(a)] = int(std::upper_bound(p.begin(), p.end(), cell[a]) - p.begin()) - 1;
  }
  return rank_at(c);
}

std::string Decomposition::describe() const {
  std::string s = fmt::format("{} block{}", ranks, ranks == 1 ? "" : "s");
  if (dim > 0) {
    s += fmt::format(" ({}", dims[0]);
    for (int a = 1; a < dim; ++a) s += fmt::format(" x {}", dims[a]);
    s += ")";
  }
  for (int a = 0; a < dim; ++a) {
    if (dims[a] == 1) continue;
    s += fmt::format(", {} cut at cells", "xyz"[a]);
    for (size_t k = 1; k + 1 < cuts[a].size(); ++k) s += fmt::format(" {}", cuts[a][k]);
  }
  bool wide = false;
  for (int a = 0; a < dim; ++a) wide = wide || halo[a] > 1;
  if (wide) {  // a scheme that reads beyond one cell (mdbc)
    s += fmt::format(", halo {}", halo[0]);
    for (int a = 1; a < dim; ++a) s += fmt::format(" x {}", halo[a]);
    s += " cells";
  }
  return s;
}

Decomposition decompose(int dim, const int ncell[3], const std::vector<double> slabs[3], int ranks,
                        const int* halo) {
  if (ranks < 1) throw std::invalid_argument("the number of processes must be at least 1");
  Decomposition best;
  for (int a = 0; a < 3; ++a) best.halo[a] = halo && a < dim ? std::max(1, halo[a]) : 1;
  double best_cost = std::numeric_limits<double>::infinity();
  int best_long = -1;
  int longest = 0;
  for (int a = 1; a < dim; ++a)
    if (ncell[a] > ncell[longest]) longest = a;
  // every dims[0] * dims[1] * dims[2] = ranks with dims[a] = 1 beyond dim
  for (int d0 = 1; d0 <= ranks; ++d0) {
    if (ranks % d0) continue;
    for (int d1 = 1; d1 <= ranks / d0; ++d1) {
      if ((ranks / d0) % d1) continue;
      const int d2 = ranks / d0 / d1;
      const int d[3] = {d0, d1, d2};
      bool ok = true;
      for (int a = 0; a < 3; ++a) {
        if (a >= dim && d[a] != 1) ok = false;
        if (a < dim && d[a] * best.min_width(a) > ncell[a] && d[a] > 1) ok = false;
      }
      if (!ok) continue;
      double cost = 0;  // cut area in cells
      for (int a = 0; a < dim; ++a) {
        double area = 1;
        for (int b = 0; b < dim; ++b)
          if (b != a) area *= ncell[b];
        cost += (d[a] - 1) * area;
      }
      const int along_longest = d[longest];
      if (cost < best_cost || (cost == best_cost && along_longest > best_long)) {
        best_cost = cost;
        best_long = along_longest;
        for (int a = 0; a < 3; ++a) best.dims[a] = d[a];
      }
    }
  }
  if (!std::isfinite(best_cost)) {
    std::string widths = fmt::format("{}", best.min_width(0));
    bool same = true;
    for (int a = 1; a < dim; ++a) same = same && best.min_width(a) == best.min_width(0);
    for (int a = 1; a < dim && !same; ++a) widths += fmt::format(" x {}", best.min_width(a));
    throw std::invalid_argument(fmt::format("{} processes cannot split this grid of {} x {} x {} search cells into "
                                            "blocks at least {} cells wide",
                                            ranks, ncell[0], dim > 1 ? ncell[1] : 1, dim > 2 ? ncell[2] : 1, widths));
  }
  best.dim = dim;
  best.ranks = ranks;
  for (int a = 0; a < 3; ++a) best.ncell[a] = a < dim ? ncell[a] : 1;
  for (int a = 0; a < 3; ++a) best.cuts[a] = balanced_planes(slabs[a], best.ncell[a], best.dims[a], best.min_width(a));
  return best;
}

Decomposition rebalance(const Decomposition& now, const std::vector<double> slabs[3], int max_step) {
  Decomposition next = now;
  for (int a = 0; a < now.dim; ++a) {
    if (now.dims[a] == 1) continue;
    const int w = now.min_width(a);
    const auto target = balanced_planes(slabs[a], now.ncell[a], now.dims[a], w);
    for (size_t k = 1; k + 1 < target.size(); ++k) {
      const int from = now.cuts[a][k];
      next.cuts[a][k] = from + std::clamp(target[k] - from, -max_step, max_step);
    }
    // keep every slab at least min_width wide after the bounded moves
    for (size_t k = 1; k + 1 < target.size(); ++k)
      next.cuts[a][k] = std::clamp(next.cuts[a][k], next.cuts[a][k - 1] + w, now.ncell[a] - int(target.size() - 1 - k) * w);
  }
  return next;
}

double imbalance(const std::vector<double>& work) {
  if (work.empty()) return 1;
  const double mean = std::accumulate(work.begin(), work.end(), 0.0) / double(work.size());
  const double mx = *std::max_element(work.begin(), work.end());
  return mean > 0 ? mx / mean : 1;
}

}  // namespace gridsph
