#include "server/http_api.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <httplib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "core/controllers/registry_json.hpp"
#include "server/errors.hpp"
#include "server/job_store.hpp"
#include "server/metrics.hpp"
#include "server/static_files.hpp"
#include "server/worker_pool.hpp"

#ifndef FTCLAB_VERSION
#define FTCLAB_VERSION "0.0.0"
#endif

namespace ftclab::server {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr const char* kJson = "application/json";

void send_json(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(2) + "\n", kJson);
}

void send_error(httplib::Response& res, const ApiError& e) {
  res.status = e.status();
  res.set_content(error_json(e).dump(2) + "\n", kJson);
  if (e.status() == 401) res.set_header("WWW-Authenticate", "Bearer realm=\"ftclab\"");
}

// Deepest nesting of arrays and objects in JSON text (strings skipped), so
// that a deeply nested body is refused before it is parsed.
int json_depth(const std::string& text, int stop_above) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      max_depth = std::max(max_depth, ++depth);
      if (max_depth > stop_above) return max_depth;
    } else if (c == ']' || c == '}') --depth;
  }
  return max_depth;
}

// Constant-time comparison of the presented token with the expected one.
bool same_token(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % std::max<std::size_t>(1, b.size())]);
  return diff == 0 && !b.empty();
}

long long path_id(const httplib::Request& req, std::size_t group) {
  const std::string s = req.matches[static_cast<int>(group)];
  try {
    std::size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  return -1;  // too large: no such job
}

// A query parameter as an integer in [lo, hi] (absent: `fallback`).
long long query_int(const httplib::Request& req, const char* name, long long fallback, long long lo, long long hi) {
  if (!req.has_param(name)) return fallback;
  const std::string s = req.get_param_value(name);
  long long v = 0;
  try {
    std::size_t used = 0;
    v = std::stoll(s, &used);
    if (used != s.size()) throw std::invalid_argument(s);
  } catch (const std::exception&) {
    throw ApiError(400, "invalid_parameter", std::string("query parameter ") + name + " must be an integer, got '" + s + "'");
  }
  if (v < lo || v > hi)
    throw ApiError(400, "invalid_parameter", std::string("query parameter ") + name + " must be in [" +
                                                 std::to_string(lo) + ", " + std::to_string(hi) + "], got " + s);
  return v;
}

// The path templates of the API, turned into cpp-httplib's regular expressions.
std::string route_regex(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '{') {
      i = path.find('}', i);
      out += "([0-9]+)";
    } else if (c == '.') {
      out += "\\.";
    } else {
      out += c;
    }
  }
  return out;
}

// cpp-httplib listens with a backlog of 5 (compiled into Debian's library):
// a burst of new connections overflows it and the clients then wait for SYN
// retries (1 s, then 3 s). Linux takes a second listen() on the bound socket
// as a new backlog.
class HttpServer : public httplib::Server {
 public:
  void widen_backlog(int n) { ::listen(svr_sock_, n); }
};

class DataLock {
 public:
  explicit DataLock(const std::string& dir) {
    const std::string file = (fs::path(dir) / "ftclab.lock").string();
    fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error("cannot open " + file + ": " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error("the data folder " + dir + " is in use by another ftclab serve");
    }
  }
  ~DataLock() { ::close(fd_); }
  DataLock(const DataLock&) = delete;
  DataLock& operator=(const DataLock&) = delete;

 private:
  int fd_ = -1;
};

fs::path prepare_data_dir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create the data folder " + dir + ": " + ec.message());
  if (!fs::is_directory(dir)) throw std::runtime_error("the data path " + dir + " is not a folder");
  return fs::path(dir);
}

}  // namespace

struct Server::Impl {
  Impl(const ServerOptions& o, const fs::path& data)
      : options(o),
        lock(data.string()),
        store((data / "ftclab.db").string(), o.full_sync),
        pool(store, settings(o, metrics), o.workers),
        web(o.web_dir),
        started(std::chrono::steady_clock::now()) {}

