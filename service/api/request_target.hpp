#pragma once
// An HTTP request target ("/api/v1/plans?format=csv") split into percent-decoded path segments and
// query parameters (parsed by Boost.URL, so "%2e%2e" is seen as ".." and "%2f" as a '/' inside a
// segment, where the static file resolver refuses it).

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace plumbline::service {

struct RequestTarget {
  std::vector<std::string> segments;  ///< decoded; "/" is {} and "/a/" is {"a", ""}
  std::map<std::string, std::string> query;  ///< decoded; the last of repeated keys wins
  bool has_backslash = false;  ///< a '\' anywhere in the raw target (never a path separator here)
};

/// Parses an origin-form target; nullopt when it is not one (absolute URLs, "*", bad escapes).
std::optional<RequestTarget> parse_request_target(std::string_view target);

}  // namespace plumbline::service
