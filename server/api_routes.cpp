// The API's handlers and their one route table. Each handler answers one
// route from the shared Service; it throws ApiError (or SpecError) for a bad
// request, and the caller turns that into the JSON error body.
#include "server/api_routes.hpp"

#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "core/sim/registry_document.hpp"
#include "core/loop/lane_kernels.hpp"
#include "server/document_schemas.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/json_text.hpp"
#include "server/http_exchange.hpp"
#include "server/job_view.hpp"
#include "server/report.hpp"

#ifndef FTCLAB_VERSION
#define FTCLAB_VERSION "0.0.0"
#endif

namespace ftclab::server {

using nlohmann::json;

namespace {

// "simulate, montecarlo, ...": every kind, from all_kinds().
std::string kind_list() {
  std::string out;
  for (JobKind k : all_kinds()) out += (out.empty() ? "" : ", ") + std::string(to_string(k));
  return out;
}

JobRecord job_or_404(Service& s, long long id) {
  auto r = id >= 0 ? s.store.get(id) : std::nullopt;
  if (!r) throw ApiError(404, "job_not_found", "no job " + (id >= 0 ? std::to_string(id) : std::string("with that id")));
  return *r;
}

// The request document {"kind", "spec", "name"?}, read like every document:
// a bad field is invalid_request at its JSON Pointer.
struct JobRequest {
  JobKind kind;
  std::string name;
};

JobRequest read_request(const json& body, const Limits& limits) {
  JobRequest r;
  try {
    const spec::Object o(body, "", {"kind", "spec", "name"});
    r.kind = spec::enum_value<JobKind>(o.required("kind"), "/kind", all_kinds());
    o.required("spec");
    if (const json* n = o.find("name")) r.name = spec::string(*n, "/name");
  } catch (const SpecError& e) {
    throw ApiError(400, "invalid_request", e.message(), e.path());
  }
  if (!kind_available(r.kind))
    throw ApiError(400, "unavailable_kind", std::string(to_string(r.kind)) + " jobs are not available in this build",
                   "/kind");
  if (r.name.size() > limits.max_name_length)
    throw ApiError(400, "invalid_request", "name is longer than " + std::to_string(limits.max_name_length) + " bytes",
                   "/name");
  return r;
}

NormalisedSpec read_spec(Service& s, JobKind kind, const json& body) {
  const json& spec = body.at("spec");
  if (!spec.is_object()) throw ApiError(400, "invalid_spec", "spec must be a JSON object", "/spec");
  try {
    return normalise_spec(kind, spec, s.options.limits);
  } catch (const SpecError& e) {
    throw invalid_spec(e, "/spec");
  }
}

// The lane kernels' instruction set (core/loop/lane_kernels.hpp).
json simd_json() {
  json available = json::array();
  for (SimdTarget t : available_simd_targets()) available.push_back(to_string(t));
  const SimdTarget t = active_simd_target();
  return {{"target", to_string(t)}, {"lanes_per_register", lane_kernels(t).width}, {"available", available}};
}

void health(Service& s, const httplib::Request&, const std::string&, httplib::Response& res) {
  send_json(res, 200,
            {{"status", "ok"},
             {"version", FTCLAB_VERSION},
             {"uptime_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count()},
             {"workers", s.pool.workers()},
             {"executor", s.slurm ? "slurm" : "local"},
             {"simd", simd_json()},
             {"kinds", [] {
                json k = json::array();
                for (JobKind kind : all_kinds())
                  if (kind_available(kind)) k.push_back(to_string(kind));
                return k;
              }()}});
}

void controllers(Service&, const httplib::Request&, const std::string&, httplib::Response& res) {
  send_json(res, 200, registry_document());
}

void schemas(Service&, const httplib::Request&, const std::string&, httplib::Response& res) {
  json list = json::array();
  for (const std::string& k : schema_kinds()) list.push_back({{"kind", k}, {"url", "/api/v1/schemas/" + k}});
  send_json(res, 200, {{"schemas", list}});
}

void schema(Service&, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const std::string kind = req.matches[1];
  const std::optional<json> doc = document_schema(kind);
  if (!doc) {
    std::string known;
    for (const std::string& k : schema_kinds()) known += (known.empty() ? "" : ", ") + k;
    throw ApiError(404, "not_found", "no schema for \"" + kind + "\"; the schemas are " + known);
  }
  res.status = 200;
  res.set_content(doc->dump(2), kJsonType);
}

void openapi(Service&, const httplib::Request&, const std::string&, httplib::Response& res) {
  res.status = 200;
  res.set_content(openapi_document(), kJsonType);
}

void validate(Service& s, const httplib::Request&, const std::string& body, httplib::Response& res) {
  const json doc = parse_body(body, s.options.limits);
  const JobKind kind = read_request(doc, s.options.limits).kind;
  const NormalisedSpec spec = read_spec(s, kind, doc);
  send_json(res, 200, {{"kind", to_string(kind)}, {"spec", spec.doc}, {"work", {{"total", spec.work_total}, {"unit", spec.unit}}}});
}

void submit(Service& s, const httplib::Request&, const std::string& body, httplib::Response& res) {
  const json doc = parse_body(body, s.options.limits);
  const JobRequest request = read_request(doc, s.options.limits);
  const NormalisedSpec spec = read_spec(s, request.kind, doc);
  JobRecord job;
  try {
    job = s.store.insert(request.kind, request.name, json_text(spec.doc), spec.work_total, s.options.limits.max_queued);
  } catch (const QueueFull& e) {
    throw ApiError(429, "queue_full", e.what());
  }
  s.metrics.count_submitted();
  s.pool.notify();
  res.set_header("Location", "/api/v1/jobs/" + std::to_string(job.id));
  send_json(res, 201, job_json(s.pool, s.store, job, true));
}

void list(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  JobFilter f;
  if (req.has_param("status") && !req.get_param_value("status").empty()) {
    f.status = parse_status(req.get_param_value("status"));
    if (!f.status)
      throw ApiError(400, "invalid_parameter", "status must be queued, running, succeeded, failed, cancelled or interrupted, got '" +
                                                   req.get_param_value("status") + "'");
  }
  if (req.has_param("kind") && !req.get_param_value("kind").empty()) {
    f.kind = parse_kind(req.get_param_value("kind"));
    if (!f.kind)
      throw ApiError(400, "invalid_parameter",
                     "kind must be one of " + kind_list() + ", got '" + req.get_param_value("kind") + "'");
  }
  f.limit = query_int(req, "limit", 50, 1, 1000);
  f.offset = query_int(req, "offset", 0, 0, std::numeric_limits<long long>::max() / 2);
  long long total = 0;
  json jobs = json::array();
  for (const JobRecord& r : s.store.list(f, &total)) jobs.push_back(job_json(s.pool, s.store, r, false));
  send_json(res, 200, {{"jobs", jobs}, {"total", total}, {"limit", f.limit}, {"offset", f.offset}});
}

void get(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  send_json(res, 200, job_json(s.pool, s.store, job_or_404(s, path_id(req, 1)), true));
}

void result(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (!is_finished(job.status))
    throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(job.status) + "; its result comes when it has finished");
  auto doc = s.store.result(job.id);
  if (!doc)
    throw ApiError(409, "no_result", "job " + std::to_string(job.id) + " ended " + to_string(job.status) + " without a result" +
                                         (job.error.empty() ? std::string() : ": " + job.error.message));
  res.status = 200;
  res.set_content(*doc, kJsonType);
}

void samples_csv(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (job.kind != JobKind::montecarlo)
    throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no samples.csv");
  res.status = 200;
  res.set_header("Content-Disposition", "inline; filename=\"samples.csv\"");
  s.store.check_samples(job.id);  // damage is a 500 before the 200 starts
  JobStore* st = &s.store;
  res.set_chunked_content_provider("text/csv; charset=utf-8", [job, st](std::size_t, httplib::DataSink& sink) {
    try {
      write_samples_csv(job, *st, [&](const std::string& text) { return sink.write(text.data(), text.size()); });
    } catch (const std::exception& e) {
      std::cerr << "ftclab serve: samples.csv of job " << job.id << ": " << e.what() << std::endl;
      return false;
    }
    sink.done();
    return true;
  });
}

bool has_history(JobKind kind) { return kind == JobKind::tune || kind == JobKind::compare || kind == JobKind::falsify; }

// history.csv of a tune, compare or falsify job: its header, then every stored row.
std::string history_text(Service& s, const JobRecord& job) {
  std::string out = s.store.artifact(job.id, "history_header").value_or("");
  s.store.read_history(job.id, 0, std::numeric_limits<long long>::max(),
                     [&](long long, const std::string& row) { out += row; });
  return out;
}

void history_csv(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (!has_history(job.kind))
    throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no history.csv");
  res.status = 200;
  res.set_content(history_text(s, job), "text/csv; charset=utf-8");
}

// One of the replays that may compute in handlers at once (429 busy when all
// are taken), held until the handler returns.
class ReplaySlot {
 public:
  explicit ReplaySlot(Service& s) : running_(s.replays_running) {
    if (running_.fetch_add(1) >= s.options.limits.max_concurrent_replays) {
      running_.fetch_sub(1);
      throw ApiError(429, "busy", "too many trace replays at once (at most " +
                                      std::to_string(s.options.limits.max_concurrent_replays) + "); try again shortly");
    }
  }
  ~ReplaySlot() { running_.fetch_sub(1); }
  ReplaySlot(const ReplaySlot&) = delete;
  ReplaySlot& operator=(const ReplaySlot&) = delete;

