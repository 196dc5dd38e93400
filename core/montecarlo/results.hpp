// A campaign's outputs: DIR/samples.csv (one row per sample and controller)
// and DIR/summary.json (the normalised spec, run facts and the statistics),
// each written atomically. docs/montecarlo.md describes every field.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"

namespace ftclab {

// Metrics whose rank correlation with each dispersed variable is reported.
const std::vector<std::string>& sensitivity_metrics();

// samples.csv: "sample,controller," (for a sobol design "block," the
// sample's block of Saltelli's design: A, B or ABd, d the dispersion's index
// in /dispersions whose column comes from B) each dispersion's path (then
// "/simulation/seed" when the campaign draws one), every metric in
// metric_names() order, the estimates of the campaign's controllers (their
// union, in the controllers' order; empty for a controller without one),
// "error". Numbers are the shortest text that reads
// back the same double, booleans true/false, undefined values and the metrics
// of a run with an error are empty; fields with ',', '"' or a line break are
// quoted (RFC 4180).
std::string samples_csv_header(const CampaignSpec& spec);
std::string sample_csv_rows(const CampaignSpec& spec, const SampleOutcome& sample);
std::string samples_csv(const CampaignResult& result);
// A subset or importance campaign (header column "level" after "controller"):
// every simulated row of each controller, in the order the estimator asked
// for them; level-0 (stage-0) rows have the same indices and draws for every
// controller. This is the row of one of them.
std::string reliability_row_csv(const CampaignSpec& spec, std::size_t controller, const ReliabilityRow& row);
// reliability.C of summary.json: method, failure_probability, cov, ci95 (a
// lognormal interval from cov), simulations, termination, limit_state,
// monte_carlo_equivalent_simulations; subset: levels [{threshold, samples,
// failures, acceptance_rate, conditional_probability, gamma, cov,
// repetition}], repetitions, cov_genealogy and ancestors (what ci95 is formed from);
// importance: stages [{threshold, samples, elites, shift}], final_samples,
// effective_sample_size, design_point {path: z}.
nlohmann::json reliability_summary(const CampaignSpec& spec, const ControllerReliability& r);
// The same text written to `path` atomically, a piece at a time (memory
// independent of the samples). Throws std::runtime_error when it cannot be written.
void write_samples_csv_file(const std::string& path, const CampaignResult& result);

// {"/faults/0/start": 3.2, ...} (and "/simulation/seed" when drawn).
nlohmann::json sample_values_json(const CampaignSpec& spec, const SampleOutcome& sample);

// {"sample": i, "values": {...}, "runs": [{"controller", "metrics", "error"}]}:
// what --replay prints, the same numbers as the sample's rows.
nlohmann::json sample_json(const CampaignSpec& spec, const SampleOutcome& sample);

// The summary document (statistics over the finished samples). A sobol
// design adds "sobol": {controller: {metric: {"rows", "rows_left_out",
// "variance", "sum_first", "sum_first_ci95", dispersion path: {"first",
// "first_ci95", "total", "total_ci95"}}}} for each of sensitivity_metrics().
nlohmann::json summary_json(const CampaignResult& result);

// A short per-controller text table from a summary document.
std::string summary_table(const nlohmann::json& summary);

// Writes DIR/samples.csv, then DIR/summary.json, each atomically (the summary
// last: its presence means the rows are complete). Returns the summary.
// Throws std::runtime_error when a file cannot be written.
nlohmann::json write_campaign_outputs(const std::string& dir, const CampaignResult& result);

}  // namespace ftclab
