// A raw HTTP/1.1 client for hostile-input tests: it sends exactly the bytes
// it is given (no encoding, no header checks), so that a test can send what a
// well-behaved client library would refuse to.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>

namespace ftclab::testing {

struct RawResponse {
  int status = -1;       // -1: no status line (closed, timed out)
  std::string headers;   // the header block, as received
  std::string body;
};

// A connected loopback socket, closed at scope exit.
class RawConnection {
 public:
  explicit RawConnection(int port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<uint16_t>(port));
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
      ::close(fd_);
      fd_ = -1;
    }
  }
  ~RawConnection() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;

  bool ok() const { return fd_ >= 0; }
  // Sends all of `bytes`; false when the peer has closed.
  bool send(const std::string& bytes) {
    std::size_t sent = 0;
    while (sent < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + sent, bytes.size() - sent, MSG_NOSIGNAL);
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    return true;
  }
  // Ends the sending side (the peer reads an end of stream).
  void shutdown_write() { ::shutdown(fd_, SHUT_WR); }
  // Everything the peer sends until it closes or `timeout` passes.
  std::string receive_all(std::chrono::milliseconds timeout) {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + timeout;
    char buf[65536];
    for (;;) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
    }
    return out;
  }
  // Whether the peer has closed the connection (waiting at most `timeout`).
  bool closed_by_peer(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return false;
    char c;
    return ::recv(fd_, &c, 1, MSG_PEEK) <= 0;
  }

 private:
  int fd_ = -1;
};

inline RawResponse parse_raw_response(const std::string& text) {
  RawResponse r;
  const std::size_t head_end = text.find("\r\n\r\n");
  if (text.rfind("HTTP/1.", 0) != 0 || text.size() < 12) return r;
  r.status = std::atoi(text.c_str() + 9);
  r.headers = text.substr(0, head_end == std::string::npos ? text.size() : head_end);
  if (head_end != std::string::npos) r.body = text.substr(head_end + 4);
  return r;
}

// One request on a new connection; the whole response (the request should
// say `Connection: close`).
inline RawResponse raw_request(int port, const std::string& bytes,
                               std::chrono::milliseconds timeout = std::chrono::seconds(15)) {
  RawConnection c(port);
  if (!c.ok() || !c.send(bytes)) return {};
  return parse_raw_response(c.receive_all(timeout));
}

}  // namespace ftclab::testing
