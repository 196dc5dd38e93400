#include "core/montecarlo/reliability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include "core/montecarlo/dispersion.hpp"
#include "core/util/random.hpp"

#include <boost/math/distributions/students_t.hpp>

namespace ftclab {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint64_t kLevel0Tag = 0x5355425345540000ULL, kChainTag = 0x5355425345540001ULL,
                        kStage0Tag = 0x4345495300000000ULL, kStageTag = 0x4345495300000001ULL;
constexpr double kTargetAcceptance = 0.44;  // Papaioannou et al. 2015, sec. 4.2

std::uint64_t stream_of(std::uint64_t tag, std::uint64_t key, std::uint64_t a, std::uint64_t b = 0) {
  return mix64(mix64(mix64(tag ^ mix64(key)) ^ a) ^ b);
}

double standard_normal(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return normal_quantile(random_uniform(seed, stream, counter));
}

// Calls the limit state and maps NaN (no defined response) to +inf.
void evaluate(const LimitStateBatch& g, int level, const std::vector<double>& z, std::size_t n, std::vector<double>& y,
              long long& simulations) {
  y.assign(n, 0.0);
  if (n == 0) return;
  g(level, z.data(), n, y.data());
  for (double& v : y)
    if (std::isnan(v)) v = kInf;
  simulations += static_cast<long long>(n);
}

// Indices of y in descending order (ties by index: a pure function of y).
std::vector<std::size_t> descending(const std::vector<double>& y) {
  std::vector<std::size_t> order(y.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a] > y[b]; });
  return order;
}

// Au & Beck (2001) eq. 29: gamma = 2 sum_k (1 - k Nc / N) rho(k) from the
// indicator autocovariance along the chains. chains[c] lists the level's
// sample indices of chain c in order.
double chain_gamma(const std::vector<std::vector<std::size_t>>& chains, const std::vector<char>& above, double p,
                   long long n) {
  const double r0 = p * (1 - p);
  if (!(r0 > 0) || chains.empty()) return 0;
  std::size_t longest = 0;
  for (const auto& c : chains) longest = std::max(longest, c.size());
  const double mean_length = static_cast<double>(n) / static_cast<double>(chains.size());
  double gamma = 0;
  for (std::size_t k = 1; k < longest; ++k) {
    double sum = 0;
    long long pairs = 0;
    for (const auto& c : chains)
      for (std::size_t l = 0; l + k < c.size(); ++l) {
        sum += above[c[l]] && above[c[l + k]] ? 1.0 : 0.0;
        ++pairs;
      }
    if (pairs == 0) break;
    const double rk = sum / static_cast<double>(pairs) - p * p;
    gamma += 2 * std::max(0.0, 1 - static_cast<double>(k) / mean_length) * (rk / r0);
  }
  return std::max(0.0, gamma);
}

void finish(ReliabilityEstimate& e, double p, double cov) {
  e.failure_probability = p;
  e.cov = p > 0 ? cov : kInf;
  e.ci95 = lognormal_ci95(p, e.cov);
}

}  // namespace

const char* to_string(EstimatorTermination t) {
  switch (t) {
    case EstimatorTermination::converged: return "converged";
    case EstimatorTermination::max_levels: return "max_levels";
    case EstimatorTermination::stalled: return "stalled";
    case EstimatorTermination::target_cov: return "target_cov";
  }
  return "unknown";
}

// A probability's interval: the upper end at most 1 (the lognormal's can pass
// it when cov is large, e.g. with few ancestors left).
Interval lognormal_ci95(double p, double cov, double quantile) {
  if (!(p > 0) || !std::isfinite(cov)) return {0.0, 1.0};
  const double s = std::sqrt(std::log1p(cov * cov));
  return {p * std::exp(-quantile * s), std::min(1.0, p * std::exp(quantile * s))};
}

double student_t_975(long long dof) {
  return boost::math::quantile(boost::math::students_t(static_cast<double>(dof)), 0.975);
}