  static RunSettings settings(const ServerOptions& o, ServiceMetrics& metrics) {
    RunSettings s;
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    s.threads = o.job_threads > 0 ? o.job_threads : std::max(1, cores / std::max(1, o.workers));
    s.flush_seconds = o.flush_seconds;
    s.metrics = &metrics;
    return s;
  }

  ServerOptions options;
  DataLock lock;
  ServiceMetrics metrics;
  JobStore store;
  WorkerPool pool;
  StaticFiles web;
  ReplayCache replays;
  std::atomic<int> replays_running{0};
  HttpServer http;
  std::chrono::steady_clock::time_point started;
  std::mutex run_mutex;
  bool stopped = false, running = false;
  std::atomic<bool> listen_returned{false};

  // ---- documents --------------------------------------------------------

  json job_json(const JobRecord& r, bool detail) {
    json progress;
    long long done = r.progress_done, total = r.progress_total;
    json rate = nullptr, eta = nullptr;
    if (r.status == JobStatus::running) {
      if (auto live = pool.live(r.id)) {
        done = live->done;
        total = live->total;
        rate = live->rate;
        if (live->rate > 0) eta = static_cast<double>(std::max(0LL, total - done)) / live->rate;
      }
    } else if (is_finished(r.status)) {
      eta = 0.0;
    }
    progress = {{"done", done},
                {"total", total},
                {"fraction", total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 0.0},
                {"rate", rate},
                {"eta_seconds", eta},
                {"unit", work_unit(r.kind)}};
    const auto time = [](double t) { return std::isfinite(t) ? json(iso8601(t)) : json(nullptr); };
    const std::string self = "/api/v1/jobs/" + std::to_string(r.id);
    json links = {{"self", self}, {"result", self + "/result"}};
    if (r.kind == JobKind::montecarlo) links["samples_csv"] = self + "/samples.csv";
    if (r.kind == JobKind::tune || r.kind == JobKind::falsify) links["history_csv"] = self + "/history.csv";
    json j = {{"id", r.id},
              {"kind", to_string(r.kind)},
              {"name", r.name},
              {"status", to_string(r.status)},
              {"progress", progress},
              {"created_at", time(r.created_at)},
              {"started_at", time(r.started_at)},
              {"finished_at", time(r.finished_at)},
              {"error", r.error.empty() ? json(nullptr)
                                        : json{{"code", r.error.code}, {"message", r.error.message}, {"path", r.error.path}}},
              {"attempts", r.attempts},
              {"resumed_from", r.resumed_from},
              {"cancel_requested", r.status == JobStatus::running && pool.cancel_requested(r.id)},
              {"brief", r.brief},
              {"has_result", r.has_result},
              {"links", links}};
    if (detail) j["spec"] = json::parse(r.spec);
    return j;
  }

  JobRecord job_or_404(long long id) {
    auto r = id >= 0 ? store.get(id) : std::nullopt;
    if (!r) throw ApiError(404, "job_not_found", "no job " + (id >= 0 ? std::to_string(id) : std::string("with that id")));
    return *r;
  }

  json parse_body(const std::string& text) {
    if (text.size() > options.limits.max_body_bytes)
      throw ApiError(413, "payload_too_large", "the body is larger than " + std::to_string(options.limits.max_body_bytes) + " bytes");
    if (json_depth(text, options.limits.max_json_depth) > options.limits.max_json_depth)
      throw ApiError(400, "invalid_json", "the body nests deeper than " + std::to_string(options.limits.max_json_depth) + " levels");
    json body;
    try {
      body = json::parse(text);
    } catch (const json::parse_error& e) {
      throw ApiError(400, "invalid_json", std::string("the body is not JSON: ") + e.what());
    }
    if (!body.is_object()) throw ApiError(400, "invalid_request", "the body must be a JSON object");
    return body;
  }

