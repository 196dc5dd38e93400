// Failure-probability estimators in standard normal space, apart from the
// closed loop (odeint-style: the estimator asks a batch limit-state function
// for responses at points z in R^D and never knows what computes them).
// Failure is y(z) > threshold; a NaN response counts as +inf (a failure).
//
// subset_simulation: Au & Beck (2001) with adaptive conditional sampling
//   (Papaioannou et al. 2015) as the MCMC: level 0 is plain Monte Carlo of N
//   points; each next level starts chains from the N p0 responses above the
//   (1 - p0) quantile b_j and moves them by the conditional proposal
//   v_i = rho_i z_i + sqrt(1 - rho_i^2) xi_i (rho_i = sqrt(1 - sigma_i^2)),
//   which leaves the standard normal invariant, so a candidate is accepted
//   exactly when it stays above b_j (no Metropolis ratio, no rejection of
//   components: it does not degrade with D as random-walk Metropolis does).
//   sigma_i = min(1, lambda s_i), s_i the seeds' standard deviation in
//   component i; lambda adapts towards an acceptance rate of 0.44 after every
//   chain step (log lambda += (a - 0.44) / sqrt(step)), the step taken by all
//   chains at once so that each step is one batch of simulations.
//   p = prod_j p_j; cov^2 = sum_j delta_j^2 with delta_j^2 =
//   (1 - p_j) / (N p_j) (1 + gamma_j), gamma_j from the chains' indicator
//   autocorrelation (Au & Beck 2001, eq. 27-29); gamma_0 = 0.
//   A subset estimate is one of P(F) only once a level's threshold passes the
//   failure threshold, so a target cov never ends a run before that: with
//   target_cov > 0, after a run that reached the failure domain, further
//   independent runs (repetition r: its own level-0 points and chains) are
//   made while the mean of the finished runs has cov > target_cov and the
//   budget left (max_levels N less the simulations so far) holds a run of as
//   many levels as the longest so far; the estimate is that mean, with
//   var = sum_r (p_r cov_r)^2 / R^2 (termination target_cov, or max_levels
//   when the budget ran out first). A run that ends without reaching the
//   failure domain (max_levels, stalled) ends it, left out of the mean but
//   for the first, which then is the estimate as without a target.
//
// importance_sampling: cross-entropy adaptation of a unit-covariance normal
//   N(mu, I) (Rubinstein; Kurtz & Song 2013 with the covariance kept at I,
//   which stays well-conditioned in 20 and more dimensions): each stage
//   draws samples_per_stage points, takes the top rho fraction (threshold
//   gamma_t = min(threshold, their smallest response)) and moves mu to their
//   likelihood-ratio-weighted mean; once gamma_t reaches the threshold, a
//   final stage of `samples` points gives p = mean(1[y > thr] w) with
//   w = phi(z) / phi(z - mu) and cov = sd(1[y > thr] w) / (sqrt(n) p).
//
// Both give ci95 = p exp(-+1.96 s), s^2 = log(1 + cov^2) (a lognormal with the
// estimate's median and coefficient of variation; positive, and right for
// subset simulation's product of level probabilities).
//
// Randomness: every draw is a counter-based function of (seed, stream,
// counter). Level 0 / stage 0 uses a stream without the caller's key, so
// several callers (the controllers of a campaign) share those points; later
// levels use streams of (key, level, chain) and (key, stage).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/montecarlo/statistics.hpp"

namespace ftclab {

// Computes y[k] for the n points z[k * dims .. (k + 1) * dims), in order.
// `level` is the subset level or the importance stage of these points (the
// final importance stage is max_stages). Exceptions propagate to the caller.
using LimitStateBatch = std::function<void(int level, const double* z, std::size_t n, double* y)>;

struct SubsetOptions {
  double p0 = 0.1;                     // conditional probability per level, in (0, 1)
  long long samples_per_level = 1000;  // N, p0 N an integer >= 1
  int max_levels = 20;                 // levels at most, level 0 included
  double target_cov = 0;               // > 0: independent repetitions until their mean's cov <= this (below)
};

struct ImportanceOptions {
  long long samples_per_stage = 1000;  // each adaptive stage's draws
  int max_stages = 20;                 // adaptive stages at most
  double rho = 0.1;                    // elite fraction
  long long samples = 1000;            // the final stage's draws
  double target_cov = 0;               // > 0: the final stage stops at the first block of samples_per_stage draws with cov <= this
};

struct SubsetLevel {
  int repetition = 0;         // the independent subset simulation it belongs to (0 without a target cov)
  double threshold = 0;       // b_{j+1}: the level's samples above it start the next level (the last: the failure threshold)
  long long samples = 0;      // points of this level (level 0: all simulated; later: seeds included)
  long long failures = 0;     // of them above `threshold`
  double acceptance_rate = 1; // of the chain moves (level 0: 1)
  double conditional_probability = 0;
  double gamma = 0;           // chain correlation factor (level 0: 0)
  double cov = 0;             // delta_j
};

struct ImportanceStage {
  double threshold = 0;   // gamma_t
  long long samples = 0;
  long long elites = 0;
  double shift = 0;       // |mu| after the stage
};

enum class EstimatorTermination { converged, max_levels, stalled, target_cov };
const char* to_string(EstimatorTermination t);

struct ReliabilityEstimate {
  double failure_probability = 0;
  double cov = 0;        // +inf when no failure was seen
  double cov_clustered = 0;  // subset: cov from the genealogy (below); 0 for importance
  long long ancestors = 0;   // subset: the level-0 samples the last level descends from (summed over the repetitions)
  int repetitions = 0;       // subset: the repetitions whose mean is the estimate (1 without a target cov)
  Interval ci95{};
  long long simulations = 0;  // limit-state evaluations
  EstimatorTermination termination = EstimatorTermination::converged;
  std::vector<SubsetLevel> levels;       // subset
  std::vector<ImportanceStage> stages;   // importance: the adaptive stages
  std::vector<double> design_point;      // importance: the final mu
  double effective_sample_size = 0;      // importance: (sum w)^2 / sum w^2 of the final stage's 1[y > thr] w
  long long final_samples = 0;           // importance: the final stage's draws
};

// The lognormal 95 % interval of an estimate p with coefficient of variation cov.
// quantile: of the normal (1.96), or Student's t for an estimated variance.
Interval lognormal_ci95(double p, double cov, double quantile = kZ95);
// The 97.5 % quantile of Student's t with `dof` degrees of freedom.
double student_t_975(long long dof);

// The simulations of one subset simulation of `levels` levels at most:
// N for level 0, then N less the seeds (p0 N at least) per level.
long long subset_worst_case(const SubsetOptions& options, int levels);

// Throws std::invalid_argument for options out of range or dims < 1.
// `key` separates independent callers (the campaign: the controller's index);
// level 0 does not depend on it.
ReliabilityEstimate subset_simulation(int dims, double threshold, const SubsetOptions& options, std::uint64_t seed,
                                      std::uint64_t key, const LimitStateBatch& limit_state);

ReliabilityEstimate importance_sampling(int dims, double threshold, const ImportanceOptions& options,
                                        std::uint64_t seed, std::uint64_t key, const LimitStateBatch& limit_state);

}  // namespace ftclab
