// ftclab serve [--host H] [--port P] [--data DIR] [--web DIR] [--workers N] [--token T] [limits...]
#include <pthread.h>
#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "cli/commands.hpp"
#include "server/http_api.hpp"
#include "server/slurm_client.hpp"

namespace ftclab::cli {
namespace {

// --executor slurm: the Slurm commands answer and the workdir is writable, before anything starts.
bool slurm_ready(server::ServerOptions& options) {
  if (options.executor != "slurm") {
    if (options.slurm.workdir.empty()) return true;
    std::cerr << "ftclab serve: --slurm-workdir needs --executor slurm\n";
    return false;
  }
  if (options.slurm.executable.empty()) {
    std::error_code ec;
    options.slurm.executable = std::filesystem::read_symlink("/proc/self/exe", ec).string();
  }
  options.slurm.executable = std::filesystem::absolute(options.slurm.executable).string();
  options.slurm.workdir = options.slurm.workdir.empty() ? "" : std::filesystem::absolute(options.slurm.workdir).string();
  try {
    server::SlurmClient(options.slurm).check_ready();
    return true;
  } catch (const std::exception& e) {
    std::cerr << "ftclab serve: --executor slurm: " << e.what() << "\n";
    return false;
  }
}

int serve(server::ServerOptions options) {
  if (!slurm_ready(options)) return kExitInvalidInput;
  if (options.web_dir.empty()) options.web_dir = server::default_web_dir();
  // SIGINT and SIGTERM are taken by this thread with sigwait; every thread
  // started from here on inherits the blocked mask.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);

  server::Server srv(options);
  const pthread_t main_thread = pthread_self();
  std::thread http([&] {
    srv.run();
    pthread_kill(main_thread, SIGTERM);  // run() ended on its own: wake the main thread
  });
  if (!srv.wait_until_ready()) {
    srv.stop();
    http.join();
    std::cerr << "ftclab serve: the server did not start\n";
    return kExitFailure;
  }
  std::printf("ftclab serve: listening on http://%s:%d/ (data %s, web %s, %d worker%s, %s)\n", options.host.c_str(),
              srv.port(), options.data_dir.c_str(), options.web_dir.empty() ? "none" : options.web_dir.c_str(),
              options.workers, options.workers == 1 ? "" : "s",
              options.token.empty() ? "no authentication" : "bearer token required on /api/");
  if (options.executor == "slurm")
    std::printf("ftclab serve: campaigns run on Slurm: %d shards each, workdir %s, nodes run %s\n", options.slurm.shards,
                options.slurm.workdir.c_str(), options.slurm.executable.c_str());
  if (!srv.recovered().empty()) {
    std::printf("ftclab serve: %zu job(s) were running when the last server stopped:", srv.recovered().size());
    for (long long id : srv.recovered()) std::printf(" %lld", id);
    std::printf(" (campaigns resume from their stored samples; tuning runs are marked interrupted)\n");
  }
  std::fflush(stdout);

  int sig = 0;
  sigwait(&stop_signals, &sig);
  std::printf("ftclab serve: stopping (%s); running campaigns keep their stored samples and resume at the next start\n",
              sig == SIGINT ? "SIGINT" : "SIGTERM");
  std::fflush(stdout);
  srv.stop();
  http.join();
  return kExitOk;
}

}  // namespace

Action add_serve_command(CLI::App& app) {
  auto o = std::make_shared<server::ServerOptions>();
  auto sync = std::make_shared<std::string>("full");
  CLI::App* sub = app.add_subcommand("serve", "Run the HTTP/JSON job service (jobs stored in SQLite under --data)");
  sub->add_option("--host", o->host, "Address to listen on (loopback by default)")->capture_default_str();
  sub->add_option("--port", o->port, "Port (0: any free port, printed at start)")->capture_default_str()->check(CLI::Range(0, 65535));
  sub->add_option("--data", o->data_dir, "Data folder (created): the SQLite job store")->capture_default_str();
  sub->add_option("--web", o->web_dir, "Folder of the results page (default: the built web page, if any)");
  sub->add_option("--workers", o->workers, "Jobs running at once")->capture_default_str()->check(CLI::Range(1, 64));
  sub->add_option("--token", o->token, "Bearer token required on every /api/ route except health")->envname("FTCLAB_TOKEN");
  sub->add_option("--allow-host", o->allowed_hosts,
                  "A name clients reach this server by, besides localhost, 127.0.0.1, ::1 and --host (repeatable): "
                  "accepted in Host (checked without --token) and in a page's Origin");
  sub->add_option("--job-threads", o->job_threads, "OpenMP threads of a campaign whose spec says threads 0 (0: cores / workers)")
      ->capture_default_str()->check(CLI::Range(0, 1024));
  sub->add_option("--http-threads", o->http_threads, "Requests processed at once (complete request heads)")->capture_default_str()->check(CLI::Range(2, 1024));
  sub->add_option("--max-connections", o->connections.max_connections, "Open connections at most (503 above)")->capture_default_str()->check(CLI::Range(4, 65536));
  sub->add_option("--header-timeout", o->connections.head_seconds, "Seconds for a request line and headers to arrive whole (408 after)")->capture_default_str()->check(CLI::Range(0.1, 3600.0));
  sub->add_option("--max-queued", o->limits.max_queued, "Queued jobs accepted at most (429 above)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-samples", o->limits.max_samples, "Samples of a campaign at most")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-steps", o->limits.max_steps, "Steps (duration / dt) of one simulation at most")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-total-steps", o->limits.max_total_steps,
                  "Steps of all the simulations of one job at most, at its worst case (see docs/server.md)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--min-dt", o->limits.min_dt, "Smallest time step [s]")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-links", o->limits.max_links, "Manipulator links at most")->capture_default_str()->check(CLI::Range(1, 20));
  sub->add_option("--max-evaluations", o->limits.max_evaluations, "Tuning and falsification evaluations at most")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-body-bytes", o->limits.max_body_bytes, "Request body size at most (413 above)")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-spec-bytes", o->limits.max_spec_bytes,
                  "A job's spec with its defaults written out, as stored and returned, at most")
      ->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--max-job-memory", o->limits.max_job_memory,
                  "A job's estimated peak memory at most, and a trace replay's (bytes, or with a unit: 512MB, 4GB; "
                  "see docs/server.md)")
      ->capture_default_str()->transform(CLI::AsSizeValue(false))->check(CLI::PositiveNumber);
  sub->add_option("--max-trace-rows", o->limits.max_trace_rows, "Rows of a replayed trace at most")->capture_default_str()->check(CLI::PositiveNumber);
  sub->add_option("--sync", *sync, "SQLite sync: full (a commit survives a power cut) or normal (survives kill -9; faster)")
      ->capture_default_str()->check(CLI::IsMember({"full", "normal"}));
  sub->add_flag("--accept-lost-jobs", o->accept_lost_jobs,
                "Start on a store that lacks jobs its high-water marker names (a backup restored on purpose); "
                "the marker is reset");
  sub->add_flag("--log-requests", o->log_requests, "One line per request on stderr");
  sub->add_option("--executor", o->executor, "Where montecarlo jobs run: local (the workers) or slurm (docs/server.md)")
      ->capture_default_str()->check(CLI::IsMember({"local", "slurm"}));
  sub->add_option("--slurm-workdir", o->slurm.workdir, "With --executor slurm: a folder every node sees at the same path (required)");
  sub->add_option("--slurm-shards", o->slurm.shards, "Shards (array tasks) of a campaign (Slurm's default MaxArraySize is 1001)")->capture_default_str()->check(CLI::Range(1, 1000));
  sub->add_option("--slurm-partition", o->slurm.partition, "sbatch --partition (default: the cluster's)");
  sub->add_option("--slurm-cpus-per-task", o->slurm.cpus_per_task, "sbatch --cpus-per-task, also a shard's threads")
      ->capture_default_str()->check(CLI::Range(1, 1024));
  sub->add_option("--slurm-time", o->slurm.time, "sbatch --time of a shard (default: the partition's)");
  sub->add_option("--slurm-extra", o->slurm.extra, "More sbatch arguments, separated by spaces");
  sub->add_option("--slurm-ftclab", o->slurm.executable, "The ftclab executable the nodes run (default: this one)");
  sub->add_option("--slurm-poll", o->slurm.poll_seconds, "Seconds between looks at the Slurm jobs")->capture_default_str()->check(CLI::Range(0.05, 600.0));
  sub->add_option("--slurm-retries", o->slurm.max_retries, "Resubmissions of a failed shard (or merge) before the job fails")
      ->capture_default_str()->check(CLI::Range(0, 100));
  return [o, sync] {
    o->full_sync = *sync == "full";
    return serve(*o);
  };
}

}  // namespace ftclab::cli