  // {"kind", "spec", "name"?}: the kind, checked; unknown keys refused.
  JobKind read_kind(const json& body) {
    for (const auto& [key, value] : body.items())
      if (key != "kind" && key != "spec" && key != "name")
        throw ApiError(400, "invalid_request", "unknown key '" + key + "' (expected kind, spec, name)", "/" + key);
    const auto k = body.find("kind");
    if (k == body.end()) throw ApiError(400, "invalid_request", "missing \"kind\"", "/kind");
    if (!k->is_string()) throw ApiError(400, "invalid_request", "kind must be a string", "/kind");
    const auto kind = parse_kind(k->get<std::string>());
    if (!kind)
      throw ApiError(400, "invalid_request",
                     "kind must be simulate, montecarlo, tune or falsify, got '" + k->get<std::string>() + "'", "/kind");
    if (!kind_available(*kind))
      throw ApiError(400, "unavailable_kind", std::string(to_string(*kind)) + " jobs are not available in this build",
                     "/kind");
    if (!body.contains("spec")) throw ApiError(400, "invalid_request", "missing \"spec\"", "/spec");
    return *kind;
  }

  NormalisedSpec read_spec(JobKind kind, const json& body) {
    const json& spec = body.at("spec");
    if (!spec.is_object()) throw ApiError(400, "invalid_spec", "spec must be a JSON object", "/spec");
    try {
      return normalise_spec(kind, spec, options.limits);
    } catch (const SpecError& e) {
      throw invalid_spec(e, "/spec");
    }
  }

  // ---- routes -------------------------------------------------------------

