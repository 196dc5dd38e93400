#include "core/montecarlo/results.hpp"
#include "core/util/json_text.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numeric>

#include "core/controllers/registry.hpp"
#include "core/montecarlo/dispersion.hpp"
#include "core/montecarlo/sampling.hpp"
#include "core/montecarlo/sobol.hpp"
#include "core/montecarlo/statistics.hpp"
#include "core/sim/metrics.hpp"
#include "core/util/atomic_file.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json interval(const Interval& i) { return json::array({num(i.lo), num(i.hi)}); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::size_t metric_index(const std::string& name) {
  const auto& names = metric_names();
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

// The estimate columns of a campaign: the union of its controllers' estimates,
// in the order of the controllers and of each description.
std::vector<std::string> estimate_columns(const CampaignSpec& spec) {
  std::vector<std::string> out;
  for (const Contender& c : spec.controllers)
    for (const EstimateDescription& e : controller_description(c.type).estimates)
      if (std::find(out.begin(), out.end(), e.metric) == out.end()) out.push_back(e.metric);
  return out;
}

json describe_json(const Describe& d) {
  return {{"count", d.count}, {"nan", d.nan_count}, {"mean", num(d.mean)}, {"std", num(d.std)},
          {"min", num(d.min)}, {"p05", num(d.p05)},    {"p50", num(d.p50)},   {"p90", num(d.p90)},
          {"p95", num(d.p95)}, {"p99", num(d.p99)},    {"max", num(d.max)},   {"cvar95", num(d.cvar95)}};
}

json mean_interval_json(const MeanInterval& m) {
  return {{"n", m.n}, {"mean_difference", num(m.mean)}, {"ci95", interval(m.ci95)}};
}

// One axis of the heat map: the bins a draw falls in.
struct Axis {
  std::string path;
  std::size_t dispersion = 0;
  int bins = 12;
  bool choice = false, log = false;
  double lo = 0, hi = 1;
  int bin(double code, const Dispersion& d) const {
    if (choice) return static_cast<int>(code);
    return bin_index(draw_number(d, code), lo, hi, bins, log);
  }
  json to_json(const Dispersion& d) const {
    json j = {{"path", path}, {"bins", bins}};
    if (choice) {
      j["scale"] = "choice";
      j["values"] = d.values;
      return j;
    }
    j["scale"] = log ? "log" : "linear";
    json edges = json::array();
    for (int k = 0; k <= bins; ++k) {
      const double t = static_cast<double>(k) / bins;
      edges.push_back(log ? std::exp(std::log(lo) + t * (std::log(hi) - std::log(lo))) : lo + t * (hi - lo));
    }
    j["edges"] = edges;
    return j;
  }
};

// Bounded supports give fixed edges; an open end of a normal takes the
// observed extreme over all finished samples.
Axis make_axis(const CampaignResult& r, const std::string& path) {
  const auto& ds = r.spec.dispersions;
  Axis a;
  a.path = path;
  a.dispersion = static_cast<std::size_t>(
      std::find_if(ds.begin(), ds.end(), [&](const Dispersion& d) { return d.path == path; }) - ds.begin());
  const Dispersion& d = ds.at(a.dispersion);
  a.bins = r.spec.robustness_map.bins;
  if (d.distribution == Distribution::choice) {
    a.choice = true;
    a.bins = static_cast<int>(d.values.size());
    return a;
  }
  a.log = d.distribution == Distribution::loguniform;
  a.lo = d.low;
  a.hi = d.high;
  if (std::isinf(a.lo) || std::isinf(a.hi)) {
    double mn = INFINITY, mx = -INFINITY;
    for (const SampleOutcome& s : r.samples) {
      mn = std::min(mn, s.codes[a.dispersion]);
      mx = std::max(mx, s.codes[a.dispersion]);
    }
    if (std::isinf(a.lo)) a.lo = std::isfinite(mn) ? mn : d.mean - d.std;
    if (std::isinf(a.hi)) a.hi = std::isfinite(mx) ? mx : d.mean + d.std;
    if (!(a.hi > a.lo)) a.hi = a.lo + d.std;
  }
  return a;
}

