// Multi-objective (Pareto) tuning: the pagmo2 engine on analytic problems
// with known fronts (ZDT1, ZDT2, a constrained linear pair) through the same
// driver as the tuning (pareto_search); the knee and hypervolume rules; the
// tune spec's errors with their paths; a tune on a synthetic plant (injected
// simulator) with the same front for 1 and 2 threads, validation on the
// common validation samples, and cancellation; a small closed-loop tune with
// the real simulator.
#include "optimizer/pareto_tune.hpp"

#include <atomic>
#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.hpp"
#include "optimizer/compare_spec.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

std::vector<Variable> unit_box(int n) {
  std::vector<Variable> v;
  for (int i = 0; i < n; ++i) {
    std::string name = "x";  // appended: GCC 12 warns falsely on "literal" + std::string
    name += std::to_string(i);
    v.push_back({name, 0.0, 1.0, false, 0.5});
  }
  return v;
}

// ZDT1 (convex front f2 = 1 - sqrt(f1)) and ZDT2 (concave, f2 = 1 - f1^2), n variables in [0, 1].
ParetoValue zdt(const std::vector<double>& x, bool concave) {
  double g = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i) g += x[i];
  g = 1.0 + 9.0 * g / static_cast<double>(x.size() - 1);
  const double r = x[0] / g;
  return {{x[0], g * (1.0 - (concave ? r * r : std::sqrt(r)))}, {}, nullptr};
}

BatchFunction batch_of(std::function<ParetoValue(const std::vector<double>&)> f) {
  return [f](const std::vector<std::vector<double>>& points, std::vector<ParetoValue>& values) {
    values.clear();
    for (const auto& p : points) values.push_back(f(p));
    return true;
  };
}

std::vector<std::vector<double>> front_objectives(const ParetoResult& r) {
  std::vector<std::vector<double>> out;
  for (long long e : r.front) out.push_back(r.history[static_cast<std::size_t>(e)].value.objectives);
  return out;
}

ParetoSettings settings(ParetoAlgorithm a, int population, int generations) {
  ParetoSettings s;
  s.algorithm = a;
  s.population = population;
  s.generations = generations;
  s.seed = 7;
  s.reference_point = {1.1, 1.1};
  return s;
}

// The hypervolume of the exact front w.r.t. (1.1, 1.1): 1.21 minus the area
// under the front over [0, 1] (1/3 for ZDT1, 2/3 for ZDT2).
constexpr double kZdt1Hypervolume = 1.21 - 1.0 / 3.0;
constexpr double kZdt2Hypervolume = 1.21 - 2.0 / 3.0;

TEST(Pareto, Nsga2ApproachesTheKnownZdt1Front) {
  const ParetoResult r = pareto_search(unit_box(6), 2, 0, settings(ParetoAlgorithm::nsga2, 40, 120),
                                       batch_of([](const auto& x) { return zdt(x, false); }));
  EXPECT_EQ(r.stop, SearchStop::max_evaluations);
  EXPECT_EQ(r.evaluations(), 40 * 121);
  ASSERT_EQ(r.generations.size(), 121u);
  const double hv = r.generations.back().hypervolume;
  EXPECT_EQ(hv, hypervolume(front_objectives(r), r.reference_point));
  EXPECT_GT(hv, 0.98 * kZdt1Hypervolume) << hv;
  EXPECT_LE(hv, kZdt1Hypervolume + 1e-12);
  EXPECT_GT(hv, r.generations.front().hypervolume);
  EXPECT_GE(r.front.size(), 20u);
  for (const ParetoRecord& rec : r.history) EXPECT_GE(rec.generation, 0);
  EXPECT_EQ(r.history.back().generation, 120);
}

TEST(Pareto, Nsga2ApproachesTheKnownZdt2Front) {
  const ParetoResult r = pareto_search(unit_box(6), 2, 0, settings(ParetoAlgorithm::nsga2, 40, 200),
                                       batch_of([](const auto& x) { return zdt(x, true); }));
  EXPECT_GT(r.generations.back().hypervolume, 0.97 * kZdt2Hypervolume) << r.generations.back().hypervolume;
}

