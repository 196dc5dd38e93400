// Variance-based sensitivity (Sobol' indices) from Saltelli's A/B/A_B design.
//
// A and B are two N x D matrices of unit-cube points (row k of each drawn
// independently); A_B^(i) is A with its column i taken from B. The model f is
// evaluated on every row of A, B and each A_B^(i): N (D + 2) evaluations.
// With V the variance of f over the 2N rows of A and B together:
//
//   first order (Saltelli et al. 2010, Table 2 (b)):
//     S_i  = mean_k[ f(B)_k (f(A_B^i)_k - f(A)_k) ] / V
//   total (Jansen 1999):
//     ST_i = mean_k[ (f(A)_k - f(A_B^i)_k)^2 ] / (2 V)
//
// Each comes with a bootstrap 95 % percentile interval: `bootstrap` resamples
// of the N rows k with replacement (a row carries its A, B and A_B values
// together), the indices recomputed on each (V too), the interval their 2.5 %
// and 97.5 % quantiles. The resamples are drawn from a counter-based stream of
// `seed`, so the intervals are a pure function of the inputs.
#pragma once

#include <cstdint>
#include <vector>

#include "core/montecarlo/statistics.hpp"

namespace ftclab {

// The design's blocks, in the order a base row's evaluations are listed:
// block 0 is A, block 1 is B, block 2 + m is A_B^(m) for the m-th varied column.
inline constexpr int kSobolBlockA = 0, kSobolBlockB = 1;
inline int sobol_blocks(int varied) { return varied + 2; }

// Row `block` of base row k: u[0..dims) from a[0..dims) (row k of A) and
// b[0..dims) (row k of B); A_B^(m) takes column `columns[m]` from b.
void saltelli_point(const double* a, const double* b, int dims, int block, const std::vector<int>& columns,
                    double* u);

struct SobolIndex {
  double first = 0, total = 0;
  Interval first_ci95{}, total_ci95{};
};

struct SobolIndices {
  long long rows = 0;     // base rows N used
  double variance = 0;    // V over A and B (divided by 2N - 1)
  double sum_first = 0;   // sum of the first-order indices (1 - sum: the share of interactions)
  Interval sum_first_ci95{};
  std::vector<SobolIndex> index;  // one per varied column
};

// The indices from the model values on the design: fa[k] = f(A_k), fb[k] =
// f(B_k), fab[m][k] = f(A_B^(m)_k), each of N values (N >= 2, all finite).
// bootstrap >= 0 resamples (0: NaN intervals). V = 0 (a constant output)
// gives NaN indices. Throws std::invalid_argument on inconsistent sizes.
SobolIndices sobol_indices(const std::vector<double>& fa, const std::vector<double>& fb,
                           const std::vector<std::vector<double>>& fab, int bootstrap, std::uint64_t seed);

}  // namespace ftclab