// Diverged runs (error NaN) are the worst; ties by sample index.
bool worse(double ea, long long ia, double eb, long long ib) {
  const bool na = std::isnan(ea), nb = std::isnan(eb);
  if (na != nb) return na;
  if (!na && ea != eb) return ea > eb;
  return ia < ib;
}

json controller_summary(const CampaignResult& r, std::size_t c) {
  const CampaignSpec& spec = r.spec;
  const auto& names = metric_names();
  std::vector<const SampleOutcome*> ok;
  for (const SampleOutcome& s : r.samples)
    if (s.runs[c].ok()) ok.push_back(&s);
  const auto n_ok = static_cast<long long>(ok.size());

  long long successes = 0, diverged = 0;
  for (const SampleOutcome* s : ok) {
    successes += s->runs[c].succeeded() ? 1 : 0;
    diverged += s->runs[c].metrics.diverged ? 1 : 0;
  }
  json j;
  j["runs"] = r.samples.size();
  j["errors"] = static_cast<long long>(r.samples.size()) - n_ok;
  j["diverged"] = diverged;
  j["successes"] = successes;
  // Over every run (RunRecord::succeeded).
  const auto runs = static_cast<long long>(r.samples.size());
  j["success_rate"] = runs > 0 ? num(static_cast<double>(successes) / static_cast<double>(runs)) : json(nullptr);
  j["success_ci95"] = interval(wilson_interval(successes, runs));

  const auto& estimates = controller_description(spec.controllers[c].type).estimates;
  std::vector<std::vector<double>> columns(names.size() + estimates.size(), std::vector<double>(ok.size()));
  for (std::size_t k = 0; k < ok.size(); ++k) {
    const Metrics& m = ok[k]->runs[c].metrics;
    for (std::size_t i = 0; i < names.size(); ++i) columns[i][k] = metric_value(m, i);
    for (std::size_t i = 0; i < estimates.size(); ++i) columns[names.size() + i][k] = metric_value(m, estimates[i].metric);
  }
  json metrics = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) metrics[names[i]] = describe_json(describe(columns[i]));
  for (std::size_t i = 0; i < estimates.size(); ++i)
    metrics[estimates[i].metric] = describe_json(describe(columns[names.size() + i]));
  j["metrics"] = metrics;

  const std::size_t err = metric_index("max_error_after_settle");
  std::vector<std::size_t> order(ok.size());
  std::iota(order.begin(), order.end(), 0);
  const std::size_t n_worst = std::min<std::size_t>(10, order.size());
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n_worst), order.end(),
                    [&](std::size_t a, std::size_t b) {
                      return worse(columns[err][a], ok[a]->index, columns[err][b], ok[b]->index);
                    });
  json worst = json::array();
  for (std::size_t k = 0; k < n_worst; ++k) {
    const SampleOutcome& s = *ok[order[k]];
    const Metrics& m = s.runs[c].metrics;
    worst.push_back({{"sample", s.index},
                     {"max_error_after_settle", num(m.max_error_after_settle)},
                     {"diverged", m.diverged},
                     {"success", m.success},
                     {"values", sample_values_json(spec, s)}});
  }
  j["worst"] = worst;

  json sensitivity = json::object();
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d) {
    const Dispersion& disp = spec.dispersions[d];
    if (!is_random(disp)) continue;
    std::vector<double> x(ok.size());
    for (std::size_t k = 0; k < ok.size(); ++k) x[k] = draw_number(disp, ok[k]->codes[d]);
    json row = json::object();
    for (const std::string& metric : sensitivity_metrics()) row[metric] = num(spearman(x, columns[metric_index(metric)]));
    sensitivity[disp.path] = row;
  }
  j["sensitivity"] = sensitivity;

  if (spec.robustness_map.x.empty()) {
    j["robustness_map"] = nullptr;
  } else {
    const Axis ax = make_axis(r, spec.robustness_map.x), ay = make_axis(r, spec.robustness_map.y);
    const Dispersion& dx = spec.dispersions[ax.dispersion];
    const Dispersion& dy = spec.dispersions[ay.dispersion];
    std::vector<long long> count(static_cast<std::size_t>(ax.bins * ay.bins), 0), succ(count.size(), 0);
    for (const SampleOutcome& s : r.samples) {  // every run: an errored one is a failure in its cell
      const auto cell = static_cast<std::size_t>(ax.bin(s.codes[ax.dispersion], dx) * ay.bins +
                                                 ay.bin(s.codes[ay.dispersion], dy));
      ++count[cell];
      succ[cell] += s.runs[c].succeeded() ? 1 : 0;
    }
    json bins = json::array();
    for (int i = 0; i < ax.bins; ++i) {
      json column = json::array();
      for (int k = 0; k < ay.bins; ++k) {
        const auto cell = static_cast<std::size_t>(i * ay.bins + k);
        column.push_back({{"count", count[cell]},
                          {"successes", succ[cell]},
                          {"rate", count[cell] > 0 ? num(static_cast<double>(succ[cell]) / count[cell]) : json(nullptr)}});
      }
      bins.push_back(column);
    }
    j["robustness_map"] = {{"x", ax.to_json(dx)}, {"y", ay.to_json(dy)}, {"bins", bins}};
  }
  return j;
}

