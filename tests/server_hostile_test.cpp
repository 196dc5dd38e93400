// The service against hostile clients (docs/server.md, "What the service
// promises"): each test reproduces a reported defect on a real server on
// loopback, with a raw socket that sends exactly the bytes of the report.
#include <unistd.h>

#include <atomic>
#include <fstream>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "raw_http.hpp"
#include "server_fixtures.hpp"

namespace ftclab::testing {
namespace {

// The body of an error answer: valid UTF-8 JSON with {"error": {code, ...}}.
json error_body(const RawResponse& r) {
  json j;
  try {
    j = json::parse(r.body);  // throws on bytes that are not UTF-8
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not valid JSON (" << e.what() << "): " << r.body.substr(0, 200);
    return json();
  }
  EXPECT_TRUE(j.contains("error") && j["error"].contains("code")) << r.body;
  return j.contains("error") ? j["error"] : json();
}

bool healthy(int port) {
  const RawResponse r = raw_request(port, "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
  return r.status == 200;
}

std::string request(const std::string& method, const std::string& target, const std::string& extra = "") {
  return method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" + extra +
         (method == "POST" || method == "PUT" || method == "PATCH" ? "Content-Length: 0\r\n" : "") + "\r\n";
}

class Hostile : public ::testing::Test {
 protected:
  void start(server::ServerOptions o) { srv = std::make_unique<RunningServer>(std::move(o)); }
  void start() { start(options_for(dir)); }
  TempDir dir;
  std::unique_ptr<RunningServer> srv;
};

const char* const kMethods[] = {"GET", "POST", "PUT", "PATCH", "DELETE", "OPTIONS"};
const char* const kBadTargets[] = {"/x%ff", "/api/v1/jobs/%ff", "/api/v1/%ff%fe", "/%c0%ae%c0%ae/etc/passwd",
                                   "/api/v1/jobs/1/%80", "/%ed%a0%80", "/api/v1/jobs?status=%ff",
                                   "/api/v1/jobs?%ff=1"};

// Defect 1: `DELETE /x%ff` aborted the server (a JSON error body that held
// the request's bytes could not be serialised, outside any handler).
TEST_F(Hostile, InvalidUtf8InTheTargetIsAJsonErrorNeverACrash) {
  start();
  for (const char* method : kMethods) {
    for (const char* target : kBadTargets) {
      SCOPED_TRACE(std::string(method) + " " + target);
      const RawResponse r = raw_request(srv->port(), request(method, target));
      ASSERT_NE(r.status, -1) << "no answer: the server is down";
      // An unknown query parameter is ignored (200); everything else is a
      // JSON 4xx.
      if (r.status == 200) EXPECT_EQ(target, std::string("/api/v1/jobs?%ff=1"));
      else EXPECT_TRUE(r.status == 400 || r.status == 404 || r.status == 405) << r.status;
      if (r.status != 200) error_body(r);
      else EXPECT_NO_THROW(json::parse(r.body));
    }
  }
  EXPECT_TRUE(healthy(srv->port()));
}

TEST_F(Hostile, InvalidUtf8WithATokenAndNoneSentIs401Or404) {
  server::ServerOptions o = options_for(dir);
  o.token = "s3cret";
  start(o);
  for (const char* method : kMethods) {
    for (const char* target : kBadTargets) {
      SCOPED_TRACE(std::string(method) + " " + target);
      const RawResponse r = raw_request(srv->port(), request(method, target));
      ASSERT_NE(r.status, -1) << "no answer: the server is down";
      const bool api = std::string(target).rfind("/api/", 0) == 0;
      if (api) EXPECT_EQ(r.status, 401);
      else EXPECT_TRUE(r.status == 400 || r.status == 404 || r.status == 405) << r.status;
      error_body(r);
    }
  }
  EXPECT_TRUE(healthy(srv->port()));
}

TEST_F(Hostile, InvalidUtf8InABodyIs400) {
  start();
  for (const std::string& body : {std::string("{\"kind\": \"simulate\", \"name\": \"\xff\"}"),
                                 std::string("{\"kind\": \"simulate\", \"spec\": {\"\xc0\xae\": 1}}"),
                                 std::string("\xff\xfe{}")}) {
    for (const char* target : {"/api/v1/jobs", "/api/v1/validate"}) {
      const std::string req = std::string("POST ") + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n" +
                              "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                              "\r\n\r\n" + body;
      const RawResponse r = raw_request(srv->port(), req);
      ASSERT_NE(r.status, -1) << "no answer: the server is down";
      EXPECT_EQ(r.status, 400) << target << " " << r.body;
      EXPECT_EQ(error_body(r)["code"], "invalid_json") << r.body;
    }
  }
  EXPECT_TRUE(healthy(srv->port()));
}

// A query parameter is echoed in the error; it must come back as valid UTF-8.
TEST_F(Hostile, InvalidUtf8InAQueryParameterIsEchoedAsValidUtf8) {
  start();
  const RawResponse r = raw_request(srv->port(), request("GET", "/api/v1/jobs?status=ab%ffcd"));
  EXPECT_EQ(r.status, 400);
  const json e = error_body(r);
  EXPECT_NE(e.value("message", "").find("ab\xef\xbf\xbd" "cd"), std::string::npos) << e.dump();
}

}  // namespace
}  // namespace ftclab::testing

namespace ftclab::testing {
namespace {

using std::chrono::milliseconds;


long resident_kib() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1024);
}

server::ServerOptions quick_deadlines(const TempDir& dir) {
  server::ServerOptions o = options_for(dir);
  o.connections.head_seconds = 2.0;
  o.connections.keep_alive_seconds = 1.0;
  return o;
}

// No test here measures how long an answer took: a service that waits where
// it must not is told by its answer (a status, or none within a generous
// client deadline while the server's own deadline is far longer), so that
// the tests hold on a loaded machine.
server::ServerOptions patient_deadlines(const TempDir& dir) {
  server::ServerOptions o = options_for(dir);
  o.connections.head_seconds = o.connections.body_seconds = o.connections.read_seconds = 600.0;
  return o;
}

// Checks health five times, each after every slow client sent one more byte:
// every check is answered while the slow clients are far from their deadline.
void health_answers_beside(std::vector<std::unique_ptr<RawConnection>>& slow, int port, const char* byte) {
  for (int round = 0; round < 5; ++round) {
    for (auto& c : slow) c->send(byte);
    EXPECT_TRUE(healthy(port)) << "round " << round;
  }
}

// Defect 2: 40 clients that trickle a request line kept every health check
// from being answered, and one of them stayed connected past 36 s.
TEST_F(Hostile, TricklingClientsDoNotStarveTheService) {
  start(patient_deadlines(dir));
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 40; ++i) {
    slow.push_back(std::make_unique<RawConnection>(srv->port()));
    ASSERT_TRUE(slow.back()->send("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n"));
  }
  health_answers_beside(slow, srv->port(), "X");
}