namespace {

// The chains of a level: p0 N of them (the seeds), each of at least one state.
long long seeds_per_level(const SubsetOptions& o) {
  return static_cast<long long>(std::floor(o.p0 * static_cast<double>(o.samples_per_level) + 1e-9));
}

// One subset simulation (repetition r of a run with a target cov), of at
// most `max_levels` levels, its levels numbered from `first_level` for the
// limit state. Repetition 0's streams are those of a run without a target.
ReliabilityEstimate subset_run(int dims, double threshold, const SubsetOptions& o, int max_levels, std::uint64_t seed,
                               std::uint64_t key, std::uint64_t repetition, int first_level,
                               const LimitStateBatch& limit_state) {
  const long long n = o.samples_per_level;
  const long long nc = seeds_per_level(o);
  const auto un = static_cast<std::size_t>(n), ud = static_cast<std::size_t>(dims);

  ReliabilityEstimate e;
  std::vector<double> z(un * ud), y;
  // Level 0 does not depend on the key: every controller gets the same points.
  const std::uint64_t level0 = repetition == 0 ? mix64(kLevel0Tag) : stream_of(kLevel0Tag, 0, repetition);
  for (std::size_t k = 0; k < un * ud; ++k) z[k] = standard_normal(seed, level0, k);
  evaluate(limit_state, first_level, z, un, y, e.simulations);

  std::vector<std::vector<std::size_t>> chains;  // the current level's chains (level 0: none)
  double acceptance = 1, p = 1, cov2 = 0, previous_b = -kInf;
  // The proposal's scale: 0.6 at level 1 (Papaioannou et al.), then where the previous level left it.
  double lambda = 0.6;
  // The genealogy: root[k] is the level-0 sample that sample k descends from;
  // influence[r] accumulates root r's influence on log p (the clustered cov of the interval).
  std::vector<std::size_t> root(un);
  std::iota(root.begin(), root.end(), 0);
  std::vector<double> influence(un, 0.0);
  std::vector<double> cand, ycand;
  for (int level = 0;; ++level) {
    const std::vector<std::size_t> order = descending(y);
    // b: the (1 - p0) quantile, the nc-th largest response. The next level is
    // {y >= b}; its probability is the share of the samples in it (p0 but for
    // ties, which repeated chain states make common).
    const double b = y[order[static_cast<std::size_t>(nc) - 1]];
    // No progress (a plateau of equal responses below the threshold): end here, counting the failures.
    const bool stalled = b <= previous_b && b <= threshold;
    const bool last = b > threshold || level + 1 >= max_levels || stalled;
    const double level_threshold = last ? threshold : b;
    std::vector<char> above(un);
    long long count = 0;
    for (std::size_t k = 0; k < un; ++k) count += (above[k] = (last ? y[k] > threshold : y[k] >= b) ? 1 : 0);
    SubsetLevel rec;
    rec.repetition = static_cast<int>(repetition);
    rec.threshold = level_threshold;
    rec.samples = n;
    rec.failures = count;
    rec.acceptance_rate = acceptance;
    rec.conditional_probability = static_cast<double>(count) / static_cast<double>(n);
    rec.gamma = level == 0 ? 0.0 : chain_gamma(chains, above, rec.conditional_probability, n);
    const double pj = rec.conditional_probability;
    const double d2 = pj > 0 ? (1 - pj) / (static_cast<double>(n) * pj) * (1 + rec.gamma) : kInf;
    rec.cov = std::sqrt(d2);
    p *= pj;
    cov2 += d2;
    e.levels.push_back(rec);
    if (pj > 0)
      for (std::size_t k = 0; k < un; ++k)
        influence[root[k]] += ((above[k] ? 1.0 : 0.0) - pj) / (pj * static_cast<double>(n));
    if (last) {
      double v = 0;
      for (double f : influence) v += f * f;
      e.cov_clustered = p > 0 ? std::sqrt(v * static_cast<double>(n) / static_cast<double>(n - 1)) : kInf;
      e.termination = stalled ? EstimatorTermination::stalled
                      : b > threshold ? EstimatorTermination::converged
                                       : EstimatorTermination::max_levels;
      finish(e, p, std::sqrt(cov2));
      // The interval: from the larger of the two covs (the genealogy's sees the
      // levels' correlation), with Student's t quantile for the level-0
      // ancestors that the last level descends from (its clusters).
      std::vector<char> alive(un, 0);
      for (std::size_t k = 0; k < un; ++k) alive[root[k]] = 1;
      e.ancestors = std::count(alive.begin(), alive.end(), 1);
      e.ci95 = lognormal_ci95(p, std::max(e.cov, e.cov_clustered), e.ancestors > 1 ? student_t_975(e.ancestors - 1) : kZ95);
      return e;
    }

    // Seeds: the points above b, in index order; chain c runs L_c states
    // (its seed first) so that the level has exactly n points.
    std::vector<std::size_t> seeds;
    for (std::size_t k = 0; k < un; ++k)
      if (above[k]) seeds.push_back(k);
    const std::size_t ns = seeds.size();
    std::vector<double> s(ud, 1.0);
    if (ns > 1)
      for (std::size_t d = 0; d < ud; ++d) {
        double m = 0, v = 0;
        for (std::size_t k : seeds) m += z[k * ud + d];
        m /= static_cast<double>(ns);
        for (std::size_t k : seeds) v += (z[k * ud + d] - m) * (z[k * ud + d] - m);
        s[d] = std::sqrt(v / static_cast<double>(ns - 1));
      }
    std::vector<std::size_t> length(ns, un / ns);
    for (std::size_t c = 0; c < un % ns; ++c) ++length[c];
    std::vector<double> nz(un * ud), ny(un);
    std::vector<std::size_t> nroot(un);
    chains.assign(ns, {});
    std::vector<std::size_t> at(ns);  // chain c's current state's row in nz
    std::size_t row = 0;
    // Rows: chain c's states are contiguous, so a row's chain and position are fixed before any step.
    std::vector<std::size_t> first(ns);
    for (std::size_t c = 0; c < ns; ++c) {
      first[c] = row;
      row += length[c];
      std::copy_n(&z[seeds[c] * ud], ud, &nz[first[c] * ud]);
      ny[first[c]] = y[seeds[c]];
      for (std::size_t l = 0; l < length[c]; ++l) nroot[first[c] + l] = root[seeds[c]];
      at[c] = first[c];
      chains[c].push_back(first[c]);
    }
    long long moves = 0, accepted = 0;
    const std::size_t longest = length[0];
    std::vector<double> sigma(ud);
    for (std::size_t t = 1; t < longest; ++t) {
      for (std::size_t d = 0; d < ud; ++d) sigma[d] = std::min(1.0, lambda * s[d]);
      std::vector<std::size_t> active;
      for (std::size_t c = 0; c < ns; ++c)
        if (length[c] > t) active.push_back(c);
      cand.assign(active.size() * ud, 0.0);
      for (std::size_t a = 0; a < active.size(); ++a) {
        const std::size_t c = active[a];
        const std::uint64_t stream = stream_of(kChainTag, key, repetition << 32 | static_cast<std::uint64_t>(level + 1), c);
        for (std::size_t d = 0; d < ud; ++d) {
          const double rho = std::sqrt(1 - sigma[d] * sigma[d]);
          cand[a * ud + d] = rho * nz[at[c] * ud + d] + sigma[d] * standard_normal(seed, stream, (t - 1) * ud + d);
        }
      }
      evaluate(limit_state, first_level + level + 1, cand, active.size(), ycand, e.simulations);
      long long step_accepted = 0;
      for (std::size_t a = 0; a < active.size(); ++a) {
        const std::size_t c = active[a];
        const std::size_t r = first[c] + t;
        if (ycand[a] >= b) {
          std::copy_n(&cand[a * ud], ud, &nz[r * ud]);
          ny[r] = ycand[a];
          ++step_accepted;
        } else {
          std::copy_n(&nz[at[c] * ud], ud, &nz[r * ud]);
          ny[r] = ny[at[c]];
        }
        at[c] = r;
        chains[c].push_back(r);
      }
      moves += static_cast<long long>(active.size());
      accepted += step_accepted;
      const double rate = static_cast<double>(step_accepted) / static_cast<double>(active.size());
      lambda *= std::exp((rate - kTargetAcceptance) / std::sqrt(static_cast<double>(t)));
    }
    previous_b = b;
    acceptance = moves > 0 ? static_cast<double>(accepted) / static_cast<double>(moves) : 1.0;
    z.swap(nz);
    root.swap(nroot);
    y.swap(ny);
  }
}

// The mean of independent repetitions' estimates: var(mean) = sum (p_r cov_r)^2 / R^2,
// for the Au & Beck cov and the genealogy's alike; the interval's t quantile
// counts every repetition's ancestors less one per repetition (the mean of each).
void pool(ReliabilityEstimate& into, const std::vector<ReliabilityEstimate>& runs) {
  if (runs.size() == 1) {  // the run itself, to the bit
    into.failure_probability = runs[0].failure_probability;
    into.cov = runs[0].cov;
    into.cov_clustered = runs[0].cov_clustered;
    into.ci95 = runs[0].ci95;
    into.ancestors = runs[0].ancestors;
    into.repetitions = 1;
    return;
  }
  const auto r = static_cast<double>(runs.size());
  double p = 0, v = 0, vg = 0;
  long long ancestors = 0;
  for (const ReliabilityEstimate& e : runs) {
    p += e.failure_probability / r;
    v += std::pow(e.failure_probability * e.cov / r, 2);
    vg += std::pow(e.failure_probability * e.cov_clustered / r, 2);
    ancestors += e.ancestors;
  }
  into.repetitions = static_cast<int>(runs.size());
  into.ancestors = ancestors;
  finish(into, p, p > 0 ? std::sqrt(v) / p : kInf);
  into.cov_clustered = p > 0 ? std::sqrt(vg) / p : kInf;
  const long long dof = ancestors - static_cast<long long>(runs.size());
  into.ci95 = lognormal_ci95(p, std::max(into.cov, into.cov_clustered), dof >= 1 ? student_t_975(dof) : kZ95);
}

}  // namespace

