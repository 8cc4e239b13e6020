#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <unordered_map>

#include "missions/plan/plan.hpp"

namespace plumbline::missions {

std::string format_issue(const std::string& file, const PlanIssue& issue) {
  std::string s = file;
  if (issue.line > 0) s += ":" + std::to_string(issue.line);
  if (issue.line > 0 && issue.column > 0) s += ":" + std::to_string(issue.column);
  s += ": ";
  if (!issue.field.empty()) s += issue.field + ": ";
  return s + issue.message;
}

namespace {

// Plans travel as JSON (API, store, reports), which must be UTF-8: nlohmann's serializer is the check.
bool valid_utf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

}  // namespace

void validate_plan(const Plan& plan, const PlanParseOptions& options, std::vector<PlanIssue>& errors) {
  if (plan.points.empty()) {
    errors.push_back({0, 0, "points", "the plan has no points"});
    return;
  }
  if (plan.points.size() > options.max_points) {
    errors.push_back({0, 0, "points",
                      "the plan has " + std::to_string(plan.points.size()) + " points, more than the limit of " +
                          std::to_string(options.max_points)});
    return;
  }
  if (!valid_utf8(plan.name)) errors.push_back({0, 0, "name", "the plan's name is not valid UTF-8"});
  std::unordered_map<std::string, int> first_line;
  for (const PlanPoint& p : plan.points) {
    const std::string where = "point '" + p.id + "'";
    if (p.id.empty()) errors.push_back({p.line, 0, "id", "a point has an empty id"});
    if (!valid_utf8(p.id) || !valid_utf8(p.description)) {
      errors.push_back({p.line, 0, "text", "id or description is not valid UTF-8"});
      continue;
    }
    const auto [it, inserted] = first_line.emplace(p.id, p.line);
    if (!inserted && !p.id.empty()) {
      errors.push_back({p.line, 0, "id",
                        "duplicate point id '" + p.id + "'" +
                            (it->second > 0 ? " (first on line " + std::to_string(it->second) + ")" : "")});
    }
    if (!p.p_B.allFinite()) errors.push_back({p.line, 0, where, "coordinates are not finite"});
    if (!(p.tolerance > 0.0) || !std::isfinite(p.tolerance)) {
      errors.push_back({p.line, 0, where, "tolerance must be a positive number of millimeters"});
    }
    if (options.workspace && p.p_B.allFinite()) {
      const Workspace& w = *options.workspace;
      const bool inside_xy = p.p_B.x() >= w.min_xy.x() && p.p_B.x() <= w.max_xy.x() && p.p_B.y() >= w.min_xy.y() &&
                             p.p_B.y() <= w.max_xy.y();
      const bool inside_z = !p.has_z || (p.p_B.z() >= w.min_z && p.p_B.z() <= w.max_z);
      if (!inside_xy || !inside_z) errors.push_back({p.line, 0, where, "outside the workspace of the scenario"});
    }
  }
  std::set<std::string> group_ids;
  for (const PlanGroup& g : plan.groups) {
    if (!valid_utf8(g.id)) {
      errors.push_back({0, 0, "group", "a group id is not valid UTF-8"});
      continue;
    }
    const std::string where = "group '" + g.id + "'";
    if (!group_ids.insert(g.id).second) errors.push_back({0, 0, where, "duplicate group id"});
    if (g.point_ids.size() < 2) errors.push_back({0, 0, where, "a group needs at least two points"});
    for (const std::string& id : g.point_ids) {
      if (!first_line.count(id)) errors.push_back({0, 0, where, "names unknown point '" + id + "'"});
    }
    if (!(g.relative_tolerance > 0.0) || !std::isfinite(g.relative_tolerance)) {
      errors.push_back({0, 0, where, "relative tolerance must be a positive number of millimeters"});
    }
  }
}

PlanParseResult finish_parse(Plan plan, std::vector<PlanIssue> errors, const PlanParseOptions& options) {
  if (plan.name.empty()) plan.name = options.file_name;
  if (errors.empty()) validate_plan(plan, options, errors);
  PlanParseResult result;
  result.errors = std::move(errors);
  if (result.errors.empty()) result.plan = std::move(plan);
  return result;
}

}  // namespace plumbline::missions