json paired_summary(const CampaignResult& r, std::size_t a, std::size_t b) {
  std::vector<double> ea, eb;
  std::vector<bool> sa, sb;
  // Every sample: a run with an error has no error to compare (NaN, as a
  // diverged run's: the other is better) and is no success.
  const auto error_of = [](const RunRecord& rec) { return rec.ok() ? rec.metrics.max_error_after_settle : Metrics::kNaN; };
  for (const SampleOutcome& s : r.samples) {
    const RunRecord &ra = s.runs[a], &rb = s.runs[b];
    ea.push_back(error_of(ra));
    eb.push_back(error_of(rb));
    sa.push_back(ra.succeeded());
    sb.push_back(rb.succeeded());
  }
  const PairedComparison p = compare_paired(ea, eb, sa, sb);
  json err = mean_interval_json(p.error_difference);
  err["a_better"] = num(p.a_better_error);
  err["b_better"] = num(p.b_better_error);
  err["ties"] = num(p.tie_error);
  json succ = mean_interval_json(p.success_difference);
  succ["a_only"] = num(p.a_only_success);
  succ["b_only"] = num(p.b_only_success);
  succ["both"] = num(p.both_success);
  succ["neither"] = num(p.neither_success);
  return {{"a", r.spec.controllers[a].name},
          {"b", r.spec.controllers[b].name},
          {"common_samples", p.common},
          {"max_error_after_settle", err},
          {"success", succ}};
}