TEST(Pareto, MoeadAndNspsoApproachTheZdt1Front) {
  for (ParetoAlgorithm a : {ParetoAlgorithm::moead, ParetoAlgorithm::nspso}) {
    const ParetoResult r = pareto_search(unit_box(6), 2, 0, settings(a, 40, 300),
                                         batch_of([](const auto& x) { return zdt(x, false); }));
    EXPECT_EQ(r.evaluations(), 40 * 301) << to_string(a);
    EXPECT_GT(r.generations.back().hypervolume, 0.9 * kZdt1Hypervolume)
        << to_string(a) << " " << r.generations.back().hypervolume;
  }
}

TEST(Pareto, RandomSearchKeepsTheNonDominatedSetOfEverythingItDrew) {
  const auto zdt1 = batch_of([](const auto& x) { return zdt(x, false); });
  ParetoSettings s = settings(ParetoAlgorithm::random, 40, 30);
  s.reference_point.clear();  // derived: the same as nsga2's from the same initial population
  const ParetoResult r = pareto_search(unit_box(6), 2, 0, s, zdt1);
  EXPECT_EQ(r.evaluations(), 40 * 31);
  ASSERT_EQ(r.generations.size(), 31u);
  // Its front is the non-dominated set of the whole history (an archive), in history order.
  std::vector<std::vector<double>> all;
  for (const ParetoRecord& rec : r.history) all.push_back(rec.value.objectives);
  std::vector<long long> expected;
  for (std::size_t i : non_dominated(all)) expected.push_back(static_cast<long long>(i));
  EXPECT_EQ(r.front, expected);
  EXPECT_NEAR(r.generations.back().hypervolume, hypervolume(all, r.reference_point), 1e-12);
  for (std::size_t g = 1; g < r.generations.size(); ++g)
    EXPECT_GE(r.generations[g].hypervolume, r.generations[g - 1].hypervolume);  // an archive never loses volume
  // The draws are uniform in the cube and counter-based: the same again, other points than NSGA-II's after generation 0.
  ParetoSettings n = s;
  n.algorithm = ParetoAlgorithm::nsga2;
  const ParetoResult nsga2 = pareto_search(unit_box(6), 2, 0, n, zdt1);
  EXPECT_EQ(r.reference_point, nsga2.reference_point);
  EXPECT_EQ(r.generations[0].hypervolume, nsga2.generations[0].hypervolume);
  for (std::size_t i = 0; i < 40; ++i) EXPECT_EQ(r.history[i].values, nsga2.history[i].values);
  EXPECT_NE(r.history[40].values, nsga2.history[40].values);
  EXPECT_EQ(pareto_search(unit_box(6), 2, 0, s, zdt1).front, r.front);
  // On ZDT1 a search beats blind draws at the same budget.
  EXPECT_GT(nsga2.generations.back().hypervolume, r.generations.back().hypervolume);
}

TEST(Pareto, ConstrainedDominanceKeepsTheFrontFeasible) {
  // min (x0, x1) subject to x0 + x1 >= 1: the front is the segment x0 + x1 = 1,
  // hypervolume 1.21 - 0.5 w.r.t. (1.1, 1.1).
  const auto f = [](const std::vector<double>& x) { return ParetoValue{{x[0], x[1]}, {1.0 - x[0] - x[1]}, nullptr}; };
  const ParetoResult r = pareto_search(unit_box(2), 2, 1, settings(ParetoAlgorithm::nsga2, 40, 100), batch_of(f));
  ASSERT_FALSE(r.front.empty());
  for (long long e : r.front) {
    const ParetoRecord& rec = r.history[static_cast<std::size_t>(e)];
    EXPECT_TRUE(rec.feasible);
    EXPECT_GE(rec.values[0] + rec.values[1], 1.0);
    EXPECT_LT(rec.values[0] + rec.values[1], 1.1);
  }
  bool some_infeasible = false;
  for (const ParetoRecord& rec : r.history) some_infeasible = some_infeasible || (!rec.feasible && rec.violation > 0);
  EXPECT_TRUE(some_infeasible);  // the constraint was active during the search
  EXPECT_GT(r.generations.back().hypervolume, 0.92 * (1.21 - 0.5));  // measured 0.935: the front lies on the constraint
}