TEST_F(Hostile, TricklingClientsAreCutAtTheHeadDeadline) {
  start(quick_deadlines(dir));  // 2 s from the head's first byte
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 40; ++i) {
    slow.push_back(std::make_unique<RawConnection>(srv->port()));
    ASSERT_TRUE(slow.back()->send("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nX"));
  }
  for (auto& c : slow) {
    const RawResponse r = parse_raw_response(c->receive_all(milliseconds(30000)));
    EXPECT_EQ(r.status, 408);
    EXPECT_TRUE(c->closed_by_peer(milliseconds(30000)));
  }
}

// Slow bodies (issue 32, 1): 33 clients that sent a POST head with a
// Content-Length and then one body byte every few seconds held every HTTP
// thread, and health checks timed out for as long as they went on.
TEST_F(Hostile, SlowBodiesDoNotStarveTheService) {
  start(patient_deadlines(dir));
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 40; ++i) {
    slow.push_back(std::make_unique<RawConnection>(srv->port()));
    ASSERT_TRUE(slow.back()->send("POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                                  "Content-Length: 100000\r\n\r\n{"));
  }
  health_answers_beside(slow, srv->port(), " ");
}

TEST_F(Hostile, SlowBodiesAreCutAtTheBodyDeadline) {
  server::ServerOptions o = quick_deadlines(dir);
  o.connections.body_seconds = 2.0;  // from the end of the head
  start(o);
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 40; ++i) {
    slow.push_back(std::make_unique<RawConnection>(srv->port()));
    ASSERT_TRUE(slow.back()->send("POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
                                  "Content-Length: 100000\r\n\r\n{ "));
  }
  for (auto& c : slow) {
    const RawResponse r = parse_raw_response(c->receive_all(milliseconds(30000)));
    EXPECT_EQ(r.status, 408);
    EXPECT_NE(r.body.find("body was not complete"), std::string::npos) << r.body;
    EXPECT_TRUE(c->closed_by_peer(milliseconds(30000)));
  }
}

// A body that arrives in pieces within its deadline is one request; a client
// that asks for "100 Continue" gets it once, before it sends the body.
TEST_F(Hostile, BodiesInPiecesAndExpectContinueAreServedOnce) {
  start();
  const std::string body = R"({"kind": "simulate", "spec": {"simulation": {"duration": -1}}})";
  RawConnection pieces(srv->port());
  ASSERT_TRUE(pieces.send("POST /api/v1/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                          "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n"));
  ASSERT_TRUE(pieces.send(body.substr(0, 10)));
  ASSERT_TRUE(pieces.send(body.substr(10)));
  const RawResponse r = parse_raw_response(pieces.receive_all(milliseconds(15000)));
  EXPECT_EQ(r.status, 400) << r.headers;
  EXPECT_EQ(error_body(r)["path"], "/spec/simulation/duration");

  RawConnection asking(srv->port());
  ASSERT_TRUE(asking.send("POST /api/v1/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nExpect: 100-continue\r\n"
                          "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n\r\n"));
  std::string got;
  for (int i = 0; i < 150 && got.find("\r\n\r\n") == std::string::npos; ++i) got += asking.receive_all(milliseconds(100));
  EXPECT_EQ(got, "HTTP/1.1 100 Continue\r\n\r\n");
  ASSERT_TRUE(asking.send(body));
  const std::string rest = asking.receive_all(milliseconds(15000));
  EXPECT_EQ(rest.find("100 Continue"), std::string::npos) << rest.substr(0, 200);
  EXPECT_EQ(parse_raw_response(rest).status, 400) << rest.substr(0, 200);
}

// The statuses of the responses in `text`, in order, each framed by its
// Content-Length; -1 for bytes that are not a response.
std::vector<int> statuses(const std::string& text) {
  std::vector<int> out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t head_end = text.find("\r\n\r\n", at);
    if (text.compare(at, 9, "HTTP/1.1 ") != 0 || head_end == std::string::npos) {
      out.push_back(-1);
      break;
    }
    out.push_back(std::atoi(text.c_str() + at + 9));
    const RawResponse r = parse_raw_response(text.substr(at, head_end + 4 - at));
    std::size_t length = 0;
    for (std::size_t h = r.headers.find("\r\n"); h != std::string::npos; h = r.headers.find("\r\n", h + 2))
      if (r.headers.compare(h + 2, 15, "Content-Length:") == 0) length = std::stoul(r.headers.substr(h + 17));
    at = head_end + 4 + length;
  }
  return out;
}

// Request framing (issue 32, 10): a body the service does not read (a GET's,
// a POST refused with 415) was parsed as the next request, which behind a
// proxy is request smuggling; a malformed request line got two answers.
TEST_F(Hostile, EveryAnswerLeavesTheConnectionAtARequestBoundary) {
  start();
  const std::string smuggled = "GET /api/v1/nope HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  const std::string last = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
  const auto exchange = [&](const std::string& bytes) {
    RawConnection c(srv->port());
    EXPECT_TRUE(c.send(bytes));
    return statuses(c.receive_all(milliseconds(15000)));
  };
  const std::string length = "Content-Length: " + std::to_string(smuggled.size()) + "\r\n\r\n";
  EXPECT_EQ(exchange("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n" + length + smuggled + last), (std::vector<int>{200, 200}));
  EXPECT_EQ(exchange("POST /api/v1/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: text/plain\r\n" + length + smuggled + last),
            (std::vector<int>{415, 200}));
  EXPECT_EQ(exchange("POST /api/v1/validate HTTP/1.1\r\nHost: 127.0.0.1\r\nTransfer-Encoding: identity\r\n\r\n" + smuggled),
            (std::vector<int>{400}));
  EXPECT_EQ(exchange("NOT A REQUEST LINE\r\nHost: 127.0.0.1\r\n\r\n" + last), (std::vector<int>{400, 200}));
}

// A client that sends its request and then shuts its sending side (as
// `nc -N` does) is answered: the end of the stream could arrive in the same
// read as the request, and the request was then dropped unanswered.
TEST_F(Hostile, ARequestFollowedByTheEndOfTheStreamIsAnswered) {
  start();
  for (int i = 0; i < 20; ++i) {
    RawConnection c(srv->port());
    ASSERT_TRUE(c.send("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"));
    c.shutdown_write();
    EXPECT_EQ(statuses(c.receive_all(milliseconds(15000))), (std::vector<int>{200})) << "attempt " << i;
  }
}

// A Range header is ignored: cpp-httplib cut error answers to an invalid
// range (found by fuzz_http: a 416 whose body was 6 bytes of its JSON).
TEST_F(Hostile, RangeHeadersAreIgnoredAndErrorsStayWhole) {
  start();
  for (const char* range : {"bytes=5-10,20-1", "bytes=5-10", "bytes=-3", "bytes=x"}) {
    const RawResponse r =
        raw_request(srv->port(), std::string("GET /api/v1/nope HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nRange: ") +
                                     range + "\r\n\r\n");
    EXPECT_EQ(r.status, 404) << range << ": " << r.headers;
    EXPECT_EQ(error_body(r)["code"], "not_found") << range;
    const RawResponse h =
        raw_request(srv->port(), std::string("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nRange: ") +
                                     range + "\r\n\r\n");
    EXPECT_EQ(h.status, 200) << range << ": " << h.headers;
    EXPECT_NO_THROW((void)json::parse(h.body)) << range;
  }
}

TEST_F(Hostile, SilentPartialConnectionsDoNotDelayOthers) {
  start(patient_deadlines(dir));  // they stay for 600 s: health must not wait for them
  std::vector<std::unique_ptr<RawConnection>> silent;
  for (int i = 0; i < 40; ++i) {
    silent.push_back(std::make_unique<RawConnection>(srv->port()));
    ASSERT_TRUE(silent.back()->send("POST /api/v1/jobs HTTP/1.1\r\nHost"));
  }
  EXPECT_TRUE(healthy(srv->port()));
}

TEST_F(Hostile, ConnectionsBeyondTheLimitAre503AtOnce) {
  server::ServerOptions o = patient_deadlines(dir);  // the 8 stay until they leave
  o.connections.max_connections = 8;
  start(o);
  std::vector<std::unique_ptr<RawConnection>> held;
  for (int i = 0; i < 8; ++i) {
    held.push_back(std::make_unique<RawConnection>(srv->port()));
    held.back()->send("GET / HTTP/1.1\r\n");
  }
  for (int i = 0; i < 30000 && srv->server().open_connections() < 8; ++i) std::this_thread::sleep_for(milliseconds(1));
  ASSERT_EQ(srv->server().open_connections(), 8);
  const RawResponse r = raw_request(srv->port(), request("GET", "/api/v1/health"));  // queued would be no answer
  EXPECT_EQ(r.status, 503);
  EXPECT_EQ(error_body(r)["code"], "unavailable");
  held.clear();  // the clients leave: the service answers again
  bool answered = false;
  for (int i = 0; i < 3000 && !answered; ++i) {
    answered = healthy(srv->port());
    if (!answered) std::this_thread::sleep_for(milliseconds(10));
  }
  EXPECT_TRUE(answered);
}

// Defect 3: 10,000 headers of 8,000 bytes got 200, and four such requests
// raised the resident memory by more than 600 MB.
TEST_F(Hostile, HeaderFloodsAre431AndCostNoMemory) {
  start();
  std::string many = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  for (int i = 0; i < 150; ++i) many += "X-Fill-" + std::to_string(i) + ": 1\r\n";
  RawResponse r = raw_request(srv->port(), many + "\r\n");
  EXPECT_EQ(r.status, 431);
  EXPECT_EQ(error_body(r)["code"], "header_too_large");

  std::string large = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n";
  for (int i = 0; i < 20; ++i) large += "X-Fill-" + std::to_string(i) + ": " + std::string(4000, 'a') + "\r\n";
  r = raw_request(srv->port(), large + "\r\n");
  EXPECT_EQ(r.status, 431);

  const long before = resident_kib();
  const std::string line = "X-Flood: " + std::string(8000, 'b') + "\r\n";
  std::vector<std::thread> floods;
  std::atomic<int> refused{0};
  for (int k = 0; k < 4; ++k) {
    floods.emplace_back([&] {
      RawConnection c(srv->port());
      c.send("GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n");
      for (int i = 0; i < 10000; ++i)
        if (!c.send(line)) {
          refused.fetch_add(1);  // the server closed the connection: it stopped reading
          return;
        }
      const RawResponse got = parse_raw_response(c.receive_all(milliseconds(3000)));
      if (got.status == 431 || got.status == -1) refused.fetch_add(1);
    });
  }
  for (std::thread& t : floods) t.join();
  EXPECT_EQ(refused.load(), 4);
  EXPECT_LT(resident_kib() - before, 32 * 1024) << "resident memory grew by more than 32 MiB";
  EXPECT_TRUE(healthy(srv->port()));
}

TEST_F(Hostile, LongRequestLinesAre414) {
  start();
  const RawResponse r = raw_request(srv->port(), request("GET", "/api/v1/jobs?x=" + std::string(9000, 'a')));
  EXPECT_EQ(r.status, 414);
  error_body(r);
}

// Defect 8: `Content-Length: -1` got 413 after a 10-s wait.
TEST_F(Hostile, BadContentLengthsAreAnsweredAtOnce) {
  start(patient_deadlines(dir));  // a server that waited for a body would not answer within the client's 15 s
  for (const char* length : {"-1", "abc", "1 2", "", "99999999999999999999999"}) {
    SCOPED_TRACE(length);
    const RawResponse r = raw_request(
        srv->port(), std::string("POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\nContent-Type: application/json\r\n") +
                         "Content-Length: " + length + "\r\n\r\n");
    EXPECT_EQ(r.status, 400);
    error_body(r);
  }
  const RawResponse r = raw_request(srv->port(), "POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                                                 "Content-Type: application/json\r\nContent-Length: 1000000000000\r\n\r\n");
  EXPECT_EQ(r.status, 413);
  const RawResponse both = raw_request(srv->port(), "POST /api/v1/jobs HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n"
                                                    "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n{}");
  EXPECT_EQ(both.status, 400);
}

// Defect 8: a body sent as text/plain was accepted.
TEST_F(Hostile, BodiesThatAreNotJsonAre415) {
  start();
  auto c = srv->client();
  const std::string body = json{{"kind", "simulate"}, {"spec", json::object()}}.dump();
  for (const char* type : {"text/plain", "application/x-www-form-urlencoded", "multipart/form-data; boundary=x"}) {
    auto r = c->Post("/api/v1/validate", body, type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 415) << type;
  }
  for (const char* type : {"application/json", "application/json; charset=utf-8", "Application/JSON"}) {
    auto r = c->Post("/api/v1/validate", body, type);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200) << type << " " << r->body;
  }
}

TEST_F(Hostile, PipelinedAndKeptAliveRequestsAreAllAnswered) {
  start(quick_deadlines(dir));
  RawConnection c(srv->port());
  const std::string one = "GET /api/v1/health HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
  ASSERT_TRUE(c.send(one + one + one));
  const std::string got = c.receive_all(milliseconds(700));
  std::size_t answers = 0;
  for (std::size_t at = got.find("HTTP/1.1 200"); at != std::string::npos; at = got.find("HTTP/1.1 200", at + 1)) ++answers;
  EXPECT_EQ(answers, 3u);
  ASSERT_TRUE(c.send(one));  // the same connection, idle for 0.7 s: still open
  EXPECT_NE(c.receive_all(milliseconds(500)).find("HTTP/1.1 200"), std::string::npos);
  EXPECT_TRUE(c.closed_by_peer(milliseconds(2000)));  // idle past keep_alive_seconds: closed
}

}  // namespace
}  // namespace ftclab::testing