// sobol.<metric> of one controller: each metric's indices over the base rows
// whose D + 2 runs all finished without error and with a finite value (a
// diverged run's error is NaN: its row is left out, and counted).
json sobol_summary(const CampaignResult& r, std::size_t c) {
  const CampaignSpec& spec = r.spec;
  const std::vector<int> columns = sobol_columns(spec);
  const int blocks = sobol_blocks(static_cast<int>(columns.size()));
  const long long n = spec.sensitivity.base_samples;
  std::vector<const RunRecord*> run(static_cast<std::size_t>(n * blocks), nullptr);  // by sample index
  for (const SampleOutcome& s : r.samples)
    if (s.index >= 0 && s.index < n * blocks) run[static_cast<std::size_t>(s.index)] = &s.runs[c];
  json out = json::object();
  for (const std::string& metric : sensitivity_metrics()) {
    const std::size_t m = metric_index(metric);
    std::vector<double> fa, fb;
    std::vector<std::vector<double>> fab(columns.size());
    long long left_out = 0;
    for (long long k = 0; k < n; ++k) {
      std::vector<double> y(static_cast<std::size_t>(blocks));
      bool usable = true;
      for (int b = 0; b < blocks && usable; ++b) {
        const RunRecord* rec = run[static_cast<std::size_t>(k * blocks + b)];
        if (!rec) {
          usable = false;
        } else if (metric == "success") {  // an errored run is a failure, not a missing value
          y[b] = rec->succeeded() ? 1.0 : 0.0;
        } else {
          usable = rec->ok() && std::isfinite(y[b] = metric_value(rec->metrics, m));
        }
      }
      if (!usable) {
        ++left_out;
        continue;
      }
      fa.push_back(y[kSobolBlockA]);
      fb.push_back(y[kSobolBlockB]);
      for (std::size_t i = 0; i < columns.size(); ++i) fab[i].push_back(y[2 + i]);
    }
    json j = json::object();
    j["rows"] = static_cast<long long>(fa.size());
    j["rows_left_out"] = left_out;
    if (fa.size() < 2) {
      j["variance"] = nullptr;
      j["sum_first"] = nullptr;
      j["sum_first_ci95"] = json::array({nullptr, nullptr});
      for (int d : columns)
        j[spec.dispersions[static_cast<std::size_t>(d)].path] = {
            {"first", nullptr}, {"first_ci95", {nullptr, nullptr}}, {"total", nullptr}, {"total_ci95", {nullptr, nullptr}}};
      out[metric] = j;
      continue;
    }
    const SobolIndices s = sobol_indices(fa, fb, fab, spec.sensitivity.bootstrap, spec.seed);
    j["variance"] = num(s.variance);
    j["sum_first"] = num(s.sum_first);
    j["sum_first_ci95"] = interval(s.sum_first_ci95);
    for (std::size_t i = 0; i < columns.size(); ++i)
      j[spec.dispersions[static_cast<std::size_t>(columns[i])].path] = {{"first", num(s.index[i].first)},
                                                                        {"first_ci95", interval(s.index[i].first_ci95)},
                                                                        {"total", num(s.index[i].total)},
                                                                        {"total_ci95", interval(s.index[i].total_ci95)}};
    out[metric] = j;
  }
  return out;
}

}  // namespace

json reliability_summary(const CampaignSpec& spec, const ControllerReliability& r) {
  const ReliabilityEstimate& e = r.estimate;
  const double p = e.failure_probability;
  json j = {{"method", to_string(spec.estimator.method)},
            {"failure_probability", p},
            {"cov", num(e.cov)},
            {"ci95", interval(e.ci95)},
            {"simulations", e.simulations},
            {"termination", to_string(e.termination)},
            {"limit_state", {{"metric", spec.limit_state.metric}, {"threshold", spec.limit_state.threshold}}},
            // What plain Monte Carlo would need for the same cov: (1 - p) / (p cov^2).
            {"monte_carlo_equivalent_simulations", p > 0 && std::isfinite(e.cov) && e.cov > 0 ? num((1 - p) / (p * e.cov * e.cov)) : json(nullptr)}};
  if (spec.estimator.method == EstimatorMethod::subset) {
    json levels = json::array();
    for (const SubsetLevel& l : e.levels)
      levels.push_back({{"threshold", num(l.threshold)}, {"samples", l.samples}, {"failures", l.failures},
                        {"acceptance_rate", num(l.acceptance_rate)}, {"conditional_probability", num(l.conditional_probability)},
                        {"gamma", num(l.gamma)}, {"cov", num(l.cov)}, {"repetition", l.repetition}});
    j["levels"] = levels;
    j["repetitions"] = e.repetitions;  // independent runs averaged (more than 1 only with a target cov)
    j["cov_genealogy"] = num(e.cov_clustered);  // the interval's (docs/reliability.md)
    j["ancestors"] = e.ancestors;
  } else {
    json stages = json::array();
    for (const ImportanceStage& s : e.stages)
      stages.push_back({{"threshold", num(s.threshold)}, {"samples", s.samples}, {"elites", s.elites}, {"shift", num(s.shift)}});
    j["stages"] = stages;
    j["final_samples"] = e.final_samples;
    j["effective_sample_size"] = num(e.effective_sample_size);
    json point = json::object();
    std::size_t k = 0;
    for (const Dispersion& d : spec.dispersions)
      if (is_random(d) && k < e.design_point.size()) point[d.path] = num(e.design_point[k++]);
    j["design_point"] = point;
  }
  return j;
}

