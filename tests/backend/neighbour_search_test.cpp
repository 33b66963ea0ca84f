// The cell-list candidate ranges find exactly the pairs that brute force finds, for every policy,
// in 2D and 3D, for random sets, sets with particles exactly on cell faces, and sets far from
// the origin.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <vector>

#include "core/neighbour_rows.hpp"
#include "core/precision.hpp"
#include "cpu/cell_sort.hpp"

using namespace gridsph;

namespace {

template <class P, int D>
void check_against_brute_force(double offset, bool on_faces, unsigned seed) {
  using Coord = typename P::Coord;
  using Real = typename P::Real;
  const double h = 0.01, cs = 2 * h * (1 + kCellMargin);
  GridFrame<D> g;
  for (int d = 0; d < D; ++d) {
    g.origin[d] = offset;
    g.n[d] = 7;
  }
  g.cell_size = cs;
  g.inv_cell_size = 1 / cs;
  const int n = D == 2 ? 600 : 1500;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 7 * cs * (1 - 1e-9));
  std::uniform_int_distribution<int> face(0, 7);
  std::vector<Coord> x[D];
  std::vector<int32_t> cell[D];
  for (int d = 0; d < D; ++d) {
    x[d].resize(n);
    cell[d].resize(n);
  }
  Coord* xs[D];
  int32_t* cl[D];
  for (int d = 0; d < D; ++d) {
    xs[d] = x[d].data();
    cl[d] = cell[d].data();
  }
  for (int i = 0; i < n; ++i) {
    Vec<D, double> p;
    for (int d = 0; d < D; ++d)
      p[d] = offset + (on_faces && (i % 2 == 0) ? std::min(face(rng), 6) * cs : u(rng));
    P::template store<D>(xs, cl, i, P::template from_double<D>(p, g));
  }
  const Real support2 = Real(4 * h * h);
  auto is_pair = [&](int i, int j) {
    const auto r = P::pair_vector(P::template load<D>(xs, cl, i), P::template load<D>(xs, cl, j), g);
    return dot(r, r) < support2;
  };
  std::set<std::pair<int, int>> brute, fast;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (is_pair(i, j)) brute.insert({i, j});

  std::vector<int32_t> lin(n), start, perm;
  for (int i = 0; i < n; ++i) {
    const auto c = P::cell_of(P::template load<D>(xs, cl, i), g);
    ASSERT_TRUE(g.inside(c));
    lin[i] = g.linear(c);
  }
  CellSorter sorter;
  sorter.sort(lin.data(), n, int(g.cell_count()), 2, start, perm);
  for (int k = 0; k < n; ++k) {
    const int i = perm[k];
    const auto rows = candidate_rows<D>(g, g.unlinear(lin[i]), start.data());
    for (int r = 0; r < rows.count; ++r)
      for (int m = rows.begin[r]; m < rows.end[r]; ++m)
        if (is_pair(i, perm[m])) fast.insert({i, perm[m]});
  }
  EXPECT_EQ(brute.size(), fast.size()) << P::name << " D=" << D << " offset=" << offset;
  EXPECT_TRUE(brute == fast);
  EXPECT_GT(brute.size(), size_t(n));  // not a vacuous comparison
}

}  // namespace

TEST(NeighbourSearch, MatchesBruteForceRandom) {
  check_against_brute_force<DoublePolicy, 2>(0.0, false, 1);
  check_against_brute_force<SinglePolicy, 2>(0.0, false, 2);
  check_against_brute_force<GridPolicy, 2>(0.0, false, 3);
  check_against_brute_force<GridFloatPolicy, 2>(0.0, false, 4);
  check_against_brute_force<DoublePolicy, 3>(0.0, false, 5);
  check_against_brute_force<SinglePolicy, 3>(0.0, false, 6);
  check_against_brute_force<GridPolicy, 3>(0.0, false, 7);
}

TEST(NeighbourSearch, MatchesBruteForceOnCellFaces) {
  check_against_brute_force<DoublePolicy, 2>(0.0, true, 11);
  check_against_brute_force<SinglePolicy, 2>(0.0, true, 12);
  check_against_brute_force<GridPolicy, 2>(0.0, true, 13);
  check_against_brute_force<GridPolicy, 3>(0.0, true, 14);
}

TEST(NeighbourSearch, MatchesBruteForceFarFromOrigin) {
  check_against_brute_force<DoublePolicy, 2>(1e4, false, 21);
  check_against_brute_force<SinglePolicy, 2>(1e4, false, 22);
  check_against_brute_force<GridPolicy, 2>(1e4, true, 23);
  check_against_brute_force<GridFloatPolicy, 3>(1e4, false, 24);
  check_against_brute_force<SinglePolicy, 3>(1e4, true, 25);
}

