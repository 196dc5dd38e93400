// ftclab compare with "objectives": each contender's front is the one its
// own Pareto tune gives (the same training and validation samples, the same
// per-point keys), the combined front is exactly the non-dominated set of
// the union of the fronts under constrained dominance (checked against a
// brute-force computation here, on hand-made fronts and on a run), the
// hypervolumes share one reference point, the result is the same for 1 and
// 2 threads, and the spec's errors keep their paths.
#include "optimizer/compare.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <set>
#include <utility>

#include <gtest/gtest.h>

#include "core/util/error.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// A synthetic plant with an error/torque trade-off for two laws: aftc's
// error falls with k1 while its torque rises; ctc's likewise with kp, on
// other scales, so that either law can own parts of the combined front.
SimResult trade_off(const Scenario& s, const SimOptions&) {
  SimResult r;
  const double a = s.disturbance.amplitude[0];
  if (s.controller.type == "aftc") {
    const double k1 = s.controller.gain("k1")[0], lambda = s.controller.gain("lambda")[0];
    r.metrics.max_error_after_settle = 1.0 / k1 + 0.1 * (lambda - 2.5) * (lambda - 2.5) + 0.01 * a;
    r.metrics.max_torque = 100 * k1 + a;
  } else {
    const double kp = s.controller.gain("kp")[0];
    r.metrics.max_error_after_settle = 0.4 + 4.0 / kp + 0.02 * a;
    r.metrics.max_torque = 20 * kp + 2 * a;
  }
  r.metrics.success = r.metrics.max_error_after_settle <= s.evaluation.tolerance;
  return r;
}

json spec_doc() {
  return json::parse(R"({
    "campaign": {
      "scenario": {"simulation": {"duration": 0.01}, "evaluation": {"settle_time": 0.0}},
      "seed": 5,
      "dispersions": [{"path": "/disturbance/amplitude/0", "distribution": "uniform", "low": 0, "high": 0.5}]
    },
    "contenders": [
      {"controller": "aftc", "parameters": [{"name": "k1", "low": 0.1, "high": 5, "scale": "log"},
                                            {"name": "lambda", "low": 2, "high": 3}]},
      {"controller": "ctc", "parameters": [{"name": "kp", "low": 0.2, "high": 50, "scale": "log"}]}
    ],
    "objectives": [
      {"metric": "max_error_after_settle", "aggregate": "quantile", "alpha": 0.5},
      {"metric": "max_torque", "aggregate": "mean"}
    ],
    "constraints": [{"metric": "max_torque", "aggregate": "max", "max": 300}],
    "population": 8,
    "generations": 3,
    "seed": 11,
    "train_samples": 8,
    "validation_samples": 16
  })");
}

CompareOptions options(int threads) {
  CompareOptions o;
  o.simulator = trade_off;
  o.threads = threads;
  return o;
}

// Constrained dominance written out: feasible beats infeasible, the smaller
// violation beats the larger, and among feasible points Pareto dominance.
struct Candidate {
  std::vector<double> objectives;
  bool feasible;
  double violation;
};

bool dominates(const Candidate& a, const Candidate& b) {
  if (a.feasible != b.feasible) return a.feasible;
  if (!a.feasible) return a.violation < b.violation;
  bool better = false;
  for (std::size_t j = 0; j < a.objectives.size(); ++j) {
    if (a.objectives[j] > b.objectives[j]) return false;
    better = better || a.objectives[j] < b.objectives[j];
  }
  return better;
}

// The non-dominated (contender, point) pairs of the union, the first of equal ones.
std::set<std::pair<std::size_t, std::size_t>> brute_force_front(const std::vector<std::vector<Candidate>>& fronts) {
  std::vector<std::pair<std::size_t, std::size_t>> ids;
  std::vector<Candidate> all;
  for (std::size_t k = 0; k < fronts.size(); ++k)
    for (std::size_t i = 0; i < fronts[k].size(); ++i) {
      ids.emplace_back(k, i);
      all.push_back(fronts[k][i]);
    }
  std::set<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < all.size(); ++i) {
    bool kept = true;
    for (std::size_t e = 0; e < all.size() && kept; ++e) {
      const bool equal = all[e].feasible == all[i].feasible &&
                         (all[e].feasible ? all[e].objectives == all[i].objectives : all[e].violation == all[i].violation);
      kept = !(dominates(all[e], all[i]) || (e < i && equal));
    }
    if (kept) out.insert(ids[i]);
  }
  return out;
}

