#include "service/api/static_files.hpp"

#include <algorithm>
#include <cctype>

namespace plumbline::service {

namespace fs = std::filesystem;

namespace {

bool segment_allowed(const std::string& s) {
  if (s.empty() || s.front() == '.') return false;  // ".", "..", hidden files
  return s.find_first_of(std::string_view("/\\\0", 3)) == std::string::npos;
}

}  // namespace

std::optional<fs::path> resolve_static_file(const fs::path& web_root, const std::vector<std::string>& segments) {
  std::vector<std::string> parts = segments;
  if (parts.empty() || parts.back().empty()) {
    if (!parts.empty()) parts.pop_back();
    parts.emplace_back("index.html");
  }
  fs::path relative;
  for (const std::string& s : parts) {
    if (!segment_allowed(s)) return std::nullopt;
    relative /= s;
  }
  std::error_code ec;
  const fs::path root = fs::canonical(web_root, ec);
  if (ec) return std::nullopt;
  const fs::path file = fs::canonical(root / relative, ec);
  if (ec) return std::nullopt;
  // The real path must still be under the root: a symlink out of web/ lands elsewhere.
  const auto [root_end, file_it] = std::mismatch(root.begin(), root.end(), file.begin(), file.end());
  if (root_end != root.end()) return std::nullopt;
  if (!fs::is_regular_file(file, ec)) return std::nullopt;
  return file;
}

std::string_view mime_type_of(const fs::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".html" || ext == ".htm") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".jpg" || ext == ".jpeg") return "image/jpeg";
  if (ext == ".ico") return "image/vnd.microsoft.icon";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".txt" || ext == ".csv") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

}  // namespace plumbline::service
