#include "server/connection_gate.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <utility>

#include "core/util/json_text.hpp"
#include "server/errors.hpp"

namespace ftclab::server {

struct ConnectionGate::Connection {
  int fd = -1;
  std::string buffer;   // bytes received and not yet consumed by a request
  std::size_t pos = 0;  // consumed prefix of `buffer`
  Clock::time_point deadline;
  bool head_started = false;  // false: an idle kept-alive connection
  bool body_pending = false;  // the head is complete, its Content-Length body not yet
  // The request handed to a worker: where it ends in `buffer` (its head and
  // declared body), or chunked (its end is found by reading the chunks).
  std::size_t request_end = 0;
  bool chunked = false;
  bool peer_closed = false;  // the client shut its side: what it sent is still answered, then the connection closes
  int served = 0;             // requests answered on this connection
  std::size_t drain_left = 0;  // > 0: answered and closing; input read and dropped until then
};

namespace {

using Clock = std::chrono::steady_clock;

int milliseconds_until(Clock::time_point t) {
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return static_cast<int>(std::clamp<long long>(ms, 0, 24 * 3600 * 1000));
}

Clock::time_point after(double seconds) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

// Waits until the socket is ready for `events`, at most `ms` milliseconds.
bool wait_for(int fd, short events, int ms) {
  pollfd p{fd, events, 0};
  for (;;) {
    const int r = ::poll(&p, 1, ms);
    if (r > 0) return true;
    if (r == 0 || errno != EINTR) return false;
  }
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  const int r = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len)
                     : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  if (r != 0) return;
  char text[INET6_ADDRSTRLEN] = {};
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

bool iequals_prefix(std::string_view line, std::string_view name) {
  if (line.size() < name.size()) return false;
  for (std::size_t i = 0; i < name.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(line[i])) != name[i]) return false;
  return true;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The "Expect: 100-continue" line of a request head (its offset and length,
// with its CRLF), or an offset of npos.
std::pair<std::size_t, std::size_t> expect_continue_line(std::string_view head) {
  for (std::size_t at = head.find("\r\n"); at != std::string_view::npos && at + 2 < head.size();) {
    const std::size_t end = head.find("\r\n", at + 2);
    if (end == std::string_view::npos) break;
    const std::string_view line = head.substr(at + 2, end - at - 2);
    if (iequals_prefix(line, "expect:")) {
      std::string value(trimmed(line.substr(7)));
      for (char& ch : value) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (value == "100-continue") return {at + 2, end - at};
    }
    at = end;
  }
  return {std::string_view::npos, 0};
}

const char* reason_phrase(int status) {
  switch (status) {
    case 400: return "Bad Request";
    case 408: return "Request Timeout";
    case 413: return "Payload Too Large";
    case 414: return "URI Too Long";
    case 431: return "Request Header Fields Too Large";
    case 503: return "Service Unavailable";
    default: return "Error";
  }
}

// The request's stream for cpp-httplib: first the bytes the poller has read
// (the head, perhaps more), then the socket, every read bounded by the
// body's deadline.
class GateStream final : public httplib::Stream {
 public:
  GateStream(std::string& buffer, std::size_t& pos, int fd, Clock::time_point deadline, int read_ms, int write_ms)
      : buffer_(buffer), pos_(pos), fd_(fd), deadline_(deadline), read_ms_(read_ms), write_ms_(write_ms) {}

  bool is_readable() const override { return pos_ < buffer_.size() || wait_readable(); }
  bool is_writable() const override { return wait_for(fd_, POLLOUT, write_ms_); }

  ssize_t read(char* ptr, size_t size) override {
    if (pos_ < buffer_.size()) {
      const std::size_t n = std::min(size, buffer_.size() - pos_);
      std::memcpy(ptr, buffer_.data() + pos_, n);
      pos_ += n;
      return static_cast<ssize_t>(n);
    }
    for (;;) {
      if (!wait_readable()) return -1;
      const ssize_t n = ::recv(fd_, ptr, size, MSG_DONTWAIT);
      if (n >= 0 || (errno != EINTR && errno != EAGAIN)) return n;
    }
  }
  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      if (!is_writable()) return -1;
      const ssize_t n = ::send(fd_, ptr, size, MSG_DONTWAIT | MSG_NOSIGNAL);
      if (n >= 0 || (errno != EINTR && errno != EAGAIN)) return n;
    }
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, false, ip, port); }
  socket_t socket() const override { return fd_; }

 private:
  bool wait_readable() const { return wait_for(fd_, POLLIN, std::min(read_ms_, milliseconds_until(deadline_))); }

