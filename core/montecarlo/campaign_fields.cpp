#include "core/montecarlo/campaign_fields.hpp"

namespace ftclab {
namespace {

using T = FieldType;

template <class Enum, std::size_t N>
std::vector<std::string> names_of(const Enum (&values)[N]) {
  std::vector<std::string> names;
  for (Enum e : values) names.emplace_back(to_string(e));
  return names;
}

std::vector<FieldDoc> make_fields() {
  return {
      field("", T::object, "", "An ftclab Monte-Carlo campaign: a scenario, the controllers run on it, and the dispersions each sample draws (docs/montecarlo.md)."),
      schema_key_field(),
      field("/scenario", T::scenario, "", "The nominal scenario every sample starts from (absent: the paper's).", {}, {}, "the paper's scenario"),
      scenario_file_field(),
      field("/controllers", T::controllers, "", "The contenders run on every sample (each sample's draws are the same for all): a registered controller's name (the scenario's gains when the scenario's controller is of that type, else its defaults), or a contender object with its own gains.", {}, {}, "the scenario's controller", 1, kMaxContenders),
      field("/controllers/*", T::object, "", "A contender: a registered controller type with exactly these gains, whatever the scenario's controller is."),
      required(field("/controllers/*/name", T::string, "", "Its unique name in the campaign: the key of its rows in samples.csv, of its summary and of its pairs (letters, digits, _ . -; at most 64 characters; a registered controller's name only for a contender of that type).")),
      required(field("/controllers/*/type", T::controller, "", "A registered controller (`ftclab controllers` lists them).")),
      field("/controllers/*/gains", T::controller_gains, "", "The gains of `type` (ranges as a scenario's /controller/gains); absent ones take the type's defaults.", {}, {}, "the type's defaults"),
      field("/samples", T::integer, "", "Number of samples.", ValueRange::closed(1, kMaxSamples)),
      field("/seed", T::seed, "", "Seed of the draws: sample i's draws depend on (seed, i) only."),
      field("/sampler", T::string, "", "random: independent draws; lhs: Latin hypercube; sobol: a scrambled Sobol' sequence.", {}, names_of(kSamplers)),
      field("/dispersions", T::objects, "", "The dispersed scenario fields.", {}, {}, "none", 0, kMaxDispersions),
      field("/dispersions/*", T::object, "", "One dispersed field and its distribution; the distribution decides which parameters it takes."),
      required(field("/dispersions/*/path", T::string, "", "JSON Pointer of a field of the normalised scenario (\"/plant/link_mass_scale/0\"); not /controller/type.")),
      required(field("/dispersions/*/distribution", T::string, "", "uniform [low, high]; loguniform [low, high] (low > 0); normal (mean, std) truncated to [low, high]; choice among values; constant value.", {}, names_of(kDistributions))),
      field("/dispersions/*/mean", T::number, "", "normal: the mean."),
      field("/dispersions/*/std", T::number, "", "normal: the standard deviation.", ValueRange::above(0)),
      nullable(field("/dispersions/*/low", T::number, "", "uniform, loguniform: the lower end; normal: the truncation's (null or absent: none).")),
      nullable(field("/dispersions/*/high", T::number, "", "uniform, loguniform: the upper end (> low); normal: the truncation's (null or absent: none).")),
      field("/dispersions/*/values", T::scalars, "", "choice: the equally likely values.", {}, {}, "", 1),
      field("/dispersions/*/value", T::scalar, "", "constant: the value."),
      field("/threads", T::integer, "", "Worker threads (0: OpenMP's default, OMP_NUM_THREADS or every core).", ValueRange::closed(0, 1024)),
      nullable(field("/stop", T::object, "", "Early stop on the success rates' confidence (null: none).")),
      nullable(field("/stop/ci_halfwidth", T::number, "", "Stop once every controller's 95% success-rate interval is within ± this (null: never).", ValueRange{0, 0.5, true, false})),
      field("/stop/check_every", T::integer, "", "Checkpoint period: the rule is checked every this many samples.", ValueRange::closed(1, kMaxSamples)),
      field("/noise_seed", T::string, "", "per_sample: each sample draws its own noise seed; scenario: every sample keeps the scenario's.", {}, names_of(kNoiseSeeds)),
      nullable(field("/robustness_map", T::object, "", "The success-rate heat map over two dispersions (null: the default axes).")),
      nullable(field("/robustness_map/x", T::string, "", "The path of a varying dispersion (null: no map).", {}, {}, "the first varying dispersion")),
      nullable(field("/robustness_map/y", T::string, "", "The path of another varying dispersion (null: no map).", {}, {}, "the second varying dispersion")),
      field("/robustness_map/bins", T::integer, "", "Bins per axis.", ValueRange::closed(1, 100)),
      nullable(field("/sensitivity", T::object, "", "How the summary apportions each metric to the dispersions (null: spearman).")),
      field("/sensitivity/method", T::string, "", "spearman: rank correlations over the samples; sobol: first-order and total Sobol' indices from Saltelli's design of base_samples x (varying dispersions + 2) samples, which then is the campaign's sample count.", {}, names_of(kSensitivityMethods)),
      nullable(field("/sensitivity/base_samples", T::integer, "", "sobol: N, the rows of each of the design's matrices A and B (null with spearman).", ValueRange::closed(2, kMaxSamples), {}, "512 with sobol")),
      nullable(field("/sensitivity/bootstrap", T::integer, "", "sobol: bootstrap resamples of the N rows behind each 95% interval (0: no intervals; null with spearman).", ValueRange::closed(0, 100000), {}, "200 with sobol")),
      nullable(field("/estimator", T::object, "", "How each controller's failure probability is estimated (null: monte_carlo; docs/reliability.md).")),
      field("/estimator/method", T::string, "", "monte_carlo: plain samples (the success-rate statistics); subset: subset simulation (Au & Beck) with adaptive conditional sampling; importance: cross-entropy importance sampling. subset and importance derive the campaign's samples from their budget and keep the scenario's noise seed.", {}, names_of(kEstimatorMethods)),
      nullable(field("/estimator/p0", T::number, "", "subset: the conditional probability of each level (null with another method).", ValueRange{0, 1, true, true}, {}, "0.1 with subset")),
      nullable(field("/estimator/samples_per_level", T::integer, "", "subset: N, the samples of each level (p0 N chains); null with another method.", ValueRange::closed(2, kMaxSamples), {}, "1000 with subset")),
      nullable(field("/estimator/max_levels", T::integer, "", "subset: levels at most, the first (plain Monte Carlo) included; the budget is max_levels x samples_per_level (null with another method).", ValueRange::closed(1, 100), {}, "20 with subset")),
      nullable(field("/estimator/samples_per_stage", T::integer, "", "importance: the draws of each cross-entropy stage (null with another method).", ValueRange::closed(2, kMaxSamples), {}, "1000 with importance")),
      nullable(field("/estimator/max_stages", T::integer, "", "importance: cross-entropy stages at most (null with another method).", ValueRange::closed(1, 100), {}, "20 with importance")),
      nullable(field("/estimator/rho", T::number, "", "importance: the elite fraction of a stage (null with another method).", ValueRange{0, 0.5, true, false}, {}, "0.1 with importance")),
      nullable(field("/estimator/samples", T::integer, "", "importance: the draws of the final importance-sampling stage (null with another method).", ValueRange::closed(1, kMaxSamples), {}, "1000 with importance")),
      nullable(field("/estimator/cov", T::number, "", "The target coefficient of variation (null: none). importance: end the final stage early once the estimate's cov is at most this, checked every samples_per_stage draws. subset: after a run that reached the failure domain, repeat independent runs within the budget until their mean's cov is at most this.", ValueRange{0, 10, true, false})),
      nullable(field("/limit_state", T::object, "", "subset, importance: what a failure is (null: success negated).")),
      field("/limit_state/metric", T::string, "", "success: the margin max(max_error_after_settle / tolerance, max_velocity_ratio when within_velocity_limits), failure above 1, i.e. exactly a run without success; or a numeric metric. A diverged or failed run is a failure (metric +inf).", {}, {}, "success"),
      nullable(field("/limit_state/threshold", T::number, "", "Failure when the metric is above this (1 for success).", {}, {}, "1")),
  };
}

}  // namespace

const DocumentFields& campaign_fields() {
  static const DocumentFields fields(make_fields());
  return fields;
}

std::vector<std::string> dispersion_keys(Distribution d) {
  switch (d) {
    case Distribution::uniform:
    case Distribution::loguniform: return {"path", "distribution", "low", "high"};
    case Distribution::normal: return {"path", "distribution", "mean", "std", "low", "high"};
    case Distribution::choice: return {"path", "distribution", "values"};
    case Distribution::constant: return {"path", "distribution", "value"};
  }
  return {};
}

}  // namespace ftclab
