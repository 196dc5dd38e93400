// The HTTP/JSON service (`ftclab serve`): the /api/v1 routes on cpp-httplib,
// over the job store and the worker pool, plus /metrics and the results
// page's static files. docs/server.md is the reference; server/openapi.json
// describes the same routes (a test keeps the two in step).
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "server/connection_gate.hpp"
#include "server/jobs.hpp"

namespace ftclab::server {

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                   // 0: any free port (see Server::port())
  std::string data_dir = "ftclab-data";  // created; holds ftclab.db (and its WAL files) and a lock file
  std::string web_dir;               // the results page; "" or absent: no static files
  int workers = 1;                   // jobs running at once
  std::string token;                 // "": no authentication; else Bearer token on /api/ (not health)
  std::vector<std::string> allowed_hosts;  // Host and Origin names accepted beside this server's own (request_origin.hpp)
  Limits limits;
  int http_threads = 32;             // requests processed at once (complete heads; see ConnectionGate)
  ConnectionLimits connections;      // deadlines and sizes of connections and request heads
  int job_threads = 0;               // OpenMP threads of a job whose spec says 0 (0: cores / workers)
  double flush_seconds = 0.25;       // campaign rows are committed at least this often
  bool full_sync = true;             // SQLite synchronous=FULL (power-cut safe) or NORMAL (crash safe)
  bool accept_lost_jobs = false;     // start on a store that lacks jobs its high-water marker names (a restored backup)
  bool log_requests = false;         // one line per request on stderr
  std::string executor = "local";    // where montecarlo jobs run: "local" (the workers) or "slurm"
  SlurmOptions slurm;                // with executor "slurm"
  int end_refusals_before_failing = kEndRefusalsBeforeFailing;  // RunSettings: a job end the store keeps refusing
};

// One route of the API, with its path as an OpenAPI template.
struct RouteInfo {
  std::string method;  // "GET", "POST", "DELETE"
  std::string path;    // "/api/v1/jobs/{id}"
};

class Server {
 public:
  // Creates the data folder, locks it (one server per folder), opens the
  // store, recovers the jobs a previous process left running, and binds the
  // port. Throws std::runtime_error when any of that fails.
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  int port() const { return port_; }
  const ServerOptions& options() const { return options_; }
  // Jobs found running at start: campaigns and simulations queued again,
  // tuning runs marked interrupted.
  const std::vector<long long>& recovered() const { return recovered_; }

  // Starts the workers and serves until stop(). Blocks.
  void run();
  // Whether run() accepts connections, waiting at most `timeout`.
  bool wait_until_ready(std::chrono::milliseconds timeout = std::chrono::seconds(10)) const;
  // Stops serving and the workers (running campaigns go back to the queue
  // with their stored rows). Thread-safe; run() then returns.
  void stop();

  // Connections open now (waiting for a head, or being answered).
  int open_connections() const;
  // Serves a connected socket as if it had been accepted on the port: the
  // connection gate takes it (and closes it). Works without run(), so that an
  // in-process harness (tests/fuzz) can feed requests through a socketpair.
  void serve_connection(int fd);

  // Every route the server answers (the static files aside: GET / only).
  static const std::vector<RouteInfo>& routes();

 private:
  struct Impl;
  ServerOptions options_;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  std::vector<long long> recovered_;
};

// The results page folder used when --web is not given: the installed page
// beside the running executable, else the built page, else the source tree's
// web/dist, else "" (none).
std::string default_web_dir();

// The OpenAPI 3 document served at /api/v1/openapi.json (server/openapi.json).
const std::string& openapi_document();

}  // namespace ftclab::server
