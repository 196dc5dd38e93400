#include "server/static_files.hpp"

#include <algorithm>
#include <filesystem>
#include <map>
#include <vector>

namespace ftclab::server {

namespace fs = std::filesystem;

StaticFiles::StaticFiles(const std::string& root) {
  if (root.empty()) return;
  std::error_code ec;
  const fs::path canonical = fs::canonical(root, ec);
  if (!ec && fs::is_directory(canonical, ec)) root_ = canonical.string();
}

namespace {

bool inside(const fs::path& root, const fs::path& p) {
  auto r = root.begin(), q = p.begin();
  for (; r != root.end(); ++r, ++q)
    if (q == p.end() || *r != *q) return false;
  return true;
}

}  // namespace

StaticLookup StaticFiles::lookup(const std::string& url_path, StaticFile& out) const {
  if (url_path.empty() || url_path[0] != '/') return StaticLookup::bad_path;
  if (url_path.find('\0') != std::string::npos || url_path.find('\\') != std::string::npos)
    return StaticLookup::bad_path;
  std::vector<std::string> segments;
  std::size_t start = 1;
  while (start <= url_path.size()) {
    const std::size_t end = std::min(url_path.find('/', start), url_path.size());
    const std::string seg = url_path.substr(start, end - start);
    if (seg == "." || seg == "..") return StaticLookup::bad_path;
    if (!seg.empty()) segments.push_back(seg);
    start = end + 1;
  }
  if (!enabled()) return StaticLookup::not_found;

  fs::path p(root_);
  for (const std::string& seg : segments) p /= seg;  // one segment at a time: never an absolute replacement
  std::error_code ec;
  fs::path resolved = fs::canonical(p, ec);
  if (ec) return StaticLookup::not_found;
  if (fs::is_directory(resolved, ec)) {
    resolved = fs::canonical(resolved / "index.html", ec);
    if (ec) return StaticLookup::not_found;
  }
  if (!inside(fs::path(root_), resolved) || !fs::is_regular_file(resolved, ec)) return StaticLookup::not_found;
  out.path = resolved.string();
  out.content_type = content_type_for(resolved.filename().string());
  return StaticLookup::found;
}

std::string content_type_for(const std::string& filename) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"},
      {".htm", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".map", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".jpg", "image/jpeg"},
      {".jpeg", "image/jpeg"},
      {".gif", "image/gif"},
      {".webp", "image/webp"},
      {".ico", "image/x-icon"},
      {".txt", "text/plain; charset=utf-8"},
      {".csv", "text/csv; charset=utf-8"},
      {".wasm", "application/wasm"},
      {".woff", "font/woff"},
      {".woff2", "font/woff2"},
      {".ttf", "font/ttf"},
  };
  const auto dot = filename.rfind('.');
  if (dot == std::string::npos) return "application/octet-stream";
  std::string ext = filename.substr(dot);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto it = types.find(ext);
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace ftclab::server
