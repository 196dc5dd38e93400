#include "core/montecarlo/sobol.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "core/util/random.hpp"

namespace ftclab {
namespace {

constexpr std::uint64_t kBootstrapStream = 0x50b01b00;  // the resamples' stream of the seed

struct PointEstimate {
  double variance = 0;
  std::vector<double> first, total;
};

// The estimators over the rows weighted by `count` (1 each for the sample
// itself, the multinomial counts of a bootstrap resample).
PointEstimate estimate(const std::vector<double>& fa, const std::vector<double>& fb,
                       const std::vector<std::vector<double>>& fab, const std::vector<double>& count) {
  const std::size_t n = fa.size();
  double rows = 0, sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    rows += count[k];
    sum += count[k] * (fa[k] + fb[k]);
  }
  // Centred on the mean over A and B: Saltelli's first-order estimator is not
  // shift-invariant, and a metric far from zero (a torque of 100 N m varying
  // by 1) would otherwise carry that offset's noise, mean * mean(f(A_B) - f(A)).
  const double mean = sum / (2 * rows);
  double squares = 0;
  for (std::size_t k = 0; k < n; ++k)
    squares += count[k] * ((fa[k] - mean) * (fa[k] - mean) + (fb[k] - mean) * (fb[k] - mean));
  PointEstimate e;
  e.variance = squares / (2 * rows - 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const std::vector<double>& fe : fab) {
    double first = 0, total = 0;
    for (std::size_t k = 0; k < n; ++k) {
      const double d = fe[k] - fa[k];
      first += count[k] * (fb[k] - mean) * d;
      total += count[k] * d * d;
    }
    const bool defined = e.variance > 0;
    e.first.push_back(defined ? first / rows / e.variance : nan);
    e.total.push_back(defined ? total / rows / (2 * e.variance) : nan);
  }
  return e;
}

// A resample whose A and B values are all equal has no variance: left out.
Interval percentile_interval(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  std::sort(values.begin(), values.end());
  return {quantile_sorted(values, 0.025), quantile_sorted(values, 0.975)};
}

}  // namespace

void saltelli_point(const double* a, const double* b, int dims, int block, const std::vector<int>& columns,
                    double* u) {
  if (block < 0 || block >= sobol_blocks(static_cast<int>(columns.size())))
    throw std::invalid_argument("saltelli_point: block out of range");
  std::copy(block == kSobolBlockB ? b : a, (block == kSobolBlockB ? b : a) + dims, u);
  if (block >= 2) {
    const int column = columns[static_cast<std::size_t>(block - 2)];
    u[column] = b[column];
  }
}

SobolIndices sobol_indices(const std::vector<double>& fa, const std::vector<double>& fb,
                           const std::vector<std::vector<double>>& fab, int bootstrap, std::uint64_t seed) {
  const std::size_t n = fa.size();
  if (n < 2 || fb.size() != n || bootstrap < 0)
    throw std::invalid_argument("sobol_indices: needs N >= 2 values of f(A) and f(B) each, and bootstrap >= 0");
  for (const std::vector<double>& fe : fab)
    if (fe.size() != n) throw std::invalid_argument("sobol_indices: every f(A_B) needs N values");

  const std::size_t dims = fab.size();
  const PointEstimate point = estimate(fa, fb, fab, std::vector<double>(n, 1.0));
  SobolIndices out;
  out.rows = static_cast<long long>(n);
  out.variance = point.variance;
  out.index.resize(dims);
  for (std::size_t m = 0; m < dims; ++m) {
    out.index[m].first = point.first[m];
    out.index[m].total = point.total[m];
    out.sum_first += point.first[m];
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (bootstrap == 0 || !(point.variance > 0)) {
    for (SobolIndex& s : out.index) s.first_ci95 = s.total_ci95 = {nan, nan};
    out.sum_first_ci95 = {nan, nan};
    return out;
  }
  std::vector<std::vector<double>> first(dims), total(dims);
  std::vector<double> sum_first;
  std::vector<double> count(n);
  for (int r = 0; r < bootstrap; ++r) {
    std::fill(count.begin(), count.end(), 0.0);
    for (std::size_t j = 0; j < n; ++j) {
      const double u = random_uniform(seed, kBootstrapStream, static_cast<std::uint64_t>(r) * n + j);
      count[std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)))] += 1;
    }
    const PointEstimate e = estimate(fa, fb, fab, count);
    double s = 0;
    for (std::size_t m = 0; m < dims; ++m) {
      first[m].push_back(e.first[m]);
      total[m].push_back(e.total[m]);
      s += e.first[m];
    }
    sum_first.push_back(s);
  }
  for (std::size_t m = 0; m < dims; ++m) {
    out.index[m].first_ci95 = percentile_interval(first[m]);
    out.index[m].total_ci95 = percentile_interval(total[m]);
  }
  out.sum_first_ci95 = percentile_interval(sum_first);
  return out;
}

}  // namespace ftclab
