// A real server for the server tests: a fresh data folder, the port chosen by
// the kernel, run() on its own thread (wait_until_ready, stop, join), and an
// HTTP client on loopback.
#pragma once

#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/montecarlo/runner.hpp"
#include "server/http_api.hpp"

namespace ftclab::testing {

using nlohmann::json;
namespace fs = std::filesystem;

// A folder under the system's temporary folder, removed at scope exit.
class TempDir {
 public:
  TempDir() {
    std::random_device rd;
    path_ = fs::temp_directory_path() / ("ftclab-server-test-" + std::to_string(rd()) + std::to_string(rd()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  const fs::path& path() const { return path_; }
  std::string str() const { return path_.string(); }

 private:
  fs::path path_;
};

class RunningServer {
 public:
  explicit RunningServer(server::ServerOptions o) {
    o.host = "127.0.0.1";
    o.port = 0;
    server_ = std::make_unique<server::Server>(std::move(o));
    thread_ = std::thread([this] { server_->run(); });
    if (!server_->wait_until_ready()) ADD_FAILURE() << "server not ready";
  }
  ~RunningServer() { stop(); }
  void stop() {
    if (!server_) return;
    server_->stop();
    if (thread_.joinable()) thread_.join();
    server_.reset();
  }
  int port() const { return server_->port(); }
  server::Server& server() { return *server_; }
  std::unique_ptr<httplib::Client> client(const std::string& token = "") const {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", port());
    c->set_connection_timeout(5);
    c->set_read_timeout(60);
    if (!token.empty()) c->set_bearer_token_auth(token.c_str());
    return c;
  }

 private:
  std::unique_ptr<server::Server> server_;
  std::thread thread_;
};

inline server::ServerOptions options_for(const TempDir& data) {
  server::ServerOptions o;
  o.data_dir = (data.path() / "data").string();
  o.workers = 1;
  o.job_threads = 1;
  o.flush_seconds = 0.05;
  return o;
}

inline json body_json(const httplib::Result& r) {
  if (!r) {
    ADD_FAILURE() << "no response: " << httplib::to_string(r.error());
    return json();
  }
  const json j = json::parse(r->body, nullptr, false);
  if (j.is_discarded()) ADD_FAILURE() << "not JSON: " << r->body.substr(0, 300);
  return j;
}

inline json post_json(httplib::Client& c, const std::string& path, const json& body, int* status = nullptr) {
  auto r = c.Post(path.c_str(), body.dump(), "application/json");
  if (status) *status = r ? r->status : -1;
  return body_json(r);
}

// Polls the job until it has finished (or the timeout passes); its last document.
inline json wait_finished(httplib::Client& c, long long id, double timeout_s = 120) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  json job;
  while (std::chrono::steady_clock::now() < end) {
    auto r = c.Get(("/api/v1/jobs/" + std::to_string(id)).c_str());
    if (r && r->status == 200) {
      job = json::parse(r->body);
      const std::string s = job["status"];
      if (s != "queued" && s != "running") return job;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ADD_FAILURE() << "job " << id << " did not finish: " << job.dump();
  return job;
}

inline RunOptions with_threads(int n) {
  RunOptions o;
  o.threads = n;
  return o;
}

// The summary without the fields that describe how it ran (time, threads).
inline json without_run_facts(json summary) {
  summary.erase("wall_time_s");
  summary.erase("sims_per_second");
  summary.erase("threads");
  return summary;
}

}  // namespace ftclab::testing
