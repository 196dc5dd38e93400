#include "optimizer/compare_pareto.hpp"

#include <cstdio>

#include "core/util/json_number.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

const ParetoRecord& record_of(const ParetoTuneResult& f, const ParetoTunePoint& p) {
  return f.search.history.at(static_cast<std::size_t>(p.evaluation));
}

json values_json(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(finite_or_null(v));
  return out;
}

// Four significant digits: a sentence, not a data file (result.json has every digit).
std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

CombinedFront combine_fronts(const std::vector<ParetoTuneResult>& fronts) {
  CombinedFront c;
  std::vector<CombinedPoint> all;
  std::vector<std::vector<double>> keys, feasible;
  for (std::size_t k = 0; k < fronts.size(); ++k)
    for (std::size_t i = 0; i < fronts[k].front.size(); ++i) {
      const ParetoTunePoint& p = fronts[k].front[i];
      const ParetoRecord& rec = record_of(fronts[k], p);
      all.push_back({k, i});
      keys.push_back(constrained_dominance_point(p.train.objectives, rec.feasible, rec.violation));
      if (rec.feasible) feasible.push_back(p.train.objectives);
    }
  for (std::size_t j : non_dominated(keys)) c.points.push_back(all[j]);

  // One reference point for every front (they share the spec's settings).
  const std::vector<double>& given = fronts.empty() ? std::vector<double>{} : fronts[0].spec.pareto.reference_point;
  c.reference_given = !given.empty();
  c.reference_point = c.reference_given ? given : derived_reference_point(feasible);
  const auto hv = [&c](const std::vector<std::vector<double>>& points) {
    return c.reference_point.empty() ? 0.0 : hypervolume(points, c.reference_point);
  };
  for (const ParetoTuneResult& f : fronts) {
    std::vector<std::vector<double>> own;
    for (const ParetoTunePoint& p : f.front)
      if (record_of(f, p).feasible) own.push_back(p.train.objectives);
    c.hypervolume.push_back(hv(own));
  }
  std::vector<std::vector<double>> combined;
  for (const CombinedPoint& q : c.points) {
    const ParetoTuneResult& f = fronts[q.contender];
    const ParetoTunePoint& p = f.front[q.point];
    if (record_of(f, p).feasible) combined.push_back(p.train.objectives);
  }
  c.combined_hypervolume = hv(combined);

  // On validation: every front point of the union against every other.
  c.validated = !fronts.empty();
  for (const ParetoTuneResult& f : fronts) c.validated = c.validated && f.validated;
  if (c.validated) {
    std::vector<std::vector<double>> objectives;
    for (const ParetoTuneResult& f : fronts)
      for (const ParetoTunePoint& p : f.front) objectives.push_back(p.validation.objectives);
    std::vector<bool> kept(objectives.size(), false);
    for (std::size_t j : non_dominated(objectives)) kept[j] = true;
    // non_dominated keeps the first of equal points; an equal later one is not dominated either.
    for (std::size_t j = 0; j < objectives.size(); ++j)
      for (std::size_t e = 0; e < j && !kept[j]; ++e) kept[j] = kept[e] && objectives[e] == objectives[j];
    std::size_t at = 0;
    for (const ParetoTuneResult& f : fronts) {
      c.non_dominated_on_validation.emplace_back();
      for (std::size_t i = 0; i < f.front.size(); ++i) c.non_dominated_on_validation.back().push_back(kept[at++]);
    }
  }
  return c;
}

json combined_front_json(const std::vector<ParetoTuneResult>& fronts, const CombinedFront& c) {
  json points = json::array();
  for (const CombinedPoint& q : c.points) {
    const ParetoTuneResult& f = fronts[q.contender];
    const ParetoTunePoint& p = f.front[q.point];
    points.push_back({{"contender", f.spec.controller},
                      {"contender_index", q.contender},
                      {"point", q.point},
                      {"evaluation", p.evaluation},
                      {"gains", gains_json(f.spec, p.gains)},
                      {"objectives", values_json(p.train.objectives)},
                      {"validation", p.has_validation ? values_json(p.validation.objectives) : json(nullptr)},
                      {"feasible", record_of(f, p).feasible},
                      {"non_dominated_on_validation",
                       c.validated ? json(bool(c.non_dominated_on_validation[q.contender][q.point])) : json(nullptr)}});
  }
  json per_contender = json::array();
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    long long mine = 0, kept = 0;
    for (const CombinedPoint& q : c.points) mine += q.contender == k ? 1 : 0;
    if (c.validated)
      for (bool b : c.non_dominated_on_validation[k]) kept += b ? 1 : 0;
    per_contender.push_back({{"controller", fronts[k].spec.controller},
                             {"front_points", fronts[k].front.size()},
                             {"combined_points", mine},
                             {"hypervolume", c.hypervolume[k]},
                             {"non_dominated_on_validation", c.validated ? json(kept) : json(nullptr)}});
  }
  return {{"on", "train"},
          {"rule", "the non-dominated set of the union of the contenders' fronts: constrained dominance (feasibility "
                   "first, then the smaller violation, then Pareto dominance) on the training objectives"},
          {"reference_point", c.reference_point.empty() ? json(nullptr) : json(c.reference_point)},
          {"reference", c.reference_given ? "given" : "derived"},
          {"reference_rule", c.reference_given ? std::string("the spec's reference_point")
                                               : "per objective, the worst value among the feasible points of every "
                                                 "contender's front plus 10% of their range (of max(|worst|, 1) when "
                                                 "the range is 0)"},
          {"hypervolume", c.combined_hypervolume},
          {"validated", c.validated},
          {"points", points},
          {"per_contender", per_contender}};
}

json pareto_contender_json(const ParetoTuneResult& f) {
  const json doc = pareto_tune_result_json(f);
  return {{"controller", f.spec.controller},
          {"algorithm", doc["algorithm"]},
          {"evaluations", doc["evaluations"]},
          {"generations", doc["generations"]},
          {"simulations", doc["simulations"]},
          {"termination", doc["termination"]},
          {"pareto", doc["pareto"]},
          {"knee", doc["knee"]},
          {"hypervolume", doc["hypervolume"]},
          {"validation", doc["validation"]},
          {"wall_s", doc["wall_s"]}};
}

std::vector<std::string> combined_front_verdicts(const std::vector<ParetoTuneResult>& fronts, const CombinedFront& c) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    long long mine = 0, kept = 0;
    for (const CombinedPoint& q : c.points) mine += q.contender == k ? 1 : 0;
    std::string s = fronts[k].spec.controller + ": " + std::to_string(mine) + " of the " +
                    std::to_string(c.points.size()) + " points of the combined front (training), hypervolume " +
                    short_number(c.hypervolume[k]) + " of the combined " + short_number(c.combined_hypervolume);
    if (c.validated) {
      for (bool b : c.non_dominated_on_validation[k]) kept += b ? 1 : 0;
      s += "; on validation " + std::to_string(kept) + " of its " + std::to_string(fronts[k].front.size()) +
           " front points are dominated by no point of any contender";
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace ftclab