  std::string& buffer_;
  std::size_t& pos_;
  int fd_;
  Clock::time_point deadline_;
  int read_ms_, write_ms_;
};

int ms(double seconds) { return static_cast<int>(std::clamp(seconds * 1000.0, 0.0, 86400e3)); }

}  // namespace

ConnectionGate::ConnectionGate(ConnectionLimits limits, int workers, Process process, Rejected rejected)
    : limits_(limits), process_(std::move(process)), rejected_(std::move(rejected)) {
  epoll_fd_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_fd_ < 0 || wake_fd_ < 0) throw std::runtime_error(std::string("cannot create the connection poller: ") + std::strerror(errno));
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.fd = wake_fd_;
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, wake_fd_, &ev);
  poller_ = std::thread([this] { poll_loop(); });
  for (int i = 0; i < std::max(1, workers); ++i) workers_.emplace_back([this] { work_loop(); });
}

ConnectionGate::~ConnectionGate() {
  stop();
  ::close(epoll_fd_);
  ::close(wake_fd_);
}

void ConnectionGate::stop() {
  const std::lock_guard<std::mutex> serial(stop_mutex_);  // Server::stop and run() may both call it
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t w = ::write(wake_fd_, &one, sizeof one);
  work_ready_.notify_all();
  if (poller_.joinable()) poller_.join();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
  std::map<int, std::unique_ptr<Connection>> polled;
  std::deque<std::unique_ptr<Connection>> ready;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    polled.swap(polled_);
    ready.swap(ready_);
  }
  for (auto& [fd, c] : polled) close_connection(std::move(c));
  for (auto& c : ready) close_connection(std::move(c));
}

int ConnectionGate::open_connections() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return open_;
}

void ConnectionGate::admit(int fd) {
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  auto c = std::make_unique<Connection>();
  c->fd = fd;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (!stopping_ && open_ < limits_.max_connections) {
      ++open_;
      c->deadline = after(limits_.head_seconds);  // a new connection is a request on its way
      c->head_started = true;
      epoll_event ev{};
      ev.events = EPOLLIN | EPOLLRDHUP;
      ev.data.fd = fd;
      polled_[fd] = std::move(c);
      ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev);
      return;
    }
  }
  reject(*c, 503, "unavailable", "too many connections; try again shortly");
  ::close(fd);
}

void ConnectionGate::watch(std::unique_ptr<Connection> c) {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) {
    ready_.push_back(std::move(c));  // closed by stop()
    return;
  }
  const int fd = c->fd;
  epoll_event ev{};
  ev.events = EPOLLIN | EPOLLRDHUP;
  ev.data.fd = fd;
  polled_[fd] = std::move(c);
  ::epoll_ctl(epoll_fd_, EPOLL_CTL_ADD, fd, &ev);
}

void ConnectionGate::to_poller(std::unique_ptr<Connection> c) {
  c->head_started = c->pos < c->buffer.size();
  c->body_pending = false;
  c->deadline = after(c->head_started ? limits_.head_seconds : limits_.keep_alive_seconds);
  watch(std::move(c));
}

void ConnectionGate::close_connection(std::unique_ptr<Connection> c) {
  ::close(c->fd);
  const std::lock_guard<std::mutex> lock(mutex_);
  --open_;
}