std::vector<std::vector<Candidate>> candidates_of(const std::vector<ParetoTuneResult>& fronts) {
  std::vector<std::vector<Candidate>> out;
  for (const ParetoTuneResult& f : fronts) {
    out.emplace_back();
    for (const ParetoTunePoint& p : f.front) {
      const ParetoRecord& rec = f.search.history.at(static_cast<std::size_t>(p.evaluation));
      out.back().push_back({p.train.objectives, rec.feasible, rec.violation});
    }
  }
  return out;
}

std::set<std::pair<std::size_t, std::size_t>> as_set(const CombinedFront& c) {
  std::set<std::pair<std::size_t, std::size_t>> out;
  for (const CombinedPoint& q : c.points) out.emplace(q.contender, q.point);
  return out;
}

// A front of hand-made points (training objectives, feasibility, violation).
ParetoTuneResult hand_front(const std::string& controller, const std::vector<Candidate>& points) {
  ParetoTuneResult f;
  f.spec.controller = controller;
  for (std::size_t i = 0; i < points.size(); ++i) {
    ParetoRecord rec;
    rec.evaluation = static_cast<long long>(i);
    rec.value.objectives = points[i].objectives;
    rec.feasible = points[i].feasible;
    rec.violation = points[i].violation;
    f.search.history.push_back(rec);
    ParetoTunePoint p;
    p.evaluation = static_cast<long long>(i);
    p.train.objectives = points[i].objectives;
    f.front.push_back(p);
  }
  return f;
}

TEST(ComparePareto, TheCombinedFrontOfHandMadeFrontsIsTheirNonDominatedUnion) {
  const std::vector<std::vector<Candidate>> points = {
      {{{1, 5}, true, 0}, {{2, 3}, true, 0}, {{4, 1}, true, 0}},
      {{{1.5, 4}, true, 0}, {{2, 3}, true, 0}, {{3, 3.5}, true, 0}, {{5, 0.5}, true, 0}},
      {{{0.1, 0.1}, false, 2.0}},  // infeasible: dominated by every feasible point
  };
  std::vector<ParetoTuneResult> fronts;
  for (std::size_t k = 0; k < points.size(); ++k) fronts.push_back(hand_front("c" + std::to_string(k), points[k]));
  const CombinedFront c = combine_fronts(fronts);
  // (2, 3) twice: the first contender's is kept; (3, 3.5) is dominated by (2, 3).
  const std::set<std::pair<std::size_t, std::size_t>> expected = {{0, 0}, {0, 1}, {0, 2}, {1, 0}, {1, 3}};
  EXPECT_EQ(as_set(c), expected);
  EXPECT_EQ(as_set(c), brute_force_front(points));
  // The derived reference point: the worst feasible values plus 10% of their range.
  ASSERT_EQ(c.reference_point.size(), 2u);
  EXPECT_DOUBLE_EQ(c.reference_point[0], 5 + 0.1 * 4);
  EXPECT_DOUBLE_EQ(c.reference_point[1], 5 + 0.1 * 4.5);
  EXPECT_DOUBLE_EQ(c.hypervolume[2], 0.0);
  EXPECT_GT(c.combined_hypervolume, std::max(c.hypervolume[0], c.hypervolume[1]));
  // Only infeasible points: the least violating ones.
  const std::vector<std::vector<Candidate>> infeasible = {{{{1, 1}, false, 3.0}}, {{{9, 9}, false, 1.0}}};
  std::vector<ParetoTuneResult> bad = {hand_front("a", infeasible[0]), hand_front("b", infeasible[1])};
  EXPECT_EQ(as_set(combine_fronts(bad)), brute_force_front(infeasible));
  EXPECT_EQ(as_set(combine_fronts(bad)), (std::set<std::pair<std::size_t, std::size_t>>{{1, 0}}));
}