const std::vector<std::string>& sensitivity_metrics() {
  static const std::vector<std::string> m = {"success",  "max_error_after_settle", "rms_error_after_settle", "iae",
                                             "max_torque", "control_energy",       "torque_variation"};
  return m;
}

std::string samples_csv_header(const CampaignSpec& spec) {
  std::string h = "sample,controller";
  if (spec.sensitivity.sobol()) h += ",block";
  if (spec.estimator.reliability()) h += ",level";
  // Appending piecewise: GCC 12 warns falsely (-Wrestrict) on "," + string.
  for (const Dispersion& d : spec.dispersions) h.append(",").append(csv_field(d.path));
  if (spec.draws_noise_seed()) h += ",/simulation/seed";
  for (const std::string& m : metric_names()) h.append(",").append(m);
  for (const std::string& m : estimate_columns(spec)) h.append(",").append(m);
  return h + ",error\n";
}

namespace {

// One row of samples.csv: "index,controller" then `values` (the row's
// ",block" or ",level" and draws), the run's metrics, estimates and error.
void append_row(std::string& out, long long index, const std::string& controller, const std::string& values,
                const RunRecord& r, const std::vector<std::string>& estimates) {
  const std::size_t core_metrics = metric_names().size();
  out += std::to_string(index);
  out += ',';
  out += csv_field(controller);
  out += values;
  for (std::size_t m = 0; m < core_metrics; ++m) {
    out += ',';
    if (!r.ok()) continue;
    const double v = metric_value(r.metrics, m);
    if (is_boolean_metric(m)) out += v != 0 ? "true" : "false";
    else if (std::isfinite(v)) out += number_text(v);
  }
  for (const std::string& name : estimates) {  // empty where this controller has no such estimate
    out += ',';
    const double v = metric_value(r.metrics, name);
    if (r.ok() && std::isfinite(v)) out += number_text(v);
  }
  out += ',';
  out += csv_field(r.error);
  out += '\n';
}

std::string draw_fields(const CampaignSpec& spec, const std::vector<double>& codes) {
  std::string values;
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d)
    values.append(",").append(csv_field(draw_text(spec.dispersions[d], codes[d])));
  return values;
}

// ",level" and the draws of a subset or importance row. Appending piecewise:
// GCC 12 warns falsely (-Wrestrict) on "," + string.
std::string level_and_draws(const CampaignSpec& spec, const ReliabilityRow& row) {
  std::string values(",");
  values.append(std::to_string(row.level)).append(draw_fields(spec, row.codes));
  return values;
}

// Every row of a subset or importance campaign: controller by controller, in
// the order the estimator simulated them.
template <class Write>
void reliability_rows(const CampaignResult& result, Write write) {
  const CampaignSpec& spec = result.spec;
  const std::vector<std::string> estimates = estimate_columns(spec);
  std::string piece;
  for (std::size_t c = 0; c < result.reliability.size(); ++c)
    for (const ReliabilityRow& row : result.reliability[c].rows) {
      append_row(piece, row.index, spec.controllers[c].name,
                 level_and_draws(spec, row), row.run, estimates);
      if (piece.size() >= (1u << 20)) {
        write(piece);
        piece.clear();
      }
    }
  write(piece);
}

}  // namespace

