#include "server/job_view.hpp"

#include <algorithm>
#include <cmath>

#include "server/slurm_campaign.hpp"

namespace ftclab::server {

using nlohmann::json;

json job_json(WorkerPool& pool, JobStore& store, const JobRecord& r, bool detail) {
  json progress;
  long long done = r.progress_done, total = r.progress_total;
  json rate = nullptr, eta = nullptr;
  const auto time = [](double t) { return std::isfinite(t) ? json(iso8601(t)) : json(nullptr); };
  // The store says running, but no worker holds the job: its work has ended
  // and the store refused to record that end (so far).
  json unrecorded = nullptr;
  const auto end = r.status == JobStatus::running ? pool.unrecorded_end(r.id) : std::nullopt;
  if (end) {
    done = end->progress_done;
    eta = 0.0;
    const JobError& e = end->outcome.error;
    unrecorded = {{"status", to_string(end->outcome.status)},
                  {"error", e.empty() ? json(nullptr) : json{{"code", e.code}, {"message", e.message}, {"path", e.path}}},
                  {"ended_at", time(end->ended_at)},
                  {"refusals", end->refusals},
                  {"store_error", end->last_error}};
  } else if (r.status == JobStatus::running) {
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
  const std::string self = "/api/v1/jobs/" + std::to_string(r.id);
  json links = {{"self", self}, {"result", self + "/result"}};
  if (r.kind == JobKind::montecarlo) links["samples_csv"] = self + "/samples.csv";
  if (r.kind == JobKind::tune || r.kind == JobKind::compare || r.kind == JobKind::falsify) links["history_csv"] = self + "/history.csv";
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
            {"unrecorded_end", unrecorded},
            {"brief", r.brief},
            {"has_result", r.has_result},
            {"links", links}};
  if (r.kind == JobKind::montecarlo) {
    json slurm = slurm_executor_json(store, r.id);
    j["executor"] = slurm.is_null() ? json{{"kind", "local"}} : slurm;
  }
  if (detail) j["spec"] = json::parse(r.spec);
  return j;
}

}  // namespace ftclab::server
