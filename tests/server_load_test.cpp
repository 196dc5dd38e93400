// A bounded load test on loopback: 50 concurrent clients poll job status and
// list jobs for FTCLAB_LOAD_SECONDS (default 10) while a campaign runs. No
// request may fail and no submitted job may be lost; the latency percentiles
// are printed (docs/performance.md), not asserted.
#include <algorithm>
#include <cstdio>
#include <mutex>

#include <gtest/gtest.h>

#include "montecarlo_fixtures.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

using Clock = std::chrono::steady_clock;

struct Latencies {
  std::mutex mutex;
  std::map<std::string, std::vector<double>> ms;  // by request kind
  void add(const std::string& kind, double v) {
    const std::lock_guard<std::mutex> lock(mutex);
    ms[kind].push_back(v);
  }
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1) * p;
  const auto lo = static_cast<std::size_t>(h);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

TEST(ServerLoad, FiftyClientsWhileACampaignRuns) {
  const char* env = std::getenv("FTCLAB_LOAD_SECONDS");
  const double seconds = env ? std::atof(env) : 10.0;
  constexpr int kClients = 50;
  TempDir dir;
  server::ServerOptions o = options_for(dir);
  o.http_threads = 64;
  RunningServer srv(o);
  auto admin = srv.client();

  int status = 0;
  const json campaign = post_json(*admin, "/api/v1/jobs", {{"kind", "montecarlo"}, {"spec", short_campaign(200000)}}, &status);
  ASSERT_EQ(status, 201);
  const long long campaign_id = campaign["id"];

  Latencies lat;
  std::atomic<long long> failures{0}, requests{0};
  std::vector<long long> submitted(kClients, -1);
  std::mutex log_mutex;
  const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
  std::vector<std::thread> clients;
  for (int k = 0; k < kClients; ++k) {
    clients.emplace_back([&, k] {
      auto c = srv.client();
      const auto timed = [&](const std::string& kind, const std::function<httplib::Result()>& call, int expect) {
        const auto t0 = Clock::now();
        httplib::Result r = call();
        lat.add(kind, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        requests.fetch_add(1);
        if (!r || r->status != expect) {
          failures.fetch_add(1);
          const std::lock_guard<std::mutex> lock(log_mutex);
          std::fprintf(stderr, "failed %s: %s\n", kind.c_str(),
                       r ? (std::to_string(r->status) + " " + r->body.substr(0, 200)).c_str() : httplib::to_string(r.error()).c_str());
          return json();
        }
        return json::parse(r->body, nullptr, false);
      };
      // Each client submits one job (they queue behind the campaign) ...
      const json body = {{"kind", "simulate"}, {"spec", short_scenario()}, {"name", "load " + std::to_string(k)}};
      const json job = timed("POST /jobs", [&] { return c->Post("/api/v1/jobs", body.dump(), "application/json"); }, 201);
      submitted[k] = job.is_object() ? job.value("id", -1LL) : -1;
      const std::string own = "/api/v1/jobs/" + std::to_string(submitted[k]);
      const std::string running = "/api/v1/jobs/" + std::to_string(campaign_id);
      // ... then polls until the deadline.
      for (int i = 0; Clock::now() < deadline; ++i) {
        switch (i % 3) {
          case 0: timed("GET /jobs/{id}", [&] { return c->Get(running.c_str()); }, 200); break;
          case 1: timed("GET /jobs?limit=20", [&] { return c->Get("/api/v1/jobs?limit=20"); }, 200); break;
          case 2: timed("GET /jobs/{id}", [&] { return c->Get(own.c_str()); }, 200); break;
        }
      }
    });
  }
  for (std::thread& t : clients) t.join();

  // The campaign ran meanwhile.
  const json during = body_json(admin->Get(("/api/v1/jobs/" + std::to_string(campaign_id)).c_str()));
  EXPECT_EQ(during["status"], "running");
  EXPECT_GT(during["progress"]["done"].get<long long>(), 0);
  admin->Post(("/api/v1/jobs/" + std::to_string(campaign_id) + "/cancel").c_str());

  EXPECT_EQ(failures.load(), 0);
  // No job lost: every submitted id is there, and nothing else.
  for (int k = 0; k < kClients; ++k) {
    ASSERT_GT(submitted[k], 0) << "client " << k;
    const json j = body_json(admin->Get(("/api/v1/jobs/" + std::to_string(submitted[k])).c_str()));
    EXPECT_EQ(j["name"], "load " + std::to_string(k));
  }
  EXPECT_EQ(body_json(admin->Get("/api/v1/jobs?limit=1"))["total"], kClients + 1);

  std::printf("\nload: %d clients, %.0f s, %lld requests (%.0f/s), %lld failed; campaign progress %lld samples\n", kClients,
              seconds, requests.load(), static_cast<double>(requests.load()) / seconds, failures.load(),
              during["progress"]["done"].get<long long>());
  std::printf("%-20s %8s %9s %9s %9s %9s\n", "request", "count", "p50 ms", "p90 ms", "p99 ms", "max ms");
  for (const auto& [kind, v] : lat.ms)
    std::printf("%-20s %8zu %9.3f %9.3f %9.3f %9.3f\n", kind.c_str(), v.size(), percentile(v, 0.5), percentile(v, 0.9),
                percentile(v, 0.99), percentile(v, 1.0));
  std::fflush(stdout);
}

}  // namespace
}  // namespace ftclab::testing