long long subset_worst_case(const SubsetOptions& o, int levels) {
  return o.samples_per_level + static_cast<long long>(std::max(0, levels - 1)) * (o.samples_per_level - seeds_per_level(o));
}

ReliabilityEstimate subset_simulation(int dims, double threshold, const SubsetOptions& o, std::uint64_t seed,
                                      std::uint64_t key, const LimitStateBatch& limit_state) {
  if (dims < 1) throw std::invalid_argument("subset simulation needs at least one dimension");
  if (!(o.p0 > 0 && o.p0 < 1)) throw std::invalid_argument("p0 must be in (0, 1)");
  if (o.max_levels < 1) throw std::invalid_argument("max_levels must be >= 1");
  if (o.target_cov < 0) throw std::invalid_argument("target_cov must be >= 0");
  const long long n = o.samples_per_level, nc = seeds_per_level(o);
  if (nc < 1 || nc >= n) throw std::invalid_argument("p0 x samples_per_level must be in [1, samples_per_level)");
  ReliabilityEstimate first = subset_run(dims, threshold, o, o.max_levels, seed, key, 0, 0, limit_state);
  first.repetitions = 1;
  if (!(o.target_cov > 0) || first.termination != EstimatorTermination::converged) return first;

  // Independent repetitions until the mean's cov is at most the target, each
  // only while the budget left holds as many levels as the longest so far.
  const long long budget = n * o.max_levels;
  std::vector<ReliabilityEstimate> runs{first};
  ReliabilityEstimate e;
  e.levels = first.levels;
  e.simulations = first.simulations;
  int longest = static_cast<int>(first.levels.size());
  for (;;) {
    pool(e, runs);
    if (e.cov <= o.target_cov) {
      e.termination = EstimatorTermination::target_cov;
      return e;
    }
    int levels = o.max_levels;
    while (levels > 0 && subset_worst_case(o, levels) > budget - e.simulations) --levels;
    if (levels < longest) {  // another repetition would likely be cut short: the budget is spent
      e.termination = EstimatorTermination::max_levels;
      return e;
    }
    ReliabilityEstimate next = subset_run(dims, threshold, o, levels, seed, key, runs.size(),
                                          static_cast<int>(e.levels.size()), limit_state);
    e.levels.insert(e.levels.end(), next.levels.begin(), next.levels.end());
    e.simulations += next.simulations;
    if (next.termination != EstimatorTermination::converged) {  // not an estimate of the failure probability: left out
      e.termination = next.termination;
      return e;
    }
    longest = std::max(longest, static_cast<int>(next.levels.size()));
    runs.push_back(std::move(next));
  }
}

