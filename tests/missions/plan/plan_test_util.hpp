#pragma once
#include <string>

#include "missions/plan/plan.hpp"

namespace plumbline::missions {

// All errors of a result as "line:column: field: message" lines, for readable assertions.
inline std::string errors_of(const PlanParseResult& r) {
  std::string s;
  for (const PlanIssue& e : r.errors) s += format_issue("f", e) + "\n";
  return s;
}

}  // namespace plumbline::missions