TEST(Pareto, TheSameSeedGivesTheSameSearch) {
  const auto run = [](std::uint32_t seed) {
    ParetoSettings s = settings(ParetoAlgorithm::nsga2, 8, 5);
    s.seed = seed;
    return pareto_search(unit_box(3), 2, 0, s, batch_of([](const auto& x) { return zdt(x, false); }));
  };
  const ParetoResult a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.history.size(), b.history.size());
  for (std::size_t i = 0; i < a.history.size(); ++i) EXPECT_EQ(a.history[i].values, b.history[i].values);
  EXPECT_EQ(a.front, b.front);
  EXPECT_NE(a.history[0].values, c.history[0].values);
}

TEST(Pareto, TheDerivedReferencePointComesFromTheInitialPopulation) {
  ParetoSettings s = settings(ParetoAlgorithm::nsga2, 8, 2);
  s.reference_point.clear();
  const ParetoResult r = pareto_search(unit_box(3), 2, 0, s, batch_of([](const auto& x) { return zdt(x, false); }));
  EXPECT_FALSE(r.reference_given);
  ASSERT_EQ(r.reference_point.size(), 2u);
  for (int j = 0; j < 2; ++j) {
    double lo = 1e300, hi = -1e300;
    for (const ParetoRecord& rec : r.history)
      if (rec.generation == 0) {
        lo = std::min(lo, rec.value.objectives[j]);
        hi = std::max(hi, rec.value.objectives[j]);
      }
    EXPECT_DOUBLE_EQ(r.reference_point[j], hi + 0.1 * (hi - lo));
  }
}

TEST(Pareto, HypervolumeAndNonDominatedOnKnownPoints) {
  // A staircase of three points: rectangles 0.8 x 0.2 + 0.5 x 0.4 + 0.1 x 0.3 by hand.
  const std::vector<std::vector<double>> pts = {{0.2, 0.8}, {0.5, 0.4}, {0.9, 0.1}, {0.6, 0.6}, {0.5, 0.4}};
  EXPECT_NEAR(hypervolume(pts, {1.0, 1.0}), 0.39, 1e-12);
  EXPECT_EQ(non_dominated(pts), (std::vector<std::size_t>{0, 1, 2}));  // (0.6, 0.6) dominated, the repeat dropped
  EXPECT_EQ(hypervolume({{1.5, 0.5}}, {1.0, 1.0}), 0.0);  // outside the reference box
}

TEST(Pareto, TheKneeIsFarthestBelowTheLineOfTheExtremes) {
  EXPECT_EQ(knee_index({{0.0, 1.0}, {0.5, 0.5}, {0.2, 0.3}, {1.0, 0.0}}), 2);
  EXPECT_EQ(knee_index({{0.0, 1.0}, {1.0, 0.0}}), 0);  // no point below: closest to the ideal (a tie: the first)
  EXPECT_EQ(knee_index({{3.0, 4.0}}), 0);
  EXPECT_EQ(knee_index({}), -1);
  // Three objectives: the plane through the three extremes, the point (0.2, 0.2, 0.2) below it.
  EXPECT_EQ(knee_index({{0, 1, 1}, {1, 0, 1}, {1, 1, 0}, {0.2, 0.2, 0.2}, {0.6, 0.6, 0.6}}), 3);
}

TEST(Pareto, ACancelKeepsTheLastCompletePopulation) {
  std::atomic<bool> cancel{false};
  ParetoControl control;
  control.cancel = &cancel;
  control.on_record = [&](const ParetoRecord& rec) {
    if (rec.evaluation == 8 * 3 + 2) cancel = true;  // inside generation 3's batch: stops before the next batch
  };
  ParetoSettings s = settings(ParetoAlgorithm::moead, 8, 10);  // moead: one point per batch
  const ParetoResult r = pareto_search(unit_box(3), 2, 0, s, batch_of([](const auto& x) { return zdt(x, false); }), control);
  EXPECT_EQ(r.stop, SearchStop::cancelled);
  EXPECT_EQ(r.evaluations(), 8 * 3 + 3);
  ASSERT_EQ(r.generations.size(), 3u);  // 0, 1, 2
  for (long long e : r.front) EXPECT_LT(r.history[static_cast<std::size_t>(e)].generation, 3);
}

// --- the tune spec -----------------------------------------------------------

