// Which requests may come from where: the rule against cross-site requests
// and DNS rebinding (docs/server.md, "Cross-site requests").
//
// - Host: on a server without a token, the Host header must name this server
//   (localhost, 127.0.0.1, ::1, the --host address unless it is a wildcard,
//   and every --allow-host name), with any port. A page on another site that
//   rebinds its own name to 127.0.0.1 sends its own name, and is refused. A
//   request with no Host (HTTP/1.0, a raw client) is no browser's, and passes.
//   With a token the token is the check: a page cannot know it.
// - Origin: a browser names the page behind every cross-site request (and
//   every POST); when the header is there, it must be this server's own
//   origin (the Host the request was sent to) or name an --allow-host host:
//   a page on another port of localhost is another site.
//   Command-line clients send no Origin.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace ftclab::server {

class RequestOrigin {
 public:
  RequestOrigin(const std::string& listen_host, const std::vector<std::string>& allowed_hosts, bool has_token);
  // Why a request with these headers ("" when absent) is refused, or nothing.
  std::optional<std::string> refusal(const std::string& host_header, const std::string& origin_header) const;

 private:
  static bool listed(const std::vector<std::string>& names, const std::string& name);
  std::vector<std::string> names_;    // every name of this server: lower case, IPv6 without brackets
  std::vector<std::string> allowed_;  // the --allow-host names
  bool check_host_;
};

// The host name of a Host header or of an origin's authority ("[::1]:8080" ->
// "::1", "Example.COM" -> "example.com"); "" when it cannot be one.
std::string host_name_of(const std::string& authority);

}  // namespace ftclab::server
