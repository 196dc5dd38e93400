// The falsify spec: one scenario and controller, a box over scenario fields
// (JSON Pointers, like dispersions, with low and high), a metric to maximise,
// a global NLopt algorithm and a budget. Mapped to and from JSON here;
// docs/optimizer.md is the user's reference.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/montecarlo/campaign_spec.hpp"
#include "core/scenario/scenario.hpp"
#include "core/util/json_reader.hpp"
#include "optimizer/search.hpp"

namespace ftclab {

inline constexpr int kMaxBoxDimensions = 1000;  // dimensions of a box, at most

struct BoxDimension {
  std::string path;  // JSON Pointer into the normalised scenario; a number there
  double low = 0.0, high = 1.0;
  bool log = false;
};

struct FalsifySpec {
  nlohmann::json scenario;  // normalised, its controller block of type `controller`
  std::string controller;  // a registered controller; default: the scenario's
  std::vector<BoxDimension> box;
  std::string metric = "max_error_after_settle";  // maximised
  double divergence_penalty = 10.0;  // what a diverged run counts as
  SearchSettings search;             // a global algorithm
  std::uint64_t random_seed = 1;     // the random-sampling baseline's campaign seed
  int threads = 0;                   // for the baseline; 0: OpenMP's default
};

// Reads a box (an array of {"path", "low", "high", "scale"}) at `path`:
// each path must exist in the normalised `scenario` and hold a number, no
// path twice, and low, high and the middle must each give a valid scenario.
std::vector<BoxDimension> box_from_json(const nlohmann::json& box, const std::string& path, const nlohmann::json& scenario);
nlohmann::json box_to_json(const std::vector<BoxDimension>& box);

// The search keys of a worst-case search (search_fields() keys of `o`) with
// their defaults (GN_DIRECT_L, 200 evaluations, xtol_abs 1e-6), checked: a
// global algorithm that NLopt accepts for the box's free dimensions.
SearchSettings read_worst_case_search(const spec::Object& o, const std::vector<BoxDimension>& box);

// Parses and validates a falsify document (every error a SpecError with its
// JSON Pointer). Each box path must exist in the normalised scenario and hold
// a number, and low, high and the middle of the box must each give a valid
// scenario. "scenario_file" is resolved only by load_falsify_document.
FalsifySpec falsify_from_json(const nlohmann::json& doc);

// The normalised document; falsify_from_json of it gives the same spec.
nlohmann::json falsify_to_json(const FalsifySpec& spec);

// Reads a falsify file; "/scenario_file" is read relative to its folder.
nlohmann::json load_falsify_document(const std::string& file);

// The search variables: one per box dimension, starting at the scenario's
// value when inside the box, else at the box's middle.
std::vector<Variable> falsify_variables(const FalsifySpec& spec);

// The scenario with the values set at the box paths, controller `controller`.
// Throws SpecError when the combination is not a valid scenario.
Scenario falsify_scenario(const FalsifySpec& spec, const std::vector<double>& values);

// The random-sampling baseline as a campaign: uniform (loguniform on a log
// box dimension) draws over the box, `samples` samples, the scenario's noise seed.
CampaignSpec random_baseline_campaign(const FalsifySpec& spec, long long samples);

}  // namespace ftclab
