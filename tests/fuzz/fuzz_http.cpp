// The HTTP request path, in process: raw request bytes from the fuzzer go
// through a socketpair into a real Server (its connection gate, cpp-httplib's
// request processing, authentication, routing and every handler, on a real
// store in a temporary data folder), exactly as bytes from an accepted
// socket would. The server is never run(): no job executes, but the store
// holds a finished simulate job and a finished campaign made at start-up, so
// that result, samples, history and trace routes answer with real data.
//
// The invariant, checked on every input: the server neither crashes nor
// hangs; every response is a well-formed HTTP/1.1 response whose status is
// 1xx (interim), 2xx, 3xx or 4xx (a 5xx is a failure: the store is never
// damaged here); a body that says it is JSON is valid UTF-8 JSON, and an
// error (4xx) body is {"error": {"code", "message", "path"}} with a JSON
// Pointer path; no response carries a file from outside the web folder.
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>
#include <zlib.h>

#include <httplib.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <thread>

#include "core/util/fnv1a.hpp"
#include "core/util/json_parse.hpp"
#include "server/http_api.hpp"
#include "tests/fuzz/fuzz_check.hpp"

using nlohmann::json;
using namespace ftclab;
namespace fs = std::filesystem;

namespace {

constexpr const char* kToken = "fuzz-token";
constexpr const char* kSecret = "FTCLAB-FUZZ-SECRET-7f3a";  // in a file beside the web folder, never to be served

// The secret file's text: kSecret and a marker drawn at start-up. The marker
// is only ever compared by its hash, so the fuzzer cannot learn it and send
// it: a response that holds it served the file, whatever the request was.
struct SecretFile {
  std::string text;
  std::uint64_t hash;
};
const SecretFile& secret_file() {
  static const SecretFile f = [] {
    std::random_device random;
    char marker[17];
    std::snprintf(marker, sizeof marker, "%08x%08x", random(), random());
    const std::string text = std::string(kSecret) + marker;
    return SecretFile{text, fnv1a64(text)};
  }();
  return f;
}

bool holds_the_secret_file(const std::string& body) {
  const std::size_t n = secret_file().text.size();
  for (std::size_t at = body.find(kSecret); at != std::string::npos; at = body.find(kSecret, at + 1))
    if (body.size() - at >= n && fnv1a64(std::string_view(body).substr(at, n)) == secret_file().hash) return true;
  return false;
}

server::ServerOptions options_for(const fs::path& root) {
  server::ServerOptions o;
  o.port = 0;
  o.data_dir = (root / "data").string();
  o.web_dir = (root / "web").string();
  o.token = kToken;
  o.full_sync = false;
  o.http_threads = 2;
  o.limits.max_samples = 64;
  o.limits.max_steps = 5000;
  o.limits.max_total_steps = 200000;
  o.limits.max_evaluations = 50;
  o.limits.max_body_bytes = 64 << 10;
  o.limits.max_queued = 20;
  o.limits.max_trace_rows = 2000;
  o.connections.head_seconds = 2.0;
  o.connections.body_seconds = 2.0;
  o.connections.read_seconds = 2.0;
  o.connections.write_seconds = 2.0;
  o.connections.keep_alive_seconds = 2.0;
  o.connections.max_header_bytes = 16384;
  o.connections.max_header_count = 50;
  o.connections.max_request_line = 4096;
  return o;
}

// A finished simulate job (id 1) and a finished campaign (id 2), made by a
// server that runs them, before the fuzzed server opens the same folder.
void make_finished_jobs(const server::ServerOptions& o) {
  server::Server s(o);
  std::thread t([&] { s.run(); });
  s.wait_until_ready();
  httplib::Client c("127.0.0.1", s.port());
  c.set_bearer_token_auth(kToken);
  const char* jobs[] = {
      R"({"kind":"simulate","name":"fuzz seed","spec":{"simulation":{"duration":1,"dt":0.001},"evaluation":{"settle_time":0.5}}})",
      R"({"kind":"montecarlo","spec":{"samples":4,"scenario":{"simulation":{"duration":1,"dt":0.001},"evaluation":{"settle_time":0.5},"faults":[{"actuator":0,"start":0.2,"effectiveness":0.7}]},)"
      R"("dispersions":[{"path":"/faults/0/effectiveness","distribution":"uniform","low":0.2,"high":0.9}]}})",
  };
  for (const char* body : jobs) {
    const auto r = c.Post("/api/v1/jobs", body, "application/json");
    if (!r || r->status / 100 != 2) {
      std::fprintf(stderr, "fuzz_http: setup job refused: %d %s\n", r ? r->status : -1, r ? r->body.c_str() : "");
      std::abort();
    }
  }
  for (int i = 0; i < 600; ++i) {
    const auto r = c.Get("/api/v1/jobs");
    if (r && r->status == 200 && json::parse(r->body).dump().find("\"queued\"") == std::string::npos &&
        json::parse(r->body).dump().find("\"running\"") == std::string::npos)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  s.stop();
  t.join();
}

server::Server& the_server() {
  static std::unique_ptr<server::Server> server = [] {
    char tmpl[] = "/tmp/ftclab-fuzz-http-XXXXXX";
    const char* dir = ::mkdtemp(tmpl);
    if (!dir) std::abort();
    const fs::path root(dir);
    fs::create_directories(root / "web" / "assets");
    std::ofstream(root / "web" / "index.html") << "<!doctype html><title>ftclab</title>\n";
    std::ofstream(root / "web" / "assets" / "app.js") << "export const x = 1;\n";
    std::ofstream(root / "secret.txt") << secret_file().text << "\n";
    const server::ServerOptions o = options_for(root);
    make_finished_jobs(o);
    // Removed at a normal exit (after the server, whose destructor runs
    // first); after a crash it stays for inspection.
    static fs::path folder = root;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(folder, ec);
    });
    return std::make_unique<server::Server>(o);
  }();
  return *server;
}