namespace ftclab::testing {
namespace {

// Defect 11 of the second round: on a server without a token any Host was
// taken (DNS rebinding: a page on another site reads everything through its
// own name), a page on another site could POST (no Origin check), and a POST
// without Content-Type was read as JSON.
class CrossSite : public ::testing::Test {
 protected:
  void start(std::vector<std::string> allowed = {}, std::string token = "") {
    server::ServerOptions o = options_for(dir);
    o.allowed_hosts = std::move(allowed);
    o.token = std::move(token);
    srv = std::make_unique<RunningServer>(std::move(o));
  }
  RawResponse get(const std::string& host, const std::string& extra = "") {
    return raw_request(srv->port(), "GET /api/v1/health HTTP/1.1\r\nHost: " + host + "\r\nConnection: close\r\n" + extra + "\r\n");
  }
  RawResponse post(const std::string& target, const std::string& headers, const std::string& body) {
    return raw_request(srv->port(), "POST " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(srv->port()) +
                                        "\r\nConnection: close\r\n" + headers +
                                        "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body);
  }
  TempDir dir;
  std::unique_ptr<RunningServer> srv;
};

TEST_F(CrossSite, HostMustNameTheServerWithoutAToken) {
  start();
  const std::string port = std::to_string(srv->port());
  for (const std::string& host : std::vector<std::string>{"127.0.0.1", "127.0.0.1:" + port, "localhost:" + port, "LOCALHOST", "[::1]:" + port})
    EXPECT_EQ(get(host).status, 200) << host;
  for (const std::string& host : std::vector<std::string>{"evil.example", "evil.example:" + port, "127.0.0.1.evil.example", "[::1", "a b"}) {
    const RawResponse r = get(host);
    EXPECT_EQ(r.status, 403) << host;
    EXPECT_EQ(error_body(r)["code"], "cross_site") << host;
  }
  EXPECT_EQ(raw_request(srv->port(), "GET /api/v1/health HTTP/1.0\r\n\r\n").status, 200);  // no Host: no browser
}

TEST_F(CrossSite, AllowedHostsAndATokenAcceptOtherNames) {
  start({"ftclab.example"});
  EXPECT_EQ(get("ftclab.example:8080").status, 200);
  EXPECT_EQ(get("other.example").status, 403);
  srv.reset();
  start({}, "secret");  // the token is the check: any Host, but no API without it
  EXPECT_EQ(get("other.example").status, 200);  // health needs no token
  EXPECT_EQ(raw_request(srv->port(), request("GET", "/api/v1/jobs")).status, 401);
}

TEST_F(CrossSite, APageOnAnotherSiteCannotPost) {
  start({"trusted.example"});
  const std::string port = std::to_string(srv->port());
  const std::string json_type = "Content-Type: application/json\r\n";
  const std::string body = R"({"kind": "simulate", "spec": {"simulation": {"duration": 0.2}, "evaluation": {"settle_time": 0.1}}})";
  for (const std::string& origin : std::vector<std::string>{"http://evil.example", "http://localhost:1", "null", "http://127.0.0.1:" + port + ".evil"}) {
    const RawResponse r = post("/api/v1/jobs", json_type + "Origin: " + origin + "\r\n", body);
    EXPECT_EQ(r.status, 403) << origin;
    EXPECT_EQ(error_body(r)["code"], "cross_site") << origin;
  }
  EXPECT_EQ(post("/api/v1/jobs/1/cancel", "Origin: http://evil.example\r\n", "").status, 403);
  // The server's own page, a trusted name, and clients that send no Origin.
  EXPECT_EQ(post("/api/v1/jobs", json_type + "Origin: http://127.0.0.1:" + port + "\r\n", body).status, 201);
  EXPECT_EQ(post("/api/v1/jobs", json_type + "Origin: https://trusted.example:8443\r\n", body).status, 201);
  EXPECT_EQ(post("/api/v1/jobs", json_type, body).status, 201);
}

TEST_F(CrossSite, ABodyMustSayItIsJson) {
  start();
  const std::string body = R"({"kind": "simulate", "spec": {}})";
  for (const std::string& type : {std::string(), std::string("Content-Type: text/plain\r\n"), std::string("Content-Type: application/x-www-form-urlencoded\r\n")}) {
    const RawResponse r = post("/api/v1/jobs", type, body);
    EXPECT_EQ(r.status, 415) << type;
    EXPECT_EQ(error_body(r)["code"], "unsupported_media_type") << type;
  }
  EXPECT_EQ(post("/api/v1/jobs/12345/cancel", "", "").status, 404);  // an empty POST needs no type
}

}  // namespace
}  // namespace ftclab::testing
