#include "optimizer/spec_fields.hpp"

#include "core/montecarlo/campaign_spec.hpp"
#include "optimizer/aggregate.hpp"
#include "optimizer/falsify_spec.hpp"
#include "optimizer/pareto.hpp"
#include "optimizer/search_spec.hpp"
#include "optimizer/tune_spec.hpp"

namespace ftclab {
namespace {

using T = FieldType;
using Fields = std::vector<FieldDoc>;

void append(Fields& to, const DocumentFields& block, const std::string& prefix) {
  for (FieldDoc& f : prefixed(block.all(), prefix)) to.push_back(std::move(f));
}

Fields box_list() {
  return {
      field("", T::objects, "", "The box: scenario fields (JSON Pointers to numbers) and their ranges.", {}, {}, "", 1,
            kMaxBoxDimensions),
      field("/*", T::object, "", "One dimension of the box."),
      required(field("/*/path", T::string, "", "JSON Pointer of a number of the normalised scenario (\"/plant/link_mass_scale/0\").")),
      required(field("/*/low", T::number, "", "The lower end (low = high fixes the field).")),
      required(field("/*/high", T::number, "", "The upper end, >= low.")),
      field("/*/scale", T::string, "", "Searched linearly or in log (low > 0).", {}, {"linear", "log"}),
  };
}

Fields parameter_list() {
  return {
      required(field("/parameters", T::objects, "", "The tuned gains and their ranges.", {}, {}, "", 1)),
      field("/parameters/*", T::object, "", "One tuned gain: one value for every joint of a per-joint gain."),
      required(field("/parameters/*/name", T::string, "", "A gain of the tuned controller (ftclab controllers lists them).")),
      required(field("/parameters/*/low", T::number, "", "The lower end (low = high fixes the gain).")),
      required(field("/parameters/*/high", T::number, "", "The upper end, >= low.")),
      field("/parameters/*/scale", T::string, "", "Searched linearly or in log (low > 0).", {}, {"linear", "log"}, "log when the gain is a log-scale one and low > 0"),
      field("/parameters/*/initial", T::number, "", "The starting value, in [low, high].", {}, {}, "the scenario's value of the gain"),
  };
}

Fields tune_list() {
  Fields f = {
      field("", T::object, "", "An ftclab tuning spec: the gains of one controller tuned on the samples of a campaign, then validated on fresh samples (docs/optimizer.md)."),
      schema_key_field(),
      required(field("/campaign", T::campaign, "", "The training campaign: a campaign document without samples, controllers, stop, robustness_map and sensitivity (the tune spec sets them).")),
      field("/controller", T::controller, "", "The tuned controller.", {}, {}, "the campaign scenario's controller"),
  };
  for (FieldDoc& p : parameter_list()) f.push_back(p);
  f.push_back(field("/objective", T::object, "", "The minimised metric aggregate (give it or \"objectives\").", {}, {},
                    "required unless \"objectives\" is given"));
  append(f, metric_aggregate_fields(), "/objective");
  f.push_back(field("/objectives", T::objects, "",
                    "Multi-objective (Pareto) tuning with pagmo2: 2 or 3 metric aggregates minimised together, "
                    "instead of \"objective\".", {}, {}, "none: one objective", kMinObjectives, kMaxObjectives));
  f.push_back(field("/objectives/*", T::object, "", "One minimised metric aggregate."));
  append(f, metric_aggregate_fields(), "/objectives/*");
  f.push_back(field("/constraints", T::objects, "", "Bounds on metric aggregates that the tuned gains must keep.", {}, {},
                    "none", 0, kMaxConstraints));
  f.push_back(field("/constraints/*", T::object, "", "One constraint: an aggregate <= max or >= min."));
  append(f, metric_aggregate_fields(), "/constraints/*");
  Fields rest = {
      field("/constraints/*/max", T::number, "", "The aggregate must be <= this (give max or min)."),
      field("/constraints/*/min", T::number, "", "The aggregate must be >= this (give max or min)."),
      field("/constraints/*/margin", T::number, "", "The search keeps this far inside the bound.", ValueRange::at_least(0), {}, "1% of |bound| (0 for a quantile)"),
      field("/train_samples", T::integer, "", "Training samples: every evaluation runs the same ones.", ValueRange::closed(1, kMaxSamples)),
      field("/validation_samples", T::integer, "", "Fresh samples the initial and tuned gains are validated on (0: none).", ValueRange::closed(0, kMaxSamples)),
      field("/validation_seed", T::seed, "", "Seed of the validation samples, != /campaign/seed.", {}, {}, "derived from /campaign/seed"),
      nullable(field("/robust", T::object, "", "Adversarial rounds: after each round a worst-case search on the round's gains, whose worst points join the training samples (null: none).")),
      field("/robust/rounds", T::integer, "", "Adversarial rounds after the plain round 0.", ValueRange::closed(0, kMaxRobustRounds)),
      field("/robust/add_worst", T::integer, "", "Worst points a round adds to the training samples.", ValueRange::closed(1, kMaxAddWorst)),
      nullable(field("/robust/stop_below", T::number, "", "Stop the rounds once the worst value found is below this (null: never).")),
      field("/robust/falsify", T::object, "", "The worst-case search: its box and search keys (a global algorithm)."),
  };
  for (FieldDoc& r : rest) f.push_back(std::move(r));
  Fields box = prefixed(box_list(), "/robust/falsify/box");
  box[0].default_text = "the campaign's uniform, loguniform and normal (mean ± 3 std) dispersions";
  for (FieldDoc& b : box) f.push_back(std::move(b));
  append(f, worst_case_search_fields(), "/robust/falsify");
  append(f, search_fields(), "");
  // With "objectives" the algorithm is pagmo2's; the NLopt keys are refused.
  for (FieldDoc& a : f)
    if (a.pointer == "/algorithm") {
      for (ParetoAlgorithm p : kParetoAlgorithms) a.values.push_back(to_string(p));
      a.description = "The NLopt algorithm by NLopt's name; with \"objectives\" one of nsga2, moead, nspso (pagmo2) or random (uniform points of the gains' box, the baseline).";
      a.default_text = "LN_BOBYQA; with \"objectives\": nsga2";
    }
  Fields pareto = {
      field("/population", T::integer, "", "With \"objectives\": the population (nsga2: a multiple of 4, >= 8).",
            ValueRange::closed(4, kMaxPopulation), {}, "24"),
      field("/generations", T::integer, "", "With \"objectives\": the generations after the initial population (or give max_evaluations).",
            ValueRange::closed(1, kMaxGenerations), {}, "20"),
      field("/seed", T::integer, "", "With \"objectives\": the seed of pagmo2's random choices.",
            ValueRange::closed(0, 4294967295.0), {}, "1"),
      nullable(field("/reference_point", T::scalars, "",
                     "With \"objectives\": the hypervolume's reference point, one number per objective (null: derived from the initial population).")),
  };
  for (FieldDoc& p : pareto) f.push_back(std::move(p));
  return f;
}

Fields falsify_list() {
  Fields f = {
      field("", T::object, "", "An ftclab worst-case search: the scenario fields of a box searched for the controller's worst metric (docs/optimizer.md)."),
      schema_key_field(),
      field("/scenario", T::scenario, "", "The scenario searched around (absent: the paper's).", {}, {}, "the paper's scenario"),
      scenario_file_field(),
      field("/controller", T::controller, "", "The controller whose worst case is searched.", {}, {}, "the scenario's controller"),
  };
  Fields box = prefixed(box_list(), "/box");
  box[0] = required(box[0]);
  for (FieldDoc& b : box) f.push_back(std::move(b));
  Fields rest = {
      field("/metric", T::string, "", "The maximised per-sample metric (as a tune objective's metric)."),
      field("/divergence_penalty", T::number, "", "What a diverged run counts as, in the metric's unit."),
      field("/random_seed", T::seed, "", "Seed of the random-sampling baseline."),
      field("/threads", T::integer, "", "Threads of the baseline (0: OpenMP's default).", ValueRange::closed(0, 1024)),
  };
  for (FieldDoc& r : rest) f.push_back(std::move(r));
  append(f, worst_case_search_fields(), "");
  return f;
}

// A tune spec with the controller and parameters per contender.
Fields compare_list() {
  Fields f = {
      field("", T::object, "", "An ftclab comparison: several controllers tuned on the same campaign with the same budget, then validated on the same fresh samples (docs/optimizer.md)."),
      required(field("/contenders", T::objects, "", "The compared controllers, each with its tuned gains.", {}, {}, "", 2)),
      field("/contenders/*", T::object, "", "One contender."),
      required(field("/contenders/*/controller", T::controller, "", "The contender's controller (each at most once).")),
  };
  // Every tune key: with "objectives" each contender gets a Pareto tuning (docs/optimizer.md).
  for (const FieldDoc& t : tune_fields().all()) {
    if (t.pointer.empty() || t.pointer == "/controller") continue;
    FieldDoc c = t;
    if (t.pointer.rfind("/parameters", 0) == 0) {
      c.pointer = "/contenders/*" + t.pointer;
    }
    f.push_back(std::move(c));
  }
  return f;
}

}  // namespace

const DocumentFields& tune_fields() {
  static const DocumentFields fields(tune_list());
  return fields;
}

const DocumentFields& falsify_fields() {
  static const DocumentFields fields(falsify_list());
  return fields;
}

const DocumentFields& compare_fields() {
  static const DocumentFields fields(compare_list());
  return fields;
}

const DocumentFields& box_fields() {
  static const DocumentFields fields(box_list());
  return fields;
}

const std::vector<std::pair<std::string, std::string>>& tune_owned_campaign_keys() {
  static const std::vector<std::pair<std::string, std::string>> keys = {
      {"samples", "set by /train_samples and /validation_samples"},
      {"controllers", "set by /controller (one controller is tuned at a time)"},
      {"stop", "tuning evaluates every point on the same training samples: no early stop"},
      {"robustness_map", "tune draws no heat map"},
      {"sensitivity", "tune reports no sensitivity (its samples are plain draws, never a sobol design)"},
  };
  return keys;
}

}  // namespace ftclab