// Sends `request` on a fresh connection, closes the sending side, and reads
// the server's answer until it closes.
std::string exchange(server::Server& s, std::string_view request) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, fds) != 0) std::abort();
  s.serve_connection(fds[1]);
  const int fd = fds[0];
  std::string answer;
  std::size_t sent = 0;
  bool write_open = true;
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  for (;;) {
    if (write_open && sent == request.size()) {
      ::shutdown(fd, SHUT_WR);
      write_open = false;
    }
    pollfd p{fd, static_cast<short>(POLLIN | (write_open ? POLLOUT : 0)), 0};
    const int ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count());
    if (ms <= 0) fuzz::contract_broken("the server did not close the connection within 20 s", answer);
    if (::poll(&p, 1, ms) < 0) continue;
    if (p.revents & POLLOUT) {
      const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
      if (n > 0) sent += static_cast<std::size_t>(n);
      else if (n < 0 && errno != EAGAIN && errno != EINTR) write_open = false;  // the server closed: it may have answered
    }
    if (p.revents & (POLLIN | POLLHUP | POLLERR)) {
      char buf[65536];
      const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
      if (n > 0) answer.append(buf, static_cast<std::size_t>(n));
      else if (n == 0 || (errno != EAGAIN && errno != EINTR)) break;
    }
  }
  ::close(fd);
  return answer;
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string header(std::string_view head, std::string_view name) {
  const std::string h = lower(head);
  const std::string key = "\r\n" + lower(name) + ":";
  const std::size_t at = h.find(key);
  if (at == std::string::npos) return "";
  std::size_t v = at + key.size();
  const std::size_t e = head.find("\r\n", v);
  while (v < e && (head[v] == ' ' || head[v] == '\t')) ++v;
  return std::string(head.substr(v, e - v));
}