  void health(const httplib::Request&, const std::string&, httplib::Response& res) {
    send_json(res, 200,
              {{"status", "ok"},
               {"version", FTCLAB_VERSION},
               {"uptime_seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count()},
               {"workers", pool.workers()},
               {"kinds", [] {
                  json k = json::array();
                  for (JobKind kind : all_kinds())
                    if (kind_available(kind)) k.push_back(to_string(kind));
                  return k;
                }()}});
  }

  void controllers(const httplib::Request&, const std::string&, httplib::Response& res) {
    send_json(res, 200, registry_json());
  }

  void openapi(const httplib::Request&, const std::string&, httplib::Response& res) {
    res.status = 200;
    res.set_content(openapi_document(), kJson);
  }

  void validate(const httplib::Request&, const std::string& body, httplib::Response& res) {
    const json doc = parse_body(body);
    const JobKind kind = read_kind(doc);
    const NormalisedSpec spec = read_spec(kind, doc);
    send_json(res, 200, {{"kind", to_string(kind)}, {"spec", spec.doc}, {"work", {{"total", spec.work_total}, {"unit", spec.unit}}}});
  }

  void submit(const httplib::Request&, const std::string& body, httplib::Response& res) {
    const json doc = parse_body(body);
    const JobKind kind = read_kind(doc);
    std::string name;
    if (const auto n = doc.find("name"); n != doc.end() && !n->is_null()) {
      if (!n->is_string()) throw ApiError(400, "invalid_request", "name must be a string", "/name");
      name = n->get<std::string>();
      if (name.size() > options.limits.max_name_length)
        throw ApiError(400, "invalid_request", "name is longer than " + std::to_string(options.limits.max_name_length) + " bytes", "/name");
    }
    const NormalisedSpec spec = read_spec(kind, doc);
    JobRecord job;
    try {
      job = store.insert(kind, name, spec.doc.dump(), spec.work_total, options.limits.max_queued);
    } catch (const QueueFull& e) {
      throw ApiError(429, "queue_full", e.what());
    }
    metrics.count_submitted();
    pool.notify();
    res.set_header("Location", "/api/v1/jobs/" + std::to_string(job.id));
    send_json(res, 201, job_json(job, true));
  }

  void list(const httplib::Request& req, const std::string&, httplib::Response& res) {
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
                       "kind must be simulate, montecarlo, tune or falsify, got '" + req.get_param_value("kind") + "'");
    }
    f.limit = query_int(req, "limit", 50, 1, 1000);
    f.offset = query_int(req, "offset", 0, 0, std::numeric_limits<long long>::max() / 2);
    long long total = 0;
    json jobs = json::array();
    for (const JobRecord& r : store.list(f, &total)) jobs.push_back(job_json(r, false));
    send_json(res, 200, {{"jobs", jobs}, {"total", total}, {"limit", f.limit}, {"offset", f.offset}});
  }

  void get(const httplib::Request& req, const std::string&, httplib::Response& res) {
    send_json(res, 200, job_json(job_or_404(path_id(req, 1)), true));
  }

  void result(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    if (!is_finished(job.status))
      throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(job.status) + "; its result comes when it has finished");
    auto doc = store.result(job.id);
    if (!doc)
      throw ApiError(409, "no_result", "job " + std::to_string(job.id) + " ended " + to_string(job.status) + " without a result" +
                                           (job.error.empty() ? std::string() : ": " + job.error.message));
    res.status = 200;
    res.set_content(*doc, kJson);
  }

  void samples_csv(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    if (job.kind != JobKind::montecarlo)
      throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no samples.csv");
    res.status = 200;
    res.set_header("Content-Disposition", "inline; filename=\"samples.csv\"");
    JobStore* st = &store;
    res.set_chunked_content_provider("text/csv; charset=utf-8", [job, st](std::size_t, httplib::DataSink& sink) {
      try {
        write_samples_csv(job, *st, [&](const std::string& s) { return sink.write(s.data(), s.size()); });
      } catch (const std::exception& e) {
        std::cerr << "ftclab serve: samples.csv of job " << job.id << ": " << e.what() << std::endl;
        return false;
      }
      sink.done();
      return true;
    });
  }

  void history_csv(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    if (job.kind != JobKind::tune && job.kind != JobKind::falsify)
      throw ApiError(404, "not_found", std::string("a ") + to_string(job.kind) + " job has no history.csv");
    const auto header = store.artifact(job.id, "history_header");
    std::string out = header.value_or("");
    store.read_history(job.id, 0, std::numeric_limits<long long>::max(),
                       [&](long long, const std::string& row) { out += row; });
    res.status = 200;
    res.set_content(out, "text/csv; charset=utf-8");
  }

  void trace(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    const long long sample = path_id(req, 2);
    const std::string controller = req.has_param("controller") ? req.get_param_value("controller") : "";
    const int every = static_cast<int>(query_int(req, "every", 0, 1, 1'000'000'000));
    // A replay computes in the handler: bounded in number, steps and rows.
    if (replays_running.fetch_add(1) >= options.limits.max_concurrent_replays) {
      replays_running.fetch_sub(1);
      throw ApiError(429, "busy", "too many trace replays at once (at most " +
                                      std::to_string(options.limits.max_concurrent_replays) + "); try again shortly");
    }
    struct Release {
      std::atomic<int>& n;
      ~Release() { n.fetch_sub(1); }
    } release{replays_running};
    const json doc = replay_trace(job, sample < 0 ? std::numeric_limits<long long>::max() : sample, controller, every,
                                  options.limits, replays);
    metrics.add_simulations(1);
    res.status = 200;
    res.set_content(doc.dump(), kJson);
  }

  void cancel(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    if (is_finished(job.status))
      throw ApiError(409, "already_finished", "job " + std::to_string(job.id) + " has already finished (" + to_string(job.status) + ")");
    switch (pool.cancel(job.id)) {
      case WorkerPool::Cancel::cancelled: send_json(res, 200, job_json(job_or_404(job.id), true)); return;
      case WorkerPool::Cancel::requested: send_json(res, 202, job_json(job_or_404(job.id), true)); return;
      case WorkerPool::Cancel::not_active: break;
    }
    const JobRecord now = job_or_404(job.id);  // it finished meanwhile
    throw ApiError(409, "already_finished", "job " + std::to_string(now.id) + " has already finished (" + to_string(now.status) + ")");
  }

  void retry(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    bool ok = false;
    try {
      ok = store.retry(job.id, job.kind == JobKind::montecarlo, options.limits.max_queued);
    } catch (const QueueFull& e) {
      throw ApiError(429, "queue_full", e.what());
    }
    if (!ok)
      throw ApiError(409, "not_retryable", "job " + std::to_string(job.id) + " is " + to_string(job.status) +
                                               "; only failed, cancelled or interrupted jobs can be retried");
    pool.notify();
    send_json(res, 200, job_json(job_or_404(job.id), true));
  }

  void remove(const httplib::Request& req, const std::string&, httplib::Response& res) {
    const JobRecord job = job_or_404(path_id(req, 1));
    if (!is_finished(job.status))
      throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(job.status) + "; cancel it first");
    if (!store.remove(job.id)) {
      const auto now = store.get(job.id);
      if (!now) throw ApiError(404, "job_not_found", "no job " + std::to_string(job.id));
      throw ApiError(409, "not_finished", "job " + std::to_string(job.id) + " is " + to_string(now->status));
    }
    replays.forget(job.id);
    send_json(res, 200, {{"deleted", job.id}});
  }

  void prometheus(const httplib::Request&, const std::string&, httplib::Response& res) {
    ServiceMetrics::Gauges g;
    g.jobs = store.count_by_status();
    g.workers = pool.workers();
    g.workers_busy = pool.busy();
    g.queue_limit = options.limits.max_queued;
    res.status = 200;
    res.set_content(metrics.render(g), "text/plain; version=0.0.4; charset=utf-8");
  }

  void static_file(const httplib::Request& req, const std::string&, httplib::Response& res) {
    if (req.path == "/api" || req.path.rfind("/api/", 0) == 0)
      throw ApiError(404, "not_found", "no route " + req.method + " " + req.path);
    StaticFile f;
    switch (web.lookup(req.path, f)) {
      case StaticLookup::bad_path: throw ApiError(400, "invalid_path", "the path may not contain . or .. segments, NUL or backslashes");
      case StaticLookup::not_found:
        throw ApiError(404, "not_found", web.enabled() ? "no file " + req.path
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
};

std::string default_web_dir() {
  for (const char* dir : {FTCLAB_WEB_BUILD_DIR, FTCLAB_WEB_SOURCE_DIR}) {
    std::error_code ec;
    if (fs::is_regular_file(fs::path(dir) / "index.html", ec)) return dir;
  }
  return "";
}

const std::vector<RouteInfo>& Server::routes() {
  static const std::vector<RouteInfo> r = {
      {"GET", "/api/v1/health"},
      {"GET", "/api/v1/openapi.json"},
      {"GET", "/api/v1/controllers"},
      {"POST", "/api/v1/validate"},
      {"POST", "/api/v1/jobs"},
      {"GET", "/api/v1/jobs"},
      {"GET", "/api/v1/jobs/{id}"},
      {"DELETE", "/api/v1/jobs/{id}"},
      {"GET", "/api/v1/jobs/{id}/result"},
      {"GET", "/api/v1/jobs/{id}/samples.csv"},
      {"GET", "/api/v1/jobs/{id}/history.csv"},
      {"GET", "/api/v1/jobs/{id}/samples/{sample}/trace"},
      {"POST", "/api/v1/jobs/{id}/cancel"},
      {"POST", "/api/v1/jobs/{id}/retry"},
      {"GET", "/metrics"},
      {"GET", "/"},
  };
  return r;
}

Server::Server(ServerOptions options) : options_(std::move(options)) {
  const fs::path data = prepare_data_dir(options_.data_dir);
  impl_ = std::make_unique<Impl>(options_, data);
  recovered_ = impl_->store.recover_after_restart();
  Impl& im = *impl_;
  HttpServer& http = im.http;

  using Member = void (Impl::*)(const httplib::Request&, const std::string&, httplib::Response&);
  const std::map<std::pair<std::string, std::string>, Member> handlers = {
      {{"GET", "/api/v1/health"}, &Impl::health},
      {{"GET", "/api/v1/openapi.json"}, &Impl::openapi},
      {{"GET", "/api/v1/controllers"}, &Impl::controllers},
      {{"POST", "/api/v1/validate"}, &Impl::validate},
      {{"POST", "/api/v1/jobs"}, &Impl::submit},
      {{"GET", "/api/v1/jobs"}, &Impl::list},
      {{"GET", "/api/v1/jobs/{id}"}, &Impl::get},
      {{"DELETE", "/api/v1/jobs/{id}"}, &Impl::remove},
      {{"GET", "/api/v1/jobs/{id}/result"}, &Impl::result},
      {{"GET", "/api/v1/jobs/{id}/samples.csv"}, &Impl::samples_csv},
      {{"GET", "/api/v1/jobs/{id}/history.csv"}, &Impl::history_csv},
      {{"GET", "/api/v1/jobs/{id}/samples/{sample}/trace"}, &Impl::trace},
      {{"POST", "/api/v1/jobs/{id}/cancel"}, &Impl::cancel},
      {{"POST", "/api/v1/jobs/{id}/retry"}, &Impl::retry},
      {{"GET", "/metrics"}, &Impl::prometheus},
      {{"GET", "/"}, &Impl::static_file},
  };
  // Every handler answers errors as JSON; a 500 never shows internals.
  const auto call = [&im](Member m, const httplib::Request& req, const std::string& body, httplib::Response& res) {
      try {
        (im.*m)(req, body, res);
      } catch (const ApiError& e) {
        send_error(res, e);
      } catch (const SpecError& e) {
        send_error(res, invalid_spec(e, ""));
      } catch (const std::exception& e) {
        std::cerr << "ftclab serve: " << req.method << " " << req.path << ": " << e.what() << std::endl;
        send_error(res, ApiError(500, "internal", "internal error (details in the server log)"));
      }
  };
  const auto wrap = [call](Member m) {
    return [call, m](const httplib::Request& req, httplib::Response& res) { call(m, req, req.body, res); };
  };
  // POST bodies are read by the handler: cpp-httplib would otherwise wait for
  // a body that never comes when a client sends none and no Content-Length
  // (`curl -X POST URL`), and answer 400 after the read timeout.
  const std::size_t max_body = options_.limits.max_body_bytes;
  const auto wrap_reader = [call, max_body](Member m) {
    return [call, m, max_body](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
      std::string body;
      const bool has_body = req.has_header("Content-Length") || req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos;
      if (has_body) {
        bool too_large = false;
        const bool ok = reader([&](const char* data, std::size_t n) {
          if (body.size() + n > max_body) {
            too_large = true;
            return false;
          }
          body.append(data, n);
          return true;
        });
        if (too_large || (!ok && res.status == 413)) {
          send_error(res, ApiError(413, "payload_too_large", "the body is larger than " + std::to_string(max_body) + " bytes"));
          return;
        }
        if (!ok) {
          send_error(res, ApiError(400, "bad_request", "the body could not be read"));
          return;
        }
      }
      call(m, req, body, res);
    };
  };
  for (const RouteInfo& r : routes()) {
    const Member m = handlers.at({r.method, r.path});
    const std::string re = route_regex(r.path);
    if (r.method == "GET") http.Get(re, wrap(m));
    else if (r.method == "POST") http.Post(re, wrap_reader(m));
    else if (r.method == "DELETE") http.Delete(re, wrap(m));
  }
  http.Get("/.*", wrap(&Impl::static_file));  // the results page's files, after every API route

  http.set_payload_max_length(options_.limits.max_body_bytes);
  const int threads = std::max(2, options_.http_threads);
  http.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  http.set_keep_alive_max_count(1000);
  http.set_keep_alive_timeout(5);
  http.set_read_timeout(10);
  http.set_write_timeout(30);

  const std::string token = options_.token;
  http.set_pre_routing_handler([token](const httplib::Request& req, httplib::Response& res) {
    // Debian's cpp-httplib is built with Brotli and prefers it, at quality 11:
    // seconds for a megabyte (the page's plotting library, a long trace).
    // Offer it gzip only. (The request object is cpp-httplib's own, not const.)
    auto& headers = const_cast<httplib::Request&>(req).headers;
    const std::string accepted = req.get_header_value("Accept-Encoding");
    headers.erase("Accept-Encoding");
    if (accepted.find("gzip") != std::string::npos) headers.emplace("Accept-Encoding", "gzip");
    if (token.empty() || req.path.rfind("/api/", 0) != 0 || req.path == "/api/v1/health")
      return httplib::Server::HandlerResponse::Unhandled;
    const std::string auth = req.get_header_value("Authorization");
    const std::string prefix = "Bearer ";
    if (auth.size() > prefix.size() && auth.compare(0, prefix.size(), prefix) == 0 &&
        same_token(auth.substr(prefix.size()), token))
      return httplib::Server::HandlerResponse::Unhandled;
    send_error(res, ApiError(401, "unauthorized", auth.empty() ? "this server needs a bearer token: Authorization: Bearer TOKEN"
                                                               : "the bearer token is not valid"));
    return httplib::Server::HandlerResponse::Handled;
  });
  // Statuses that cpp-httplib sets itself (404 without a route, 413, 400 for a
  // malformed request) get the same JSON error body.
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    std::string message = "HTTP status " + std::to_string(res.status);
    if (res.status == 400) message = "malformed request";
    if (res.status == 404) message = "no route " + req.method + " " + req.path;
    if (res.status == 413) message = "the request body is too large";
    if (res.status == 414) message = "the request URI is too long";
    res.set_content(error_json(default_code(res.status), message).dump(2) + "\n", kJson);
  });
  http.set_exception_handler([](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
    try {
      if (ep) std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      std::cerr << "ftclab serve: " << req.method << " " << req.path << ": " << e.what() << std::endl;
    } catch (...) {
    }
    send_error(res, ApiError(500, "internal", "internal error (details in the server log)"));
  });
  const bool log = options_.log_requests;
  http.set_logger([&im, log](const httplib::Request& req, const httplib::Response& res) {
    im.metrics.count_request(res.status);
    if (log) std::cerr << req.method << " " << req.target << " " << res.status << " " << res.body.size() << "\n";
  });

  if (options_.port == 0) {
    port_ = http.bind_to_any_port(options_.host);
  } else {
    port_ = http.bind_to_port(options_.host, options_.port) ? options_.port : -1;
  }
  if (port_ <= 0)
    throw std::runtime_error("cannot listen on " + options_.host + ":" + std::to_string(options_.port) + ": " +
                             std::strerror(errno));
  http.widen_backlog(1024);
}

Server::~Server() {
  stop();
}

void Server::run() {
  {
    const std::lock_guard<std::mutex> lock(impl_->run_mutex);
    if (impl_->stopped) return;
    impl_->running = true;
  }
  impl_->pool.start();
  impl_->http.listen_after_bind();
  impl_->listen_returned.store(true);
  impl_->pool.stop();
}

bool Server::wait_until_ready(std::chrono::milliseconds timeout) const {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!impl_->http.is_running()) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

void Server::stop() {
  if (!impl_) return;
  bool was_running = false;
  {
    const std::lock_guard<std::mutex> lock(impl_->run_mutex);
    impl_->stopped = true;
    was_running = impl_->running;
  }
  if (was_running) {
    // run() may not have reached listen yet: wait until it has, then stop it.
    for (int i = 0; i < 10000 && !impl_->http.is_running() && !impl_->listen_returned.load(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  impl_->http.stop();
  impl_->pool.stop();
}

}  // namespace ftclab::server