// A synthetic plant: the error falls with k1, the torque rises with it (a trade-off).
SimResult synthetic(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double k1 = s.controller.gain("k1")[0], lambda = s.controller.gain("lambda")[0];
  r.metrics.max_error_after_settle = 1.0 / k1 + 0.1 * (lambda - 2.5) * (lambda - 2.5) + 0.01 * s.disturbance.amplitude[0];
  r.metrics.max_torque = 100 * k1 + s.disturbance.amplitude[0];
  r.metrics.success = r.metrics.max_error_after_settle <= s.evaluation.tolerance;
  return r;
}

json synthetic_spec() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 5,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}]
    },
    "controller": "aftc",
    "parameters": [
      {"name": "k1", "low": 0.1, "high": 5, "scale": "log"},
      {"name": "lambda", "low": 0.5, "high": 10},
      {"name": "mu", "low": 0.5, "high": 0.5}
    ],
    "objectives": [
      {"metric": "max_error_after_settle", "aggregate": "quantile", "alpha": 0.5},
      {"metric": "max_torque", "aggregate": "mean"}
    ],
    "constraints": [{"metric": "max_torque", "aggregate": "max", "max": 300}],
    "population": 8,
    "generations": 4,
    "seed": 11,
    "train_samples": 8,
    "validation_samples": 16
  })");
}

TuneOptions synthetic_options(int threads) {
  TuneOptions o;
  o.simulator = synthetic;
  o.threads = threads;
  return o;
}

std::string spec_error(const json& doc) {
  try {
    tune_from_json(doc);
  } catch (const SpecError& e) {
    return e.path();
  }
  return "no error";
}

TEST(ParetoSpec, ReadsAndNormalisesTheMultiObjectiveKeys) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  ASSERT_TRUE(spec.multi_objective());
  EXPECT_EQ(spec.objectives.size(), 2u);
  EXPECT_EQ(spec.pareto.algorithm, ParetoAlgorithm::nsga2);
  EXPECT_EQ(spec.pareto.population, 8);
  EXPECT_EQ(spec.pareto.generations, 4);
  EXPECT_EQ(spec.pareto.seed, 11u);
  EXPECT_EQ(spec.evaluation_budget(), 40);
  const json normal = tune_to_json(spec);
  EXPECT_FALSE(normal.contains("objective"));
  EXPECT_FALSE(normal.contains("xtol_abs"));
  EXPECT_EQ(normal["algorithm"], "nsga2");
  EXPECT_EQ(tune_to_json(tune_from_json(normal)), normal);
  json budget = synthetic_spec();
  budget.erase("generations");
  budget["max_evaluations"] = 50;
  budget["algorithm"] = "nspso";
  EXPECT_EQ(tune_from_json(budget).pareto.generations, 5);  // 50 / 8 - 1
}

TEST(ParetoSpec, ErrorsNameTheirPaths) {
  const auto with = [](const char* key, json value) {
    json d = synthetic_spec();
    d[key] = std::move(value);
    return d;
  };
  EXPECT_EQ(spec_error(with("objective", {{"metric", "max_torque"}})), "/objectives");
  EXPECT_EQ(spec_error(with("objectives", json::parse(R"([{"metric": "max_torque"}])"))), "/objectives");
  EXPECT_EQ(spec_error(with("objectives", json::parse(R"([{"metric": "max_torque"}, {"metric": "nope"}])"))),
            "/objectives/1/metric");
  EXPECT_EQ(spec_error(with("objectives", json::parse(R"([{"metric": "max_torque"}, {"metric": "max_torque"}])"))),
            "/objectives/1");
  EXPECT_EQ(spec_error(with("objectives", json::parse(R"([{"metric": "max_torque"}, {"metric": "max_torque", "colour": 1}])"))),
            "/objectives/1/colour");
  EXPECT_EQ(spec_error(with("algorithm", "LN_BOBYQA")), "/algorithm");
  EXPECT_EQ(spec_error(with("population", 10)), "/population");  // nsga2: a multiple of 4
  EXPECT_EQ(spec_error(with("population", 2)), "/population");
  EXPECT_EQ(spec_error(with("max_evaluations", 100)), "/max_evaluations");  // and generations
  EXPECT_EQ(spec_error(with("xtol_abs", 1e-3)), "/xtol_abs");
  EXPECT_EQ(spec_error(with("robust", json::object())), "/robust");
  EXPECT_EQ(spec_error(with("reference_point", {1.0})), "/reference_point");
  EXPECT_EQ(spec_error(with("reference_point", {1.0, "x"})), "/reference_point/1");
  EXPECT_EQ(spec_error(with("seed", -1)), "/seed");
  json none = synthetic_spec();
  none.erase("objectives");
  EXPECT_EQ(spec_error(none), "/objective");
  json single = synthetic_spec();
  single.erase("objectives");
  single["objective"] = {{"metric", "max_torque"}};
  EXPECT_EQ(spec_error(single), "/population");  // a pagmo key without "objectives"
  json fixed = synthetic_spec();
  fixed["parameters"] = json::parse(R"([{"name": "k1", "low": 1, "high": 1}])");
  EXPECT_EQ(spec_error(fixed), "/parameters");
  json compare = synthetic_spec();
  compare.erase("controller");
  compare["contenders"] = json::parse(R"([{"controller": "aftc", "parameters": [{"name": "k1", "low": 0.1, "high": 1}]},
                                          {"controller": "ctc", "parameters": [{"name": "kp", "low": 0.1, "high": 10}]}])");
  compare.erase("parameters");
  // compare takes "objectives" too (optimizer_compare_pareto_test), with the same errors.
  EXPECT_TRUE(compare_from_json(compare).multi_objective());
  compare["population"] = 10;
  try {
    compare_from_json(compare);
    ADD_FAILURE() << "compare took population 10 for nsga2";
  } catch (const SpecError& e) {
    EXPECT_EQ(e.path(), "/population");
  }
}

