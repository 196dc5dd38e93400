// The results page's static files, served from one folder. A request path is
// split into segments and rebuilt below the folder (never joined as a whole),
// "." and ".." segments, NUL and backslashes are refused, and the resolved
// file (symlinks followed) must lie inside the folder.
#pragma once

#include <optional>
#include <string>

namespace ftclab::server {

struct StaticFile {
  std::string path;          // resolved, inside the folder
  std::string content_type;  // from the extension
};

enum class StaticLookup { found, not_found, bad_path };

class StaticFiles {
 public:
  // `root` may be empty or absent: then nothing is found.
  explicit StaticFiles(const std::string& root);
  bool enabled() const { return !root_.empty(); }
  const std::string& root() const { return root_; }

  // `url_path`: the decoded request path ("/", "/assets/app.js"). "/" and
  // folders map to their index.html.
  StaticLookup lookup(const std::string& url_path, StaticFile& out) const;

 private:
  std::string root_;  // canonical, "" when disabled
};

// "text/html; charset=utf-8" for "index.html", "application/octet-stream"
// for an unknown extension.
std::string content_type_for(const std::string& filename);

}  // namespace ftclab::server
