#pragma once
// Stable counting sort of particles by linear cell index, parallel and deterministic: each
// thread histograms a fixed contiguous chunk, offsets are scanned cell-major / chunk-minor, and
// each thread scatters its chunk in order. The resulting order is the unique stable order, so it
// is the same for any thread count.
#include <cstdint>
#include <vector>

namespace gridsph {

class CellSorter {
 public:
  // keys[i] in [0, ncells). Fills start (ncells + 1 entries) and perm (new position k holds old
  // particle perm[k]).
  void sort(const int32_t* keys, int n, int ncells, int threads, std::vector<int32_t>& start,
            std::vector<int32_t>& perm);

 private:
  std::vector<int32_t> hist_;  // chunks x ncells
};

// out[k] = in[perm[k]] for every k, then swap in and out.
template <class T>
void apply_permutation(std::vector<T>& data, std::vector<T>& scratch, const std::vector<int32_t>& perm,
                       int threads) {
  const int n = int(perm.size());
  scratch.resize(data.size());
#pragma omp parallel for schedule(static) num_threads(threads)
  for (int k = 0; k < n; ++k) scratch[k] = data[perm[k]];
  data.swap(scratch);
}

}  // namespace gridsph
