// The Monte-Carlo campaign spec: one scenario, the controllers to compare on
// it, and the dispersions (random draws of scenario fields addressed by JSON
// Pointer). Mapped to and from JSON here, in one place; docs/montecarlo.md is
// the user's reference.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/scenario/scenario.hpp"

namespace ftclab {

enum class Distribution { uniform, normal, loguniform, choice, constant };
enum class SamplerKind { random, lhs, sobol };
// per_sample: sample i's /simulation/seed (the noise streams) is drawn from
// (campaign seed, i); scenario: every sample keeps the scenario's seed.
enum class NoiseSeed { per_sample, scenario };
// What the summary's sensitivity is: spearman, each dispersion's rank
// correlation with each metric over plain samples; sobol, variance-based
// indices from Saltelli's design (core/montecarlo/sobol.hpp).
enum class SensitivityMethod { spearman, sobol };
// How a campaign estimates each controller's failure probability:
// monte_carlo, plain samples (and the success-rate statistics of today);
// subset, subset simulation; importance, cross-entropy importance sampling
// (core/montecarlo/reliability.hpp, docs/reliability.md).
enum class EstimatorMethod { monte_carlo, subset, importance };

inline constexpr Distribution kDistributions[] = {Distribution::uniform, Distribution::normal, Distribution::loguniform,
                                                  Distribution::choice, Distribution::constant};
inline constexpr SamplerKind kSamplers[] = {SamplerKind::random, SamplerKind::lhs, SamplerKind::sobol};
inline constexpr NoiseSeed kNoiseSeeds[] = {NoiseSeed::per_sample, NoiseSeed::scenario};
inline constexpr SensitivityMethod kSensitivityMethods[] = {SensitivityMethod::spearman, SensitivityMethod::sobol};
inline constexpr EstimatorMethod kEstimatorMethods[] = {EstimatorMethod::monte_carlo, EstimatorMethod::subset,
                                                        EstimatorMethod::importance};

const char* to_string(Distribution d);
const char* to_string(SamplerKind s);
const char* to_string(NoiseSeed n);
const char* to_string(SensitivityMethod m);
const char* to_string(EstimatorMethod m);

// One dispersed scenario field.
struct Dispersion {
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  std::string path;  // JSON Pointer into the normalised scenario document
  Distribution distribution = Distribution::uniform;
  // uniform, loguniform: the support [low, high]; normal: the truncation
  // interval, -inf/+inf when absent (JSON null).
  double low = -kInf, high = kInf;
  double mean = 0.0, std = 1.0;        // normal
  std::vector<nlohmann::json> values;  // choice: equally likely values; constant: the one value
};

struct StopRule {
  // Stop once every controller's 95% success-rate interval is narrower than
  // +- this; 0: never stop early.
  double ci_halfwidth = 0.0;
  long long check_every = 64;  // checkpoint period [samples]
};

// The two dispersions a success-rate heat map is binned over ("" if none).
struct RobustnessMapSpec {
  std::string x, y;
  int bins = 12;
};

// One controller a campaign runs on every sample (docs/montecarlo.md,
// "Controllers and gains"). A plain name in the document ("aftc") is that
// registered controller, with the scenario's gains when the scenario's
// controller is of that type (and the dispersions of /controller/gains/*),
// else with its defaults. An object {"name", "type", "gains"} runs `type` with
// exactly its gains (absent ones at the type's defaults), whatever the
// scenario's controller is.
struct Contender {
  std::string name;  // unique in the campaign: the key of its rows, CSV lines, summary and pairs
  std::string type;  // a registered controller
  // An object's gains, for the scenario's number of joints; nullopt for a plain name.
  std::optional<ControllerParams> gains;
  bool is_plain_name() const { return !gains.has_value(); }
  // The plain-name contender of a registered controller.
  static Contender plain(const std::string& controller) { return {controller, controller, std::nullopt}; }
};

// sobol: the campaign's samples are the design's N (D + 2) rows, D the
// varying dispersions (sampling.hpp, sobol_design_row).
struct SensitivitySpec {
  SensitivityMethod method = SensitivityMethod::spearman;
  long long base_samples = 512;  // sobol: N, the rows of A and of B
  int bootstrap = 200;           // sobol: resamples of the N rows behind each interval
  bool sobol() const { return method == SensitivityMethod::sobol; }
};

// The estimator's parameters; a method takes only its own keys.
struct EstimatorSpec {
  EstimatorMethod method = EstimatorMethod::monte_carlo;
  double p0 = 0.1;                     // subset: conditional probability of a level
  long long samples_per_level = 1000;  // subset: N
  int max_levels = 20;                 // subset: levels at most (level 0 included)
  long long samples_per_stage = 1000;  // importance: draws of each cross-entropy stage
  int max_stages = 20;                 // importance: cross-entropy stages at most
  double rho = 0.1;                    // importance: elite fraction of a stage
  long long samples = 1000;            // importance: draws of the final stage
  double cov = 0;                      // subset, importance: the target cov that may end the run early (0: none; docs/reliability.md)
  bool reliability() const { return method != EstimatorMethod::monte_carlo; }
  // The simulations per controller at most: what spec.samples is for these methods.
  long long budget() const;
};

// Failure: metric > threshold; a run that diverges or errors is a failure
// (metric +inf). metric "success" is today's success negated, as the
// continuous margin max(max_error_after_settle / tolerance, max_velocity_ratio
// when /evaluation/within_velocity_limits) with threshold 1.
struct LimitStateSpec {
  std::string metric = "success";
  double threshold = 1.0;
  bool is_success() const { return metric == "success"; }
};

struct CampaignSpec {
  nlohmann::json scenario;  // normalised scenario document (every field explicit)
  std::vector<Contender> controllers;  // in the document's order, distinct names
  long long samples = 1000;
  std::uint64_t seed = 1;
  SamplerKind sampler = SamplerKind::random;
  std::vector<Dispersion> dispersions;
  int threads = 0;  // 0: OpenMP's default (OMP_NUM_THREADS or all cores)
  StopRule stop;
  NoiseSeed noise_seed = NoiseSeed::per_sample;
  RobustnessMapSpec robustness_map;
  SensitivitySpec sensitivity;
  // subset, importance: spec.samples is estimator.budget(), the sample
  // indices a controller's rows may take.
  EstimatorSpec estimator;
  LimitStateSpec limit_state;