void ConnectionGate::reject(Connection& c, int status, const char* code, const char* message) {
  const std::string body = json_text(error_json(code, message), 2) + "\n";
  const std::string response = "HTTP/1.1 " + std::to_string(status) + " " + reason_phrase(status) +
                               "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                               "\r\nConnection: close\r\n\r\n" + body;
  // Best effort and never blocking: the client may be the one that stalls.
  [[maybe_unused]] const ssize_t n = ::send(c.fd, response.data(), response.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
  ::shutdown(c.fd, SHUT_WR);
  if (rejected_) rejected_(status);
}

void ConnectionGate::linger(std::unique_ptr<Connection> c) {
  // Closing a socket with unread input resets the connection, and the reset
  // can destroy the answer before the client has read it (a client still
  // sending a too-large body sees only "connection reset"). So the poller
  // reads and drops what the client still sends, up to a bound and a short
  // deadline, and closes after.
  c->drain_left = 4 * limits_.max_body_bytes + limits_.max_header_bytes;
  c->buffer.clear();
  c->buffer.shrink_to_fit();
  c->pos = 0;
  c->head_started = false;
  c->deadline = after(2.0);
  watch(std::move(c));
}

// Reads and drops input of a lingering connection; false when it is done.
bool ConnectionGate::drain(Connection& c) {
  char sink[16384];
  for (;;) {
    const ssize_t n = ::recv(c.fd, sink, std::min(sizeof sink, c.drain_left), MSG_DONTWAIT);
    if (n > 0) {
      c.drain_left -= std::min(c.drain_left, static_cast<std::size_t>(n));
      if (c.drain_left == 0) return false;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    return n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
  }
}

int ConnectionGate::check_head(Connection& c) const {
  // RFC 9112 2.2: empty lines before a request line are ignored.
  while (c.buffer.compare(c.pos, 2, "\r\n") == 0) c.pos += 2;
  const std::string_view data(c.buffer.data() + c.pos, c.buffer.size() - c.pos);
  const std::size_t line_end = data.find("\r\n");
  if (line_end == std::string_view::npos) return data.size() > limits_.max_request_line ? 414 : 0;
  if (line_end > limits_.max_request_line) return 414;
  const std::size_t head_end = data.find("\r\n\r\n");
  if (head_end == std::string_view::npos) return data.size() > limits_.max_header_bytes ? 431 : 0;
  if (head_end + 4 > limits_.max_header_bytes) return 431;

  int count = 0;
  bool has_length = false, chunked = false;
  unsigned long long length = 0;
  std::vector<std::pair<std::size_t, std::size_t>> ranges;  // Range lines (offset in data, length with CRLF)
  for (std::size_t at = line_end + 2; at < head_end + 2;) {
    const std::size_t end = data.find("\r\n", at);
    const std::string_view line = data.substr(at, end - at);
    ranges.emplace_back(at, end + 2 - at);
    if (!iequals_prefix(line, "range:")) ranges.pop_back();
    at = end + 2;
    if (++count > limits_.max_header_count) return 431;
    if (iequals_prefix(line, "content-length:")) {
      const std::string_view v = trimmed(line.substr(15));
      unsigned long long parsed = 0;
      if (v.empty() || v.size() > 19 || !std::all_of(v.begin(), v.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
        return 400;
      for (char ch : v) parsed = parsed * 10 + static_cast<unsigned long long>(ch - '0');
      if (has_length && parsed != length) return 400;
      has_length = true;
      length = parsed;
    } else if (iequals_prefix(line, "transfer-encoding:")) {
      // Only chunked frames a body (RFC 9112 6.1); anything else (identity,
      // gzip, a list) would leave the request's end unknown.
      std::string value(trimmed(line.substr(18)));
      for (char& ch : value) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      if (value != "chunked" || chunked) return 400;
      chunked = true;
    }
  }
  if (has_length && chunked) return 400;  // RFC 9112 6.3: a smuggling vector
  if (has_length && length > limits_.max_body_bytes) return 413;
  if (!ranges.empty()) {
    // No partial content: a Range header goes (RFC 9110 14.2 lets a server
    // ignore it), because cpp-httplib cut even error answers to an invalid
    // range (a 416 with a slice of its JSON body). Then the head is read again.
    for (auto it = ranges.rbegin(); it != ranges.rend(); ++it) c.buffer.erase(c.pos + it->first, it->second);
    return check_head(c);
  }
  // A declared body is collected here too, so that a slow body holds no
  // worker thread; its deadline runs from the end of the head. (A chunked
  // body goes to a worker as it comes, bounded by the same deadline there.)
  if (has_length && data.size() < head_end + 4 + length) {
    if (!c.body_pending) {
      c.body_pending = true;
      c.deadline = after(limits_.body_seconds);
      const auto [at, size] = expect_continue_line(data.substr(0, head_end + 4));
      if (at != std::string_view::npos) {
        // The client waits for this before it sends the body; the line goes,
        // so that the request's processing does not send it a second time.
        static constexpr std::string_view kContinue = "HTTP/1.1 100 Continue\r\n\r\n";
        [[maybe_unused]] const ssize_t n = ::send(c.fd, kContinue.data(), kContinue.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
        c.buffer.erase(c.pos + at, size);
      }
    }
    return 0;
  }
  c.body_pending = false;
  c.request_end = c.pos + head_end + 4 + (has_length ? length : 0);  // data starts at pos
  c.chunked = chunked;
  return 1;
}

void ConnectionGate::on_readable(Connection& c) {
  // Read no more than the largest head and body allow (what follows them is
  // kept for the next request).
  char chunk[16384];
  while (c.buffer.size() - c.pos <= limits_.max_header_bytes + limits_.max_body_bytes) {
    const ssize_t n = ::recv(c.fd, chunk, sizeof chunk, MSG_DONTWAIT);
    if (n > 0) {
      if (!c.head_started) {
        c.head_started = true;
        c.deadline = after(limits_.head_seconds);
      }
      c.buffer.append(chunk, static_cast<std::size_t>(n));
      continue;
    }
    if (n == 0) {
      c.peer_closed = true;  // a complete request sent before the end is still served
      return;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      c.head_started = false;
      c.deadline = Clock::time_point::min();
    }
    break;
  }
}

void ConnectionGate::poll_loop() {
  epoll_event events[64];
  auto next_sweep = Clock::now();
  for (;;) {
    const int n = ::epoll_wait(epoll_fd_, events, 64, 100);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (stopping_) return;
    }
    for (int i = 0; i < n; ++i) {
      const int fd = events[i].data.fd;
      if (fd == wake_fd_) continue;
      Connection* c = nullptr;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        const auto it = polled_.find(fd);
        if (it != polled_.end()) c = it->second.get();
      }
      if (!c) continue;
      int verdict = -1;  // -1: close
      if (c->drain_left > 0) {
        if (drain(*c)) continue;
      } else {
        on_readable(*c);
        if (c->deadline != Clock::time_point::min()) verdict = check_head(*c);
        if (verdict == 0 && !c->peer_closed) continue;
        if (verdict == 0) verdict = -1;  // the client ended in the middle of a request (or between two)
      }
      std::unique_ptr<Connection> own;
      {
        const std::lock_guard<std::mutex> lock(mutex_);
        ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, fd, nullptr);
        own = std::move(polled_.at(fd));
        polled_.erase(fd);
        if (verdict == 1) {
          ready_.push_back(std::move(own));
          work_ready_.notify_one();
          continue;
        }
      }
      if (verdict == -1) {
        close_connection(std::move(own));
        continue;
      }
      if (verdict == 400) reject(*own, 400, "bad_request", "malformed request head (Content-Length or Transfer-Encoding)");
      if (verdict == 413) reject(*own, 413, "payload_too_large", "the declared body is larger than the service accepts");
      if (verdict == 414) reject(*own, 414, "uri_too_long", "the request line is too long");
      if (verdict == 431) reject(*own, 431, "header_too_large", "too many header fields, or too many header bytes");
      linger(std::move(own));
    }
    // Connections past their deadline: 408 if a request was on its way.
    if (Clock::now() < next_sweep) continue;
    next_sweep = Clock::now() + std::chrono::milliseconds(100);
    std::vector<std::unique_ptr<Connection>> expired;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      const auto now = Clock::now();
      for (auto it = polled_.begin(); it != polled_.end();) {
        if (it->second->deadline <= now) {
          ::epoll_ctl(epoll_fd_, EPOLL_CTL_DEL, it->first, nullptr);
          expired.push_back(std::move(it->second));
          it = polled_.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (auto& c : expired) {
      if (c->drain_left == 0 && c->head_started) {
        reject(*c, 408, "request_timeout",
               c->body_pending ? "the request body was not complete in time" : "the request head was not complete in time");
        linger(std::move(c));
      } else {
        close_connection(std::move(c));
      }
    }
  }
}

void ConnectionGate::work_loop() {
  for (;;) {
    std::unique_ptr<Connection> c;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      work_ready_.wait(lock, [&] { return stopping_ || !ready_.empty(); });
      if (stopping_) return;
      c = std::move(ready_.front());
      ready_.pop_front();
    }
    // Requests already complete in the buffer (pipelined) are served here.
    bool keep = true;
    while (keep) {
      GateStream stream(c->buffer, c->pos, c->fd, after(limits_.body_seconds), ms(limits_.read_seconds),
                        ms(limits_.write_seconds));
      const bool last = ++c->served >= limits_.keep_alive_requests;
      bool closed = false;
      bool ok = false;
      try {
        ok = process_(stream, last, closed);
      } catch (...) {
        ok = false;  // cpp-httplib handles handler exceptions; nothing else may end a worker
      }
      keep = ok && !closed && !last;
      // The next request starts where this one ends, whatever the processing
      // read of it: a body it left unread (a GET's, a refused POST's) is
      // skipped, never parsed as a request. A chunked body's end is the
      // processing's to find: the connection closes after it instead.
      if (c->chunked || c->peer_closed) keep = false;
      else c->pos = std::max(c->pos, std::min(c->request_end, c->buffer.size()));
      c->buffer.erase(0, c->pos);
      c->pos = 0;
      if (!keep) break;
      const int verdict = check_head(*c);
      if (verdict == 0) break;
      if (verdict != 1) {
        reject(*c, verdict, default_code(verdict).c_str(), "request refused");
        c->served = -1;  // answered: linger
        keep = false;
      }
    }
    if (keep) to_poller(std::move(c));
    else if (c->served < 0) linger(std::move(c));
    else close_connection(std::move(c));
  }
}

}  // namespace ftclab::server