std::string sample_csv_rows(const CampaignSpec& spec, const SampleOutcome& s) {
  const std::vector<std::string> estimates = estimate_columns(spec);
  std::string values;
  if (spec.sensitivity.sobol()) values.append(",").append(sobol_block_name(spec, sobol_design_row(spec, s.index).block));
  values += draw_fields(spec, s.codes);
  if (spec.draws_noise_seed()) values.append(",").append(std::to_string(s.noise_seed));
  std::string out;
  for (std::size_t c = 0; c < spec.controllers.size(); ++c)
    append_row(out, s.index, spec.controllers[c].name, values, s.runs[c], estimates);
  return out;
}

std::string reliability_row_csv(const CampaignSpec& spec, std::size_t controller, const ReliabilityRow& row) {
  std::string out;
  append_row(out, row.index, spec.controllers.at(controller).name,
             level_and_draws(spec, row), row.run, estimate_columns(spec));
  return out;
}

std::string samples_csv(const CampaignResult& result) {
  std::string out = samples_csv_header(result.spec);
  if (result.spec.estimator.reliability()) {
    reliability_rows(result, [&](const std::string& piece) { out += piece; });
    return out;
  }
  out.reserve(out.size() * (1 + static_cast<std::size_t>(result.runs())));
  for (const SampleOutcome& s : result.samples) out += sample_csv_rows(result.spec, s);
  return out;
}

void write_samples_csv_file(const std::string& path, const CampaignResult& result) {
  // A piece at a time: the whole text can be many times the samples' own memory.
  AtomicFile csv(path);
  std::string piece = samples_csv_header(result.spec);
  if (result.spec.estimator.reliability()) {
    csv.write(piece);
    reliability_rows(result, [&](const std::string& p) { csv.write(p); });
    csv.commit();
    return;
  }
  for (const SampleOutcome& s : result.samples) {
    piece += sample_csv_rows(result.spec, s);
    if (piece.size() >= (1u << 20)) {
      csv.write(piece);
      piece.clear();
    }
  }
  csv.write(piece);
  csv.commit();
}

json sample_values_json(const CampaignSpec& spec, const SampleOutcome& s) {
  json v = json::object();
  for (std::size_t d = 0; d < spec.dispersions.size(); ++d) v[spec.dispersions[d].path] = draw_json(spec.dispersions[d], s.codes[d]);
  if (spec.draws_noise_seed()) v["/simulation/seed"] = s.noise_seed;
  return v;
}

json sample_json(const CampaignSpec& spec, const SampleOutcome& s) {
  json runs = json::array();
  for (std::size_t c = 0; c < spec.controllers.size(); ++c) {
    const RunRecord& r = s.runs[c];
    runs.push_back({{"controller", spec.controllers[c].name},
                    {"metrics", r.ok() ? metrics_to_json(r.metrics) : json(nullptr)},
                    {"diverged_reason", diverged_reason_json(r.metrics)},
                    {"error", r.ok() ? json(nullptr) : json(r.error)}});
  }
  json j = {{"sample", s.index}, {"values", sample_values_json(spec, s)}, {"runs", runs}};
  if (spec.sensitivity.sobol()) j["block"] = sobol_block_name(spec, sobol_design_row(spec, s.index).block);
  return j;
}