TEST(ComparePareto, EachFrontIsItsOwnTunesAndTheCombinedFrontIsTheirNonDominatedUnion) {
  const CompareSpec spec = compare_from_json(spec_doc());
  ASSERT_TRUE(spec.multi_objective());
  const CompareResult r = compare(spec, options(2));
  ASSERT_EQ(r.fronts.size(), 2u);
  EXPECT_TRUE(r.contenders.empty());
  EXPECT_FALSE(r.cancelled);
  const json doc = compare_result_json(r);
  for (std::size_t k = 0; k < 2; ++k) {
    // The same front, training and validation figures as a tune of that contender alone.
    TuneOptions t;
    t.simulator = trade_off;
    t.threads = 1;
    const ParetoTuneResult alone = pareto_tune(spec.contenders[k], t);
    const json own = pareto_tune_result_json(alone);
    EXPECT_EQ(doc["contenders"][k]["pareto"], own["pareto"]) << k;
    EXPECT_EQ(doc["contenders"][k]["controller"], spec.contenders[k].controller);
    ASSERT_TRUE(r.fronts[k].validated);
  }
  const std::set<std::pair<std::size_t, std::size_t>> expected = brute_force_front(candidates_of(r.fronts));
  EXPECT_EQ(as_set(r.combined), expected);
  // Both laws own part of it on this plant (otherwise the test would not test the union).
  std::set<std::size_t> owners;
  for (const CombinedPoint& q : r.combined.points) owners.insert(q.contender);
  EXPECT_EQ(owners.size(), 2u);

  const json& combined = doc["combined"];
  ASSERT_EQ(combined["points"].size(), r.combined.points.size());
  for (std::size_t i = 0; i < r.combined.points.size(); ++i) {
    const CombinedPoint& q = r.combined.points[i];
    const json& p = combined["points"][i];
    EXPECT_EQ(p["contender"], spec.contenders[q.contender].controller);
    EXPECT_EQ(p["contender_index"], q.contender);
    EXPECT_EQ(p["point"], q.point);
    EXPECT_EQ(p["evaluation"], doc["contenders"][q.contender]["pareto"][q.point]["evaluation"]);
    EXPECT_EQ(p["gains"], doc["contenders"][q.contender]["pareto"][q.point]["gains"]);
  }
  // One reference point for all, and each hypervolume is its front's w.r.t. it.
  ASSERT_EQ(r.combined.reference_point.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    std::vector<std::vector<double>> own;
    for (const ParetoTunePoint& p : r.fronts[k].front)
      if (r.fronts[k].search.history[static_cast<std::size_t>(p.evaluation)].feasible) own.push_back(p.train.objectives);
    EXPECT_DOUBLE_EQ(r.combined.hypervolume[k], hypervolume(own, r.combined.reference_point));
    EXPECT_LE(r.combined.hypervolume[k], r.combined.combined_hypervolume);
  }
  // On validation: a point is kept when no point of the union dominates it there.
  ASSERT_TRUE(r.combined.validated);
  for (std::size_t k = 0; k < 2; ++k)
    for (std::size_t i = 0; i < r.fronts[k].front.size(); ++i) {
      bool dominated = false;
      for (const ParetoTuneResult& f : r.fronts)
        for (const ParetoTunePoint& o : f.front)
          dominated = dominated || dominates({o.validation.objectives, true, 0},
                                             {r.fronts[k].front[i].validation.objectives, true, 0});
      EXPECT_EQ(r.combined.non_dominated_on_validation[k][i], !dominated) << k << " " << i;
    }
  EXPECT_EQ(r.verdicts().size(), 2u);
  EXPECT_TRUE(doc["paired"].empty());
  EXPECT_EQ(doc["evaluations"], 2 * 32);
  // The one history: every evaluation of both contenders, without the gains.
  const std::string csv = compare_history_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "contender,evaluation,generation,objective0_max_error_after_settle,objective1_max_torque,"
            "constraint0_max_torque,success_rate,feasible,violation,seconds");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 2 * 32);
}