// --- tuning on the synthetic plant ---------------------------------------------

std::string without_seconds(const std::string& csv) {
  // The last column is the wall time.
  std::string out;
  std::size_t start = 0;
  while (start < csv.size()) {
    const std::size_t end = csv.find('\n', start);
    const std::string line = csv.substr(start, end - start);
    out += line.substr(0, line.rfind(',')) + "\n";
    start = end + 1;
  }
  return out;
}

TEST(ParetoTune, TheSameFrontForOneAndTwoThreads) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  const ParetoTuneResult a = pareto_tune(spec, synthetic_options(1));
  const ParetoTuneResult b = pareto_tune(spec, synthetic_options(2));
  EXPECT_EQ(without_seconds(pareto_history_csv(a)), without_seconds(pareto_history_csv(b)));
  ASSERT_EQ(a.front.size(), b.front.size());
  for (std::size_t i = 0; i < a.front.size(); ++i) {
    EXPECT_EQ(a.front[i].gains, b.front[i].gains);
    EXPECT_EQ(a.front[i].validation.objectives, b.front[i].validation.objectives);
  }
  EXPECT_EQ(a.knee, b.knee);
  json ja = pareto_tune_result_json(a), jb = pareto_tune_result_json(b);
  EXPECT_EQ(ja["pareto"], jb["pareto"]);
  EXPECT_EQ(ja["hypervolume"], jb["hypervolume"]);
}