  // The field that sets the sample count: /samples, or a sobol design's
  // /sensitivity/base_samples, or an estimator's size (its samples are
  // derived), for errors to point at.
  const char* samples_pointer() const;
  // Whether sample i gets its own /simulation/seed (and samples.csv a column for it).
  bool draws_noise_seed() const;
  // The index of the contender called `name` in `controllers`, or nullopt.
  std::optional<std::size_t> find_contender(const std::string& name) const;
};

inline constexpr long long kMaxSamples = 10'000'000;
inline constexpr int kMaxDispersions = 1000;
inline constexpr int kMaxContenders = 100;  // each runs on every sample

// Parses and validates a campaign document. Absent keys take defaults:
// controllers = [the scenario's controller type], samples 1000, seed 1,
// sampler "random", no dispersions, threads 0, no early stop, noise_seed
// "per_sample", robustness map over the first two non-constant dispersions,
// sensitivity "spearman". With "sensitivity": {"method": "sobol"} the samples
// are N (D + 2) (a "samples" that differs is refused) and early stop is refused.
// Each dispersion's path must exist in the normalised scenario, and its
// support (low and high, an interior point, each choice value) must give a
// valid scenario. Throws SpecError with the JSON Pointer of the offending
// field of the campaign document (scenario errors under "/scenario").
// "scenario_file" is rejected: only load_campaign_document resolves it.
CampaignSpec campaign_from_json(const nlohmann::json& doc);

// The normalised document: every key explicit; campaign_from_json of it gives
// the same spec.
nlohmann::json campaign_to_json(const CampaignSpec& spec);

// Reads a campaign file as JSON and replaces "scenario_file" (a path relative
// to the campaign file's folder) with the "scenario" it holds. Throws
// SpecError ("" for an unreadable or invalid file, "/scenario_file" for its
// scenario file).
nlohmann::json load_campaign_document(const std::string& file);

// The parsed sample scenario with the contender's controller active: an
// object's own gains; for a plain name the sample scenario's gains if its
// controller block is of that type, else that type's defaults. Throws
// SpecError when an object's gains do not fit the sample's robot (a
// dispersion that changes the number of joints).
Scenario campaign_scenario_for(const Scenario& sample_scenario, const Contender& contender);

// The contender as the normalised campaign document writes it: a plain name
// as the string, an object with every gain explicit.
nlohmann::json contender_to_json(const Contender& c);

}  // namespace ftclab