void erase_times(json& j) {
  if (j.is_object()) {
    j.erase("wall_s");
    j.erase("seconds");
    for (auto& [key, value] : j.items()) erase_times(value);
  } else if (j.is_array()) {
    for (json& v : j) erase_times(v);
  }
}

TEST(ComparePareto, OneAndTwoThreadsGiveTheSameResult) {
  const CompareSpec spec = compare_from_json(spec_doc());
  const CompareResult a = compare(spec, options(1)), b = compare(spec, options(2));
  json one = compare_result_json(a), two = compare_result_json(b);
  erase_times(one);
  erase_times(two);
  EXPECT_EQ(one.dump(), two.dump());
  std::string ha = compare_history_csv(a), hb = compare_history_csv(b);
  // The last column is the wall time.
  const auto cut = [](const std::string& csv) {
    std::string out;
    for (std::size_t s = 0, e; s < csv.size(); s = e + 1) {
      e = csv.find('\n', s);
      const std::string line = csv.substr(s, e - s);
      out += line.substr(0, line.rfind(',')) + "\n";
    }
    return out;
  };
  EXPECT_EQ(cut(ha), cut(hb));
}

TEST(ComparePareto, ACancelKeepsTheFrontsThatFinished) {
  const CompareSpec spec = compare_from_json(spec_doc());
  std::atomic<bool> cancel{false};
  CompareOptions o = options(1);
  o.cancel = &cancel;
  o.on_pareto_evaluation = [&](std::size_t contender, const ParetoRecord& rec) {
    if (contender == 1 && rec.evaluation >= 10) cancel = true;
  };
  const CompareResult r = compare(spec, o);
  EXPECT_TRUE(r.cancelled);
  ASSERT_EQ(r.fronts.size(), 2u);
  EXPECT_TRUE(r.fronts[0].validated);
  EXPECT_FALSE(r.fronts[1].validated);
  EXPECT_FALSE(r.combined.validated);
  EXPECT_EQ(as_set(r.combined), brute_force_front(candidates_of(r.fronts)));
}

std::string error_path(const json& doc) {
  try {
    compare_from_json(doc);
  } catch (const SpecError& e) {
    return e.path();
  }
  return "<no error>";
}

TEST(ComparePareto, TheSpecKeepsItsPaths) {
  const CompareSpec spec = compare_from_json(spec_doc());
  for (const TuneSpec& t : spec.contenders) {
    EXPECT_EQ(t.objectives.size(), 2u);
    EXPECT_EQ(t.pareto.population, 8);
    EXPECT_EQ(t.pareto.generations, 3);
  }
  const json normal = compare_to_json(spec);
  EXPECT_EQ(normal["objectives"].size(), 2u);
  EXPECT_EQ(compare_to_json(compare_from_json(normal)), normal);
  const auto with = [](const char* pointer, json value) {
    json d = spec_doc();
    d[json::json_pointer(pointer)] = std::move(value);
    return d;
  };
  EXPECT_EQ(error_path(with("/population", 10)), "/population");
  EXPECT_EQ(error_path(with("/objectives/1/metric", "nope")), "/objectives/1/metric");
  EXPECT_EQ(error_path(with("/xtol_abs", 1e-3)), "/xtol_abs");
  EXPECT_EQ(error_path(with("/contenders/1/parameters/0/name", "nope")), "/contenders/1/parameters/0/name");
  EXPECT_EQ(error_path(with("/objective", json{{"metric", "max_torque"}})), "/objectives");
  json fixed = spec_doc();
  fixed["contenders"][1]["parameters"][0]["low"] = 0.5;  // no free parameter
  fixed["contenders"][1]["parameters"][0]["high"] = 0.5;
  EXPECT_EQ(error_path(fixed), "/contenders/1/parameters");
}

}  // namespace
}  // namespace ftclab