std::string gunzip(const std::string& in) {
  z_stream z{};
  if (inflateInit2(&z, 16 + MAX_WBITS) != Z_OK) std::abort();
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(in.size());
  std::string out;
  char buf[65536];
  int r = Z_OK;
  while (r == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    r = inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  FTCLAB_FUZZ_CHECK(r == Z_STREAM_END, "a gzip body that does not inflate");
  return out;
}

// De-chunks a chunked body starting at `at`; returns the end of the message.
std::size_t dechunk(const std::string& a, std::size_t at, std::string& body) {
  for (;;) {
    const std::size_t eol = a.find("\r\n", at);
    FTCLAB_FUZZ_CHECK(eol != std::string::npos, "a chunk size line cut short: " + a);
    const unsigned long n = std::strtoul(a.substr(at, eol - at).c_str(), nullptr, 16);
    at = eol + 2;
    if (n == 0) {
      const std::size_t trailer_end = a.find("\r\n", at);
      FTCLAB_FUZZ_CHECK(trailer_end != std::string::npos, "a chunked body without its end");
      return trailer_end + 2;
    }
    FTCLAB_FUZZ_CHECK(at + n + 2 <= a.size(), "a chunk cut short");
    body.append(a, at, n);
    at += n + 2;
  }
}

// `secret_may_echo`: the request itself carries the secret's text (the fuzzer
// learns it from this very comparison), so an error message that quotes the
// request may quote it back; the file is served only if it was not asked for.
void check_body(int status, const std::string& head, const std::string& body, bool secret_may_echo) {
  FTCLAB_FUZZ_CHECK(!holds_the_secret_file(body), "a file from outside the web folder was served");
  FTCLAB_FUZZ_CHECK(secret_may_echo || body.find(kSecret) == std::string::npos,
                    "a file from outside the web folder was served (or its first words)");
  if (lower(header(head, "Content-Type")).find("json") == std::string::npos) {
    FTCLAB_FUZZ_CHECK(status < 400 || body.empty(), "an error body that is not JSON: " + head);
    return;
  }
  FTCLAB_FUZZ_CHECK(is_valid_utf8(body), body);
  json doc;
  try {
    doc = parse_json_text(body, JsonTextOptions{"", "a response", 512});
  } catch (const SpecError& e) {
    fuzz::contract_broken("a JSON response body that does not parse",
                          std::string(e.what()) + "\n  its head:\n" + head + "  its body:\n" + body.substr(0, 500));
  }
  if (status >= 400) {
    const json* error = doc.is_object() && doc.contains("error") ? &doc["error"] : nullptr;
    FTCLAB_FUZZ_CHECK(error && error->is_object() && error->value("code", json()).is_string() &&
                          error->value("message", json()).is_string() && error->value("path", json()).is_string(),
                      body);
    FTCLAB_FUZZ_CHECK(fuzz::is_json_pointer((*error)["path"].get<std::string>()), body);
  }
}

// Every response in the server's answer, one after the other (pipelined
// requests get one each; a HEAD request's response has no body).
void check_answer(const std::string& a, bool may_have_head, bool secret_may_echo) {
  std::size_t at = 0;
  while (at < a.size()) {
    FTCLAB_FUZZ_CHECK(a.compare(at, 9, "HTTP/1.1 ") == 0, a.substr(at, 200));
    const std::size_t head_end = a.find("\r\n\r\n", at);
    FTCLAB_FUZZ_CHECK(head_end != std::string::npos, a.substr(at, 200));
    const std::string head = a.substr(at, head_end + 2 - at);
    const int status = std::atoi(head.c_str() + 9);
    FTCLAB_FUZZ_CHECK((status >= 100 && status < 200) || (status >= 200 && status < 500), head);
    at = head_end + 4;
    if (status < 200) continue;  // 100 Continue: the real response follows
    std::string body;
    if (lower(header(head, "Transfer-Encoding")).find("chunked") != std::string::npos) {
      at = dechunk(a, at, body);
    } else {
      const std::string length = header(head, "Content-Length");
      const std::size_t n = length.empty() ? 0 : std::strtoull(length.c_str(), nullptr, 10);
      if (may_have_head && n > 0 && (a.size() - at < n || a.compare(at, 9, "HTTP/1.1 ") == 0)) continue;  // HEAD
      FTCLAB_FUZZ_CHECK(a.size() - at >= n, "a body shorter than its Content-Length: " + head);
      body = a.substr(at, n);
      at += n;
    }
    if (lower(header(head, "Content-Encoding")) == "gzip") body = gunzip(body);
    check_body(status, head, body, secret_may_echo);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  (void)the_server();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view request(reinterpret_cast<const char*>(data), size);
  const std::string answer = exchange(the_server(), request);
  const std::string l = lower(request);
  // Any "head " may be a request line: the server can meet one after
  // whitespace or bytes that a fuzzed request left behind.
  check_answer(answer, l.find("head ") != std::string::npos, request.find(kSecret) != std::string_view::npos);
  return 0;
}