 private:
  std::atomic<int>& running_;
};

void trace(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  const long long sample = path_id(req, 2);
  const std::string controller = req.has_param("controller") ? req.get_param_value("controller") : "";
  const int every = static_cast<int>(query_int(req, "every", 0, 1, 1'000'000'000));
  // A replay computes in the handler: bounded in number, steps and rows.
  const ReplaySlot slot(s);
  const json doc = replay_trace(job, sample < 0 ? std::numeric_limits<long long>::max() : sample, controller, every,
                                s.options.limits, s.replays);
  s.metrics.add_simulations(1);
  res.status = 200;
  res.set_content(json_text(doc), kJsonType);
}

// The job's report file (server/report.hpp): its view with no server, for e-mail and reviews.
void report(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (!is_finished(job.status))
    throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(job.status) + "; its report comes when it has finished");
  auto doc = s.store.result(job.id);
  if (!doc)
    throw ApiError(409, "no_result", "job " + std::to_string(job.id) + " ended " + to_string(job.status) + " without a result" +
                                         (job.error.empty() ? std::string() : ": " + job.error.message));
  const std::string template_file = report_template_path(s.web.root());
  if (template_file.empty())
    throw ApiError(503, "no_report_template", s.web.enabled() ? "the results page in the web folder has no report.html (rebuild it: web/build.mjs)"
                                                          : "no results page: ftclab serve was started without a web folder (--web), which holds the report template");
  std::ifstream in(template_file, std::ios::binary);
  std::ostringstream template_text;
  template_text << in.rdbuf();
  if (!in) throw ApiError(503, "no_report_template", "the report template cannot be read");
  // Its replays compute in the handler, as the trace route's do: counted against the same bound.
  const ReplaySlot slot(s);
  ReportInputs inputs;
  inputs.job = job_json(s.pool, s.store, job, true);
  inputs.result = json::parse(*doc);
  inputs.from = "ftclab serve, job " + std::to_string(job.id);
  if (job.kind == JobKind::montecarlo) {
    s.store.check_samples(job.id);
    std::string csv;
    write_samples_csv(job, s.store, [&](const std::string& text) {
      csv += text;
      return csv.size() <= kReportMaxCsvBytes;  // past it the report leaves samples.csv out
    });
    add_report_csv(inputs, inputs.samples_csv, "samples.csv", std::move(csv));
  }
  if (has_history(job.kind)) add_report_csv(inputs, inputs.history_csv, "history.csv", history_text(s, job));
  add_report_traces(inputs, job, s.options.limits, s.replays);
  s.metrics.add_simulations(static_cast<long long>(inputs.traces.size()));
  res.status = 200;
  res.set_header("Content-Disposition", "inline; filename=\"ftclab-" + std::string(to_string(job.kind)) + "-" + std::to_string(job.id) + "-report.html\"");
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_content(report_html(template_text.str(), inputs), "text/html; charset=utf-8");
}

void cancel(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (is_finished(job.status))
    throw ApiError(409, "already_finished", "job " + std::to_string(job.id) + " has already finished (" + to_string(job.status) + ")");
  switch (s.pool.cancel(job.id)) {
    case WorkerPool::Cancel::cancelled: send_json(res, 200, job_json(s.pool, s.store, job_or_404(s, job.id), true)); return;
    case WorkerPool::Cancel::requested: send_json(res, 202, job_json(s.pool, s.store, job_or_404(s, job.id), true)); return;
    case WorkerPool::Cancel::ended_unrecorded: {
      const auto end = s.pool.unrecorded_end(job.id);
      throw ApiError(409, "already_finished",
                     "job " + std::to_string(job.id) + " has already finished (" +
                         (end ? to_string(end->outcome.status) : "ended") +
                         ") but the store has not recorded its end yet (its writes fail); nothing is left to cancel, "
                         "and the server records the end when the store takes writes again");
    }
    case WorkerPool::Cancel::not_active: break;
  }
  const JobRecord now = job_or_404(s, job.id);  // it finished meanwhile
  throw ApiError(409, "already_finished", "job " + std::to_string(now.id) + " has already finished (" + to_string(now.status) + ")");
}

void retry(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  bool ok = false;
  try {
    // A campaign keeps its rows to resume from, but not on Slurm, which runs it afresh.
    ok = s.store.retry(job.id, job.kind == JobKind::montecarlo && !s.slurm, s.options.limits.max_queued);
  } catch (const QueueFull& e) {
    throw ApiError(429, "queue_full", e.what());
  }
  if (!ok)
    throw ApiError(409, "not_retryable", "job " + std::to_string(job.id) + " is " + to_string(job.status) +
                                             "; only failed, cancelled or interrupted jobs can be retried");
  s.pool.notify();
  send_json(res, 200, job_json(s.pool, s.store, job_or_404(s, job.id), true));
}

void remove(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  const JobRecord job = job_or_404(s, path_id(req, 1));
  if (!is_finished(job.status))
    throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(job.status) + "; cancel it first");
  if (!s.store.remove(job.id)) {
    const auto now = s.store.get(job.id);
    if (!now) throw ApiError(404, "job_not_found", "no job " + std::to_string(job.id));
    throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(now->status));
  }
  s.replays.forget(job.id);
  send_json(res, 200, {{"deleted", job.id}});
}

void prometheus(Service& s, const httplib::Request&, const std::string&, httplib::Response& res) {
  ServiceMetrics::Gauges g;
  g.jobs = s.store.count_by_status();
  g.workers = s.pool.workers();
  g.workers_busy = s.pool.busy();
  g.queue_limit = s.options.limits.max_queued;
  res.status = 200;
  res.set_content(s.metrics.render(g), "text/plain; version=0.0.4; charset=utf-8");
}

void static_file(Service& s, const httplib::Request& req, const std::string&, httplib::Response& res) {
  if (req.path == "/api" || req.path.rfind("/api/", 0) == 0)
    throw ApiError(404, "not_found", "no route " + req.method + " " + req.path);
  StaticFile f;
  switch (s.web.lookup(req.path, f)) {
    case StaticLookup::bad_path: throw ApiError(400, "invalid_path", "the path may not contain . or .. segments, NUL or backslashes");
    case StaticLookup::not_found:
      throw ApiError(404, "not_found", s.web.enabled() ? "no file " + req.path
                                                     : "no results page: ftclab serve was started without a web folder (--web)");
    case StaticLookup::found: break;
  }
  std::ifstream in(f.path, std::ios::binary);
  if (!in) throw ApiError(404, "not_found", "no file " + req.path);
  std::ostringstream content;
  content << in.rdbuf();
  res.status = 200;
  res.set_content(content.str(), f.content_type);
  res.set_header("Cache-Control", f.content_type.rfind("text/html", 0) == 0 ? "no-cache" : "max-age=300");
  res.set_header("X-Content-Type-Options", "nosniff");
}

}  // namespace