TEST(NeighbourSearch, SortIsIndependentOfThreadCount) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(0, 99);
  std::vector<int32_t> keys(50000);
  for (auto& k : keys) k = u(rng);
  CellSorter s;
  std::vector<int32_t> st1, p1, st2, p2;
  s.sort(keys.data(), int(keys.size()), 100, 1, st1, p1);
  s.sort(keys.data(), int(keys.size()), 100, 2, st2, p2);
  EXPECT_EQ(p1, p2);
  EXPECT_EQ(st1, st2);
  for (size_t k = 1; k < p1.size(); ++k) {
    ASSERT_LE(keys[p1[k - 1]], keys[p1[k]]);
    if (keys[p1[k - 1]] == keys[p1[k]]) {
      ASSERT_LT(p1[k - 1], p1[k]);  // stable
    }
  }
}

// One sorter reused as a run reuses it: tables of different sizes, keys in a narrow band of them
// (water at the bottom of a tall tank), no particles, one key, a call that fails on an
// out-of-range key. The sorter keeps its histograms zero between calls and visits only the keys
// in use, so a histogram left dirty by an earlier call, or a cell outside the band left
// unwritten in start, would show here. Checked against std::stable_sort.
TEST(NeighbourSearch, ReusedSorterMatchesStableSortOnNarrowKeyBands) {
  std::mt19937 rng(11);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  CellSorter s;
  std::vector<int32_t> st, p;  // reused, as the solver reuses its tables
  const int sizes[] = {1, 37, 4000};
  for (int round = 0; round < 90; ++round) {
    const int ncells = sizes[pick(0, 2)];  // repeats: the histograms are then kept, not reallocated
    const int n = round % 10 == 0 ? 0 : pick(1, 20000);
    const int band_lo = pick(0, ncells - 1), band_hi = round % 10 == 1 ? band_lo : pick(band_lo, ncells - 1);
    std::vector<int32_t> keys(static_cast<size_t>(n));
    for (auto& k : keys) k = pick(band_lo, band_hi);
    const int threads = pick(1, 2);
    std::fill(st.begin(), st.end(), -7);  // stale entries must all be overwritten
    if (round % 7 == 3 && n > 0) {  // a key out of range: reported, and the next round is clean
      const int at = pick(0, n - 1);
      keys[size_t(at)] = ncells;
      EXPECT_EQ(s.sort_keyed([&](int i) { return keys[size_t(i)]; }, nullptr, n, ncells, threads, st, p), at);
      continue;
    }
    EXPECT_EQ(s.sort_keyed([&](int i) { return keys[size_t(i)]; }, nullptr, n, ncells, threads, st, p), -1);
    std::vector<int32_t> ref(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) ref[size_t(i)] = i;
    std::stable_sort(ref.begin(), ref.end(), [&](int32_t a, int32_t b) { return keys[size_t(a)] < keys[size_t(b)]; });
    std::vector<int32_t> ref_start(size_t(ncells) + 1, 0);
    for (int32_t k : keys) ++ref_start[size_t(k) + 1];
    for (int c = 0; c < ncells; ++c) ref_start[size_t(c) + 1] += ref_start[size_t(c)];
    ASSERT_EQ(p, ref) << "round " << round << ": " << n << " keys in [" << band_lo << ", " << band_hi << "] of "
                      << ncells << " cells, " << threads << " threads";
    ASSERT_EQ(st, ref_start) << "round " << round;
  }
}

// order_bins_by over a range of bins whose ends are empty (it skips them) orders every bin by key.
TEST(NeighbourSearch, OrderBinsByOrdersEveryBinOfARangeWithEmptyEnds) {
  std::mt19937 rng(12);
  const int ncells = 300, n = 2000;
  std::vector<int32_t> keys(n);
  for (auto& k : keys) k = std::uniform_int_distribution<int>(100, 180)(rng);  // bins 0-99, 181-299 empty
  std::vector<uint32_t> id(n);
  for (int i = 0; i < n; ++i) id[size_t(i)] = uint32_t((i * 7919) % n);  // distinct, not in index order
  CellSorter s;
  std::vector<int32_t> st, p;
  s.sort(keys.data(), n, ncells, 2, st, p);
  for (auto [b, e] : std::vector<std::pair<int, int>>{{0, 150}, {150, 300}, {0, 50}, {250, 300}, {120, 120}})
    CellSorter::order_bins_by(id.data(), st, p, b, e);
  for (int c = 0; c < ncells; ++c)
    for (int32_t k = st[size_t(c)] + 1; k < st[size_t(c) + 1]; ++k)
      ASSERT_LT(id[size_t(p[size_t(k - 1)])], id[size_t(p[size_t(k)])]) << "bin " << c;
  for (int32_t k = 0; k < n; ++k) ASSERT_EQ(keys[size_t(p[size_t(k)])], std::upper_bound(st.begin(), st.end(), k) - st.begin() - 1);
}
