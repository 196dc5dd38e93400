// The service's own handling of connections, around cpp-httplib 0.11.
//
// cpp-httplib gives each connection a thread from its first byte, reads the
// request head with a timeout per read only (a client that sends one byte
// every few seconds is never timed out), and has no limit on the number or
// total size of header lines. The gate takes each accepted socket instead:
//
//  - one poller thread (epoll) collects the request head (request line and
//    headers) of every connection without a thread per connection, within a
//    deadline for the whole head, and answers 408 (too slow), 414 (request
//    line too long), 431 (too many or too large headers), 400 (bad
//    Content-Length), 413 (declared body too large) or 503 (too many
//    connections) and closes;
//  - then the body its Content-Length declares, within a deadline from the
//    end of the head (408 after), so that a slow body holds no thread
//    either; only complete requests go to the worker threads, which run
//    cpp-httplib's request processing on a stream that replays them (a
//    chunked body, of no declared length, is read there, within the same
//    deadline);
//  - a kept-alive connection goes back to the poller between requests, so an
//    idle client holds no thread.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <httplib.h>

namespace ftclab::server {

struct ConnectionLimits {
  int max_connections = 512;           // open at once in the process; beyond: 503 and close
  double head_seconds = 10.0;          // request line and headers complete within this, from their first byte
  double body_seconds = 60.0;          // the body complete within this, from the end of the head
  double read_seconds = 10.0;          // longest wait for any one read of the body
  double write_seconds = 30.0;         // longest wait for any one write of the response
  double keep_alive_seconds = 5.0;     // an idle kept-alive connection is closed after this
  int keep_alive_requests = 1000;      // requests on one connection
  std::size_t max_request_line = 8192;      // bytes; beyond: 414
  std::size_t max_header_bytes = 65536;     // whole head; beyond: 431
  int max_header_count = 100;               // header lines; beyond: 431
  std::size_t max_body_bytes = 8u << 20;    // a larger Content-Length: 413 before the body is read
};

class ConnectionGate {
 public:
  // Processes one complete request on the stream (cpp-httplib's
  // Server::process_request); sets `closed` when the client asked to close.
  using Process = std::function<bool(httplib::Stream& stream, bool close_connection, bool& closed)>;
  // Called with the status of every request the gate answers itself.
  using Rejected = std::function<void(int status)>;

  ConnectionGate(ConnectionLimits limits, int workers, Process process, Rejected rejected);
  ~ConnectionGate();
  ConnectionGate(const ConnectionGate&) = delete;
  ConnectionGate& operator=(const ConnectionGate&) = delete;

  // Takes ownership of an accepted socket. Never blocks.
  void admit(int fd);
  // Closes every connection and joins the threads. Idempotent.
  void stop();
  // Connections open now (for /metrics and tests).
  int open_connections() const;

 private:
  struct Connection;
  using Clock = std::chrono::steady_clock;

  void poll_loop();
  void work_loop();
  void on_readable(Connection& c);
  // A complete head, or the status that refuses it (0: not complete yet).
  int check_head(Connection& c) const;
  // Hands a connection to the poller (closed by stop() when stopping).
  void watch(std::unique_ptr<Connection> c);
  void to_poller(std::unique_ptr<Connection> c);
  // Answers `status` with a JSON error and shuts down the sending side.
  void reject(Connection& c, int status, const char* code, const char* message);
  // After reject(): the poller drops the client's input for a while, then closes.
  void linger(std::unique_ptr<Connection> c);
  bool drain(Connection& c);
  void close_connection(std::unique_ptr<Connection> c);

  ConnectionLimits limits_;
  Process process_;
  Rejected rejected_;
  int epoll_fd_ = -1;
  int wake_fd_ = -1;  // eventfd: wakes the poller on stop
  std::mutex stop_mutex_;
  mutable std::mutex mutex_;
  std::condition_variable work_ready_;
  std::map<int, std::unique_ptr<Connection>> polled_;  // by fd: waiting for a head
  std::deque<std::unique_ptr<Connection>> ready_;      // complete heads, for the workers
  int open_ = 0;
  bool stopping_ = false;
  std::thread poller_;
  std::vector<std::thread> workers_;
};

}  // namespace ftclab::server
