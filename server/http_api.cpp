// The service's lifecycle: the data folder and its lock, the store and the
// workers (Service), the HTTP layer (cpp-httplib behind the ConnectionGate)
// with the routes of api_routes.cpp, authentication, and run/stop.
#include "server/http_api.hpp"

#include "server/request_origin.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <httplib.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <mutex>
#include <thread>
#include <vector>

#include "core/util/json_text.hpp"
#include "server/api_routes.hpp"
#include "server/connection_gate.hpp"
#include "server/errors.hpp"
#include "server/http_exchange.hpp"
#include "server/service.hpp"

namespace ftclab::server {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

// Constant-time comparison of the presented token with the expected one.
bool same_token(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % std::max<std::size_t>(1, b.size())]);
  return diff == 0 && !b.empty();
}

// The path templates of the API, turned into cpp-httplib's regular expressions.
std::string route_regex(const std::string& path) {
  std::string out;
  for (std::size_t i = 0; i < path.size(); ++i) {
    const char c = path[i];
    if (c == '{') {
      const std::size_t end = path.find('}', i);
      const std::string name = path.substr(i + 1, end - i - 1);
      i = end;
      out += name == "kind" ? "([A-Za-z0-9_-]+)" : "([0-9]+)";  // a name, or a number (id, sample)
    } else if (c == '.') {
      out += "\\.";
    } else {
      out += c;
    }
  }
  return out;
}

// Accepted sockets go to the ConnectionGate (cpp-httplib calls
// process_and_close_socket for each, on its task queue: here inline in the
// accepting thread, as admit() never blocks), which hands complete requests
// back to cpp-httplib's request processing.
class HttpServer : public httplib::Server {
 public:
  HttpServer() {
    new_task_queue = [] { return new InlineQueue; };
  }
  // cpp-httplib listens with a backlog of 5 (compiled into Debian's library):
  // a burst of new connections overflows it and the clients then wait for SYN
  // retries (1 s, then 3 s). Linux takes a second listen() on the bound
  // socket as a new backlog.
  void widen_backlog(int n) { ::listen(svr_sock_, n); }
  void set_gate(ConnectionGate* gate) { gate_ = gate; }
  bool process(httplib::Stream& stream, bool close_connection, bool& closed) {
    return process_request(stream, close_connection, closed, nullptr);
  }

 private:
  struct InlineQueue final : httplib::TaskQueue {
    void enqueue(std::function<void()> fn) override { fn(); }
    void shutdown() override {}
  };
  bool process_and_close_socket(socket_t sock) override {
    gate_->admit(sock);
    return true;
  }
  ConnectionGate* gate_ = nullptr;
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

ConnectionLimits connection_limits(const ServerOptions& o) {
  ConnectionLimits c = o.connections;
  c.max_body_bytes = o.limits.max_body_bytes;
  return c;
}

}  // namespace

struct Server::Impl {
  Impl(const ServerOptions& o, const fs::path& data)
      : lock(data.string()),
        service(o, (data / "ftclab.db").string()),
        gate(connection_limits(o), std::max(2, o.http_threads),
             [this](httplib::Stream& st, bool close, bool& closed) { return http.process(st, close, closed); },
             [this](int status) { service.metrics.count_request(status); }) {
    http.set_gate(&gate);
  }

  DataLock lock;  // first: released last
  Service service;
  HttpServer http;
  ConnectionGate gate;
  std::mutex run_mutex;
  bool stopped = false, running = false;
  std::atomic<bool> listen_returned{false};
};

std::string default_web_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  std::vector<fs::path> candidates;
  if (!ec) candidates.push_back((exe.parent_path() / FTCLAB_WEB_INSTALL_FROM_BIN).lexically_normal());
  candidates.emplace_back(FTCLAB_WEB_BUILD_DIR);
  candidates.emplace_back(FTCLAB_WEB_SOURCE_DIR);
  for (const fs::path& dir : candidates)
    if (fs::is_regular_file(dir / "index.html", ec)) return dir.string();
  return "";
}

const std::vector<RouteInfo>& Server::routes() {
  static const std::vector<RouteInfo> r = [] {
    std::vector<RouteInfo> out;
    for (const ApiRoute& route : api_routes()) out.push_back(route.info);
    return out;
  }();
  return r;
}