json summary_json(const CampaignResult& r) {
  json controllers = json::object();
  for (std::size_t c = 0; c < r.spec.controllers.size(); ++c)
    controllers[r.spec.controllers[c].name] = controller_summary(r, c);
  json paired = json::array();
  for (std::size_t a = 0; a < r.spec.controllers.size(); ++a)
    for (std::size_t b = a + 1; b < r.spec.controllers.size(); ++b) paired.push_back(paired_summary(r, a, b));
  json summary = {{"spec", campaign_to_json(r.spec)},
          {"partial", r.partial()},
          {"termination", to_string(r.termination)},
          {"samples_requested", r.samples_planned},
          {"samples_run", r.samples.size()},
          {"runs", r.runs()},
          {"errors", r.errors()},
          {"threads", r.threads},
          {"processes", r.processes},
          {"wall_time_s", r.wall_s},
          {"sims_per_second", r.wall_s > 0 ? num(static_cast<double>(r.runs_this_attempt()) / r.wall_s) : json(nullptr)},
          {"controllers", controllers},
          {"paired", paired}};
  if (r.spec.estimator.reliability()) {
    json reliability = json::object();
    for (std::size_t c = 0; c < r.spec.controllers.size(); ++c)
      if (c < r.reliability.size() && r.reliability[c].finished)
        reliability[r.spec.controllers[c].name] = reliability_summary(r.spec, r.reliability[c]);
    summary["reliability"] = reliability;
  }
  if (r.spec.sensitivity.sobol()) {
    json sobol = json::object();
    for (std::size_t c = 0; c < r.spec.controllers.size(); ++c) sobol[r.spec.controllers[c].name] = sobol_summary(r, c);
    summary["sobol"] = sobol;
  }
  return summary;
}

std::string summary_table(const json& summary) {
  const auto fmt_num = [](const json& v, const char* f) {
    if (!v.is_number()) return std::string("-");
    char buf[32];
    std::snprintf(buf, sizeof buf, f, v.get<double>());
    return std::string(buf);
  };
  std::vector<std::string> names;  // in the spec's order
  for (const json& controller : summary.at("spec").at("controllers"))
    names.push_back(controller.is_string() ? controller.get<std::string>() : controller.at("name").get<std::string>());
  int width = 6;  // the name column fits the longest contender name
  for (const std::string& name : names) width = std::max(width, static_cast<int>(name.size()));
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-*s %7s %-17s %10s %8s %13s %13s %13s\n", width, "ctrl", "success", "95% interval",
                "runs", "diverged", "errors", "p50 max_err", "p95 max_err");
  out += line;
  for (const std::string& name : names) {
    const json& c = summary.at("controllers").at(name);
    const json& ci = c.at("success_ci95");
    std::string interval_text = "[";
    interval_text.append(fmt_num(ci[0], "%.3f")).append(", ").append(fmt_num(ci[1], "%.3f")).append("]");
    const json& err = c.at("metrics").at("max_error_after_settle");
    std::snprintf(line, sizeof line, "%-*s %7s %-17s %10lld %8lld %13lld %13s %13s\n", width, name.c_str(),
                  fmt_num(c.at("success_rate"), "%.3f").c_str(), interval_text.c_str(), c.at("runs").get<long long>(),
                  c.at("diverged").get<long long>(), c.at("errors").get<long long>(), fmt_num(err.at("p50"), "%.3e").c_str(),
                  fmt_num(err.at("p95"), "%.3e").c_str());
    out += line;
  }
  // A subset or importance campaign: each controller's estimate (the table above is its level 0).
  if (const auto r = summary.find("reliability"); r != summary.end())
    for (const std::string& name : names) {
      if (!r->contains(name)) continue;
      const json& e = r->at(name);
      const json& ci = e.at("ci95");
      std::snprintf(line, sizeof line, "%-*s P(failure) %s  cov %s  95%% [%s, %s]  %lld simulations (%s, %s)\n", width,
                    name.c_str(), fmt_num(e.at("failure_probability"), "%.3e").c_str(), fmt_num(e.at("cov"), "%.3f").c_str(),
                    fmt_num(ci[0], "%.3e").c_str(), fmt_num(ci[1], "%.3e").c_str(), e.at("simulations").get<long long>(),
                    e.at("method").get<std::string>().c_str(), e.at("termination").get<std::string>().c_str());
      out += line;
    }
  return out;
}

json write_campaign_outputs(const std::string& dir, const CampaignResult& result) {
  const std::filesystem::path d(dir);
  json summary = summary_json(result);
  write_samples_csv_file((d / "samples.csv").string(), result);
  write_file_atomic((d / "summary.json").string(), json_text(summary, 2) + "\n");
  return summary;
}

}  // namespace ftclab
