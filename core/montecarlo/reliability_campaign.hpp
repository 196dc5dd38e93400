// Subset simulation and importance sampling on a campaign's closed loop: the
// estimators of core/montecarlo/reliability.hpp, run once per controller,
// with a limit state that maps each standard-normal point z to the draws
// (u = Phi(z) per varying dispersion, through the dispersion's inverse CDF),
// simulates the batch of points in parallel (run_scenarios: SIMD lanes,
// OpenMP) and returns the limit state's metric. The estimator only sees the
// responses, in its own order, so the result is the same for any thread count.
#pragma once

#include "core/montecarlo/runner.hpp"

namespace ftclab {

// The limit state's metric of one run of `scenario` (failure: > spec.limit_state.threshold):
// +inf for a run with an error or that diverged; for "success" the margin
// max(max_error_after_settle / tolerance, max_velocity_ratio when within
// velocity limits), kept above 1 exactly when the run has no success.
double limit_state_response(const CampaignSpec& spec, const EvaluationParams& evaluation, const RunRecord& run);

// The draw codes of standard-normal point z (one coordinate per varying
// dispersion, in /dispersions order); constant dispersions get code 0.
void reliability_codes(const CampaignSpec& spec, const double* z, double* codes);

// Runs a subset or importance campaign (run_campaign calls it for these
// methods). The levels are sequential; the points of each batch the
// estimator asks for are split across options.ranks (point k of batch b on
// rank (k + b) % size, the runs exchanged before the estimator sees them), so every
// rank returns the whole result, the same for any rank count.
// options.resume_rows serves the rows an earlier attempt finished and
// options.on_row sees each new one; options.shard is refused
// (std::invalid_argument), options.resume_from and options.on_sample are not used.
// A cancel request ends it after the batch in flight: the controllers not
// finished have no estimate (termination interrupted).
CampaignResult run_reliability_campaign(const CampaignSpec& spec, const RunOptions& options);

}  // namespace ftclab