Server::Server(ServerOptions options) : options_(std::move(options)) {
  const fs::path data = prepare_data_dir(options_.data_dir);
  impl_ = std::make_unique<Impl>(options_, data);
  recovered_ = impl_->service.store.recover_after_restart();
  Service& service = impl_->service;
  HttpServer& http = impl_->http;

  // Every handler answers errors as JSON; a 500 never shows internals, and
  // nothing a handler throws leaves it.
  const auto call = [&service](ApiHandler h, const httplib::Request& req, const std::string& body, httplib::Response& res) {
    try {
      h(service, req, body, res);
    } catch (const ApiError& e) {
      send_error(res, e);
    } catch (const SpecError& e) {
      send_error(res, invalid_spec(e, ""));
    } catch (const StoreCorrupt& e) {
      std::cerr << "ftclab serve: " << req.method << " " << req.path << ": store damaged: " << e.what() << std::endl;
      send_error(res, store_corrupt_error(e));
    } catch (const StorageError& e) {
      std::cerr << "ftclab serve: " << req.method << " " << req.path << ": " << e.what() << std::endl;
      send_error(res, storage_error(e));
    } catch (const std::exception& e) {
      std::cerr << "ftclab serve: " << req.method << " " << req.path << ": " << e.what() << std::endl;
      send_error(res, ApiError(500, "internal", "internal error (details in the server log)"));
    } catch (...) {
      send_error(res, ApiError(500, "internal", "internal error (details in the server log)"));
    }
  };
  const auto wrap = [call](ApiHandler h) {
    return [call, h](const httplib::Request& req, httplib::Response& res) { call(h, req, req.body, res); };
  };
  // POST bodies are read by the handler: cpp-httplib would otherwise wait for
  // a body that never comes when a client sends none and no Content-Length
  // (`curl -X POST URL`), and answer 400 after the read timeout.
  const std::size_t max_body = options_.limits.max_body_bytes;
  const auto wrap_reader = [call, max_body](ApiHandler h) {
    return [call, h, max_body](const httplib::Request& req, httplib::Response& res, const httplib::ContentReader& reader) {
      std::string body;
      const bool has_body = req.has_header("Content-Length") || req.get_header_value("Transfer-Encoding").find("chunked") != std::string::npos;
      if (has_body) {
        try {
          require_json_content_type(req);  // before reading a body that would be refused
        } catch (const ApiError& e) {
          send_error(res, e);
          return;
        }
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
      call(h, req, body, res);
    };
  };
  for (const ApiRoute& r : api_routes()) {
    const std::string re = route_regex(r.info.path);
    if (r.info.method == "GET") http.Get(re, wrap(r.handler));
    else if (r.info.method == "POST") http.Post(re, wrap_reader(r.handler));
    else if (r.info.method == "DELETE") http.Delete(re, wrap(r.handler));
  }
  http.Get("/.*", wrap(static_file_handler()));  // the results page's files, after every API route

  http.set_payload_max_length(options_.limits.max_body_bytes);
  http.set_keep_alive_max_count(static_cast<std::size_t>(options_.connections.keep_alive_requests));
  http.set_keep_alive_timeout(static_cast<time_t>(options_.connections.keep_alive_seconds));

  const std::string token = options_.token;
  const RequestOrigin origin(options_.host, options_.allowed_hosts, !token.empty());
  http.set_pre_routing_handler([token, origin](const httplib::Request& req, httplib::Response& res) {
    // Debian's cpp-httplib is built with Brotli and prefers it, at quality 11:
    // seconds for a megabyte (the page's plotting library, a long trace).
    // Offer it gzip only. (The request object is cpp-httplib's own, not const.)
    auto& headers = const_cast<httplib::Request&>(req).headers;
    const std::string accepted = req.get_header_value("Accept-Encoding");
    headers.erase("Accept-Encoding");
    if (accepted.find("gzip") != std::string::npos) headers.emplace("Accept-Encoding", "gzip");
    // Range is ignored (RFC 9110 14.2 allows it): every answer is the whole
    // document. cpp-httplib 0.11 answers a Range on a streamed body
    // (samples.csv, history.csv) with a multipart/byteranges header and no
    // body at all, a malformed response (found by tests/fuzz/fuzz_http).
    headers.erase("Range");
    const_cast<httplib::Request&>(req).ranges.clear();  // parsed from the header before this handler
    if (const auto why = origin.refusal(req.get_header_value("Host"), req.get_header_value("Origin"))) {
      send_error(res, ApiError(403, "cross_site", *why));
      return httplib::Server::HandlerResponse::Handled;
    }
    if (token.empty() || req.path.rfind("/api/", 0) != 0 || req.path == "/api/v1/health" ||
        req.path == "/api/v1/schemas" || req.path.rfind("/api/v1/schemas/", 0) == 0)  // editors fetch schemas without a token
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
  // malformed request) get the same JSON error body. cpp-httplib calls this
  // outside its exception handling: it must not throw.
  http.set_error_handler([](const httplib::Request& req, httplib::Response& res) noexcept {
    if (!res.body.empty()) return;
    try {
      std::string message = "HTTP status " + std::to_string(res.status);
      if (res.status == 400) message = "malformed request";
      if (res.status == 404) message = "no route " + req.method + " " + req.path;
      if (res.status == 413) message = "the request body is too large";
      if (res.status == 414) message = "the request URI is too long";
      res.set_content(json_text(error_json(default_code(res.status), message), 2) + "\n", kJsonType);
    } catch (...) {
      res.body.clear();  // out of memory: the status line alone
    }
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
  http.set_logger([&service, log](const httplib::Request& req, const httplib::Response& res) {
    service.metrics.count_request(res.status);
    if (log) std::cerr << req.method << " " << req.target << " " << res.status << " " << res.body.size() << "\n";
  });

  // SO_REUSEADDR only: httplib's default also sets SO_REUSEPORT, with which a
  // second server binds the same port and the kernel splits the connections
  // between the two (jobs appear and vanish). Now that bind fails.
  http.set_socket_options([](socket_t sock) {
    int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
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
  impl_->service.pool.start();
  impl_->http.listen_after_bind();
  impl_->listen_returned.store(true);
  impl_->gate.stop();
  impl_->service.pool.stop();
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
  impl_->gate.stop();
  impl_->service.pool.stop();
}

int Server::open_connections() const { return impl_->gate.open_connections(); }

void Server::serve_connection(int fd) { impl_->gate.admit(fd); }

}  // namespace ftclab::server