const std::vector<ApiRoute>& api_routes() {
  static const std::vector<ApiRoute> r = {
      {{"GET", "/api/v1/health"}, &health},
      {{"GET", "/api/v1/openapi.json"}, &openapi},
      {{"GET", "/api/v1/controllers"}, &controllers},
      {{"GET", "/api/v1/schemas"}, &schemas},
      {{"GET", "/api/v1/schemas/{kind}"}, &schema},
      {{"POST", "/api/v1/validate"}, &validate},
      {{"POST", "/api/v1/jobs"}, &submit},
      {{"GET", "/api/v1/jobs"}, &list},
      {{"GET", "/api/v1/jobs/{id}"}, &get},
      {{"DELETE", "/api/v1/jobs/{id}"}, &remove},
      {{"GET", "/api/v1/jobs/{id}/result"}, &result},
      {{"GET", "/api/v1/jobs/{id}/samples.csv"}, &samples_csv},
      {{"GET", "/api/v1/jobs/{id}/history.csv"}, &history_csv},
      {{"GET", "/api/v1/jobs/{id}/samples/{sample}/trace"}, &trace},
      {{"GET", "/api/v1/jobs/{id}/report.html"}, &report},
      {{"POST", "/api/v1/jobs/{id}/cancel"}, &cancel},
      {{"POST", "/api/v1/jobs/{id}/retry"}, &retry},
      {{"GET", "/metrics"}, &prometheus},
      {{"GET", "/"}, &static_file},
  };
  return r;
}

ApiHandler static_file_handler() { return &static_file; }

}  // namespace ftclab::server