TEST(ParetoTune, ValidatesEveryFrontPointOnTheCommonValidationSamples) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  const ParetoTuneResult r = pareto_tune(spec, synthetic_options(2));
  ASSERT_TRUE(r.validated) << r.validation_note;
  EXPECT_EQ(r.search.evaluations(), 40);
  ASSERT_FALSE(r.front.empty());
  EXPECT_EQ(r.simulations, 40 * 8 + static_cast<long long>(r.front.size()) * 16);
  EXPECT_EQ(r.validation_duplicates, 0);
  RunOptions run;
  run.simulator = synthetic;
  for (const ParetoTunePoint& p : r.front) {
    ASSERT_TRUE(p.has_validation);
    EXPECT_EQ(p.validation.samples, 16);
    EXPECT_TRUE(p.train.feasible());
    // A re-run on the validation campaign gives the same figures: the samples are the common ones.
    BatchFigures again;
    ASSERT_TRUE(evaluate_gains(spec, validation_campaign(spec), p.gains, run, again));
    EXPECT_EQ(again.objectives, p.validation.objectives);
    for (std::size_t k = 0; k < 2; ++k) {
      EXPECT_LE(p.validation.objective_intervals[k].lo, p.validation.objectives[k]);
      EXPECT_GE(p.validation.objective_intervals[k].hi, p.validation.objectives[k]);
    }
  }
  // The torque is 100 k1 + a small offset, and the error falls with k1: the
  // front trades them off, so it stays non-dominated on validation too.
  EXPECT_EQ(r.validation_non_dominated, static_cast<long long>(r.front.size()));
  ASSERT_GE(r.knee, 0);

  const json doc = pareto_tune_result_json(r);
  ASSERT_EQ(doc["pareto"].size(), r.front.size());
  const json& point = doc["pareto"][0];
  for (const char* key : {"gains", "train", "validation"}) EXPECT_TRUE(point.contains(key)) << key;
  EXPECT_EQ(point["train"]["objectives"].size(), 2u);
  const json& v = point["validation"];
  for (const char* key : {"objectives", "success_rate", "success_lower_95", "constraints"}) EXPECT_TRUE(v.contains(key)) << key;
  EXPECT_EQ(v["objectives"][0]["interval"], "order_statistics");
  EXPECT_EQ(v["objectives"][1]["interval"], "t");
  EXPECT_EQ(v["objectives"][1]["ci95"].size(), 2u);
  EXPECT_TRUE(v["constraints"][0].contains("holds_with_confidence"));
  EXPECT_EQ(doc["hypervolume"]["per_generation"].size(), 5u);
  EXPECT_EQ(doc["hypervolume"]["reference_point"].size(), 2u);
  EXPECT_EQ(doc["validation"]["non_dominated"], r.validation_non_dominated);
  EXPECT_TRUE(doc["knee"]["rule"].is_string());
  const std::string csv = pareto_history_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "evaluation,generation,k1,lambda,mu,objective0_max_error_after_settle,objective1_max_torque,"
            "constraint0_max_torque,success_rate,feasible,violation,seconds");
}

TEST(ParetoTune, ACancelSkipsTheValidation) {
  const TuneSpec spec = tune_from_json(synthetic_spec());
  std::atomic<bool> cancel{false};
  TuneOptions o = synthetic_options(1);
  o.cancel = &cancel;
  long long seen = 0;
  o.on_pareto_evaluation = [&](const ParetoRecord& rec) {
    seen = rec.evaluation + 1;
    if (rec.generation == 2) cancel = true;
  };
  const ParetoTuneResult r = pareto_tune(spec, o);
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.validated);
  EXPECT_EQ(r.validation_note, "cancelled during the search");
  EXPECT_EQ(r.search.evaluations(), seen);
  EXPECT_LT(r.search.evaluations(), 40);
  EXPECT_FALSE(r.front.empty());  // generation 2's front (its batch had started)
  EXPECT_EQ(pareto_tune_result_json(r)["termination"]["reason"], "cancelled");
}

TEST(ParetoTune, ASmallClosedLoopTuneWithTwoObjectives) {
  // The real simulator on a short faulty run: tracking error against torque.
  const json doc = json::parse(R"({
    "campaign": {
      "scenario": {
        "simulation": {"duration": 1.0, "dt": 0.002},
        "evaluation": {"settle_time": 0.5},
        "faults": [{"actuator": 0, "start": 0.3, "effectiveness": 0.6}]
      },
      "seed": 3,
      "dispersions": [{"path": "/faults/0/effectiveness", "distribution": "uniform", "low": 0.3, "high": 1.0}]
    },
    "controller": "aftc",
    "parameters": [{"name": "k1", "low": 0.02, "high": 3, "scale": "log"}, {"name": "lambda", "low": 0.5, "high": 10, "scale": "log"}],
    "objectives": [{"metric": "max_error_after_settle", "aggregate": "mean"}, {"metric": "max_torque", "aggregate": "max"}],
    "algorithm": "nsga2",
    "population": 8,
    "generations": 2,
    "train_samples": 3,
    "validation_samples": 6
  })");
  const ParetoTuneResult r = pareto_tune(tune_from_json(doc));
  ASSERT_TRUE(r.validated) << r.validation_note;
  EXPECT_EQ(r.search.evaluations(), 24);
  EXPECT_GE(r.front.size(), 2u);  // error and torque conflict
  EXPECT_GT(r.search.generations.back().hypervolume, 0.0);
  for (const ParetoTunePoint& p : r.front) EXPECT_EQ(p.validation.samples, 6);
}

}  // namespace
}  // namespace ftclab