ReliabilityEstimate importance_sampling(int dims, double threshold, const ImportanceOptions& o, std::uint64_t seed,
                                        std::uint64_t key, const LimitStateBatch& limit_state) {
  if (dims < 1) throw std::invalid_argument("importance sampling needs at least one dimension");
  if (!(o.rho > 0 && o.rho < 1)) throw std::invalid_argument("rho must be in (0, 1)");
  if (o.samples_per_stage < 2 || o.samples < 1 || o.max_stages < 1)
    throw std::invalid_argument("importance sampling needs samples_per_stage >= 2, samples >= 1, max_stages >= 1");
  const auto ud = static_cast<std::size_t>(dims);
  ReliabilityEstimate e;
  std::vector<double> mu(ud, 0.0), z, y;
  const auto draw = [&](std::uint64_t stream, std::size_t count, std::uint64_t offset) {
    z.assign(count * ud, 0.0);
    for (std::size_t k = 0; k < count; ++k)
      for (std::size_t d = 0; d < ud; ++d)
        z[k * ud + d] = mu[d] + standard_normal(seed, stream, (offset + k) * ud + d);
  };
  // log of phi(z) / phi(z - mu): the likelihood ratio of the nominal to the sampling density.
  const auto log_weight = [&](const double* x) {
    double dot = 0, mm = 0;
    for (std::size_t d = 0; d < ud; ++d) {
      dot += mu[d] * x[d];
      mm += mu[d] * mu[d];
    }
    return -dot + 0.5 * mm;
  };
  bool reached = false;
  const auto un = static_cast<std::size_t>(o.samples_per_stage);
  for (int stage = 0; stage < o.max_stages && !reached; ++stage) {
    const std::uint64_t stream = stage == 0 ? mix64(kStage0Tag) : stream_of(kStageTag, key, static_cast<std::uint64_t>(stage));
    draw(stream, un, 0);
    evaluate(limit_state, stage, z, un, y, e.simulations);
    const std::vector<std::size_t> order = descending(y);
    const auto ne = static_cast<std::size_t>(std::max(1.0, std::floor(o.rho * static_cast<double>(un))));
    double gamma = y[order[ne - 1]];
    reached = gamma > threshold || (gamma >= threshold && y[order[0]] > threshold);
    if (reached) gamma = threshold;
    std::vector<double> next(ud, 0.0);
    double wsum = 0, wmax = -kInf;
    long long elites = 0;
    std::vector<double> lw(un, -kInf);
    for (std::size_t k = 0; k < un; ++k)
      if (reached ? y[k] > threshold : y[k] >= gamma) {
        lw[k] = log_weight(&z[k * ud]);
        wmax = std::max(wmax, lw[k]);
        ++elites;
      }
    for (std::size_t k = 0; k < un; ++k) {
      if (!std::isfinite(lw[k])) continue;
      const double w = std::exp(lw[k] - wmax);
      wsum += w;
      for (std::size_t d = 0; d < ud; ++d) next[d] += w * z[k * ud + d];
    }
    for (std::size_t d = 0; d < ud; ++d) mu[d] = next[d] / wsum;
    double shift = 0;
    for (double m : mu) shift += m * m;
    e.stages.push_back({gamma, o.samples_per_stage, elites, std::sqrt(shift)});
  }
  e.design_point = mu;

  // The final stage, in blocks of samples_per_stage draws (the early-stop checkpoints).
  const std::uint64_t stream = stream_of(kStageTag, key, static_cast<std::uint64_t>(o.max_stages) + 1);
  double sw = 0, sw2 = 0;
  long long drawn = 0;
  e.termination = reached ? EstimatorTermination::converged : EstimatorTermination::max_levels;
  while (drawn < o.samples) {
    const auto count = static_cast<std::size_t>(std::min(o.samples - drawn, o.samples_per_stage));
    draw(stream, count, static_cast<std::uint64_t>(drawn));
    evaluate(limit_state, o.max_stages, z, count, y, e.simulations);
    for (std::size_t k = 0; k < count; ++k) {
      if (!(y[k] > threshold)) continue;
      const double w = std::exp(log_weight(&z[k * ud]));
      sw += w;
      sw2 += w * w;
    }
    drawn += static_cast<long long>(count);
    const double nn = static_cast<double>(drawn), p = sw / nn;
    const double var = drawn > 1 ? std::max(0.0, (sw2 - nn * p * p) / (nn - 1)) : kInf;
    const double cov = p > 0 ? std::sqrt(var / nn) / p : kInf;
    if (o.target_cov > 0 && cov <= o.target_cov && drawn < o.samples) {
      e.termination = EstimatorTermination::target_cov;
      break;
    }
  }
  const double nn = static_cast<double>(drawn), p = sw / nn;
  const double var = drawn > 1 ? std::max(0.0, (sw2 - nn * p * p) / (nn - 1)) : kInf;
  e.final_samples = drawn;
  e.effective_sample_size = sw2 > 0 ? sw * sw / sw2 : 0.0;
  // The mean of the weights is unbiased but not bounded: where nearly every
  // point fails it can exceed 1. The probability reported is its projection
  // onto [0, 1] (never further from the truth); the cov is the mean's.
  finish(e, std::min(1.0, p), p > 0 ? std::sqrt(var / nn) / p : kInf);
  return e;
}

}  // namespace ftclab
