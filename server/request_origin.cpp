#include "server/request_origin.hpp"

#include <algorithm>
#include <cctype>

namespace ftclab::server {
namespace {

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A message may quote a header, cut: a header can be 8 KiB.
std::string quoted(const std::string& s) { return "'" + (s.size() > 80 ? s.substr(0, 80) + "..." : s) + "'"; }

}  // namespace

std::string host_name_of(const std::string& authority) {
  std::string a = lower(authority);
  if (a.empty()) return "";
  if (a.front() == '[') {  // [v6]:port
    const auto close = a.find(']');
    if (close == std::string::npos) return "";
    const std::string rest = a.substr(close + 1);
    if (!rest.empty() && rest.front() != ':') return "";
    return a.substr(1, close - 1);
  }
  const auto colon = a.find(':');
  if (colon != std::string::npos) {
    if (a.find(':', colon + 1) != std::string::npos) return "";  // a bare v6 address is not an authority
    const std::string port = a.substr(colon + 1);
    if (!std::all_of(port.begin(), port.end(), [](char c) { return c >= '0' && c <= '9'; })) return "";
    a.resize(colon);
  }
  if (!a.empty() && a.back() == '.') a.pop_back();  // "localhost." is localhost
  const bool plain = std::all_of(a.begin(), a.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '_';
  });
  return plain ? a : "";
}

RequestOrigin::RequestOrigin(const std::string& listen_host, const std::vector<std::string>& allowed_hosts, bool has_token)
    : names_{"localhost", "127.0.0.1", "::1"}, check_host_(!has_token) {
  const std::string listen = host_name_of(listen_host.find(':') != std::string::npos && listen_host.front() != '['
                                              ? "[" + listen_host + "]"
                                              : listen_host);
  if (!listen.empty() && listen != "0.0.0.0" && listen != "::") names_.push_back(listen);
  for (const std::string& h : allowed_hosts) {
    const std::string name = host_name_of(h.find(':') != std::string::npos && h.front() != '[' ? "[" + h + "]" : h);
    if (name.empty()) continue;
    names_.push_back(name);
    allowed_.push_back(name);
  }
}

bool RequestOrigin::listed(const std::vector<std::string>& names, const std::string& name) {
  return !name.empty() && std::find(names.begin(), names.end(), name) != names.end();
}

std::optional<std::string> RequestOrigin::refusal(const std::string& host_header, const std::string& origin_header) const {
  if (check_host_ && !host_header.empty() && !listed(names_, host_name_of(host_header)))
    return "the Host header " + quoted(host_header) +
           " does not name this server (a page on another site may be reaching it through its own name); start the "
           "server with --allow-host NAME to accept that name";
  if (origin_header.empty()) return std::nullopt;
  const std::string origin = lower(origin_header);
  const auto scheme = origin.find("://");
  const std::string authority = scheme == std::string::npos ? "" : origin.substr(scheme + 3);
  const bool same_origin = !authority.empty() && !host_header.empty() && authority == lower(host_header);
  if (same_origin || listed(allowed_, host_name_of(authority))) return std::nullopt;
  return "a request from the page at " + quoted(origin_header) +
         " (another site) is refused: only this server's own page, or one on an --allow-host name, may call it";
}

}  // namespace ftclab::server
