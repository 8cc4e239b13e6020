#include "missions/plan/plan_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "missions/plan/text_position.hpp"

namespace plumbline::missions {
namespace {

using nlohmann::json;

// nlohmann-json keeps no source positions, so the lines of the objects in a top-level array are found
// by a scan of the text that follows only strings and nesting (the parse itself is nlohmann's).
std::vector<int> lines_of_array_objects(std::string_view text, std::string_view key) {
  std::vector<int> lines;
  int depth = 0;
  int line = 1;
  bool in_string = false;
  std::string last_string;
  std::string current;
  bool expect_target_array = false;
  int target_depth = -1;  // depth of the array's elements when inside it
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
        last_string = current;
      } else {
        current += c;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        current.clear();
        break;
      case ':':
        expect_target_array = (depth == 1 && last_string == key);
        break;
      case '[':
        ++depth;
        if (expect_target_array) target_depth = depth + 1;
        expect_target_array = false;
        break;
      case '{':
        ++depth;
        if (depth == target_depth) lines.push_back(line);
        expect_target_array = false;
        break;
      case ']':
      case '}':
        if (depth + 1 == target_depth && c == ']') target_depth = -1;
        --depth;
        break;
      default:
        if (c != ' ' && c != '\t' && c != '\r' && c != '\n') expect_target_array = false;
    }
  }
  return lines;
}

struct Reader {
  std::vector<PlanIssue>& errors;

  bool number(const json& obj, const char* key, const std::string& where, int line, double& out) {
    const auto it = obj.find(key);
    if (it == obj.end()) return false;
    if (!it->is_number() || !std::isfinite(it->get<double>())) {
      errors.push_back({line, 0, where + "." + key, "expected a finite number"});
      return false;
    }
    out = it->get<double>();
    return true;
  }

  bool text(const json& obj, const char* key, const std::string& where, int line, std::string& out) {
    const auto it = obj.find(key);
    if (it == obj.end()) return false;
    if (it->is_string()) {
      out = it->get<std::string>();
    } else if (it->is_number_integer()) {
      out = std::to_string(it->get<long long>());  // ids like 101 written as numbers
    } else {
      errors.push_back({line, 0, where + "." + key, "expected a string"});
      return false;
    }
    return true;
  }
};

}  // namespace

PlanParseResult parse_plan_json(std::string_view text, const PlanParseOptions& options) {
  Plan plan;
  std::vector<PlanIssue> errors;
  if (text.size() > options.max_bytes) {
    errors.push_back({0, 0, "", "the file is larger than the limit of " + std::to_string(options.max_bytes) + " bytes"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    const TextPosition pos = position_of(text, e.byte > 0 ? e.byte - 1 : 0);
    std::string message = e.what();
    const auto colon = message.find("error: ");
    if (colon != std::string::npos) message = message.substr(colon + 7);
    errors.push_back({pos.line, pos.column, "", "JSON syntax error: " + message});
    return finish_parse(std::move(plan), std::move(errors), options);
  } catch (const json::exception& e) {
    // Not a syntax error but still a file nlohmann rejects (a number too large for a double: out_of_range).
    errors.push_back({0, 0, "", std::string("JSON error: ") + e.what()});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  if (!doc.is_object()) {
    errors.push_back({1, 1, "", "expected a JSON object with \"points\""});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  Reader read{errors};
  if (doc.contains("format") && doc["format"] != "plumbline.plan") {
    errors.push_back({0, 0, "format", "expected \"plumbline.plan\""});
  }
  if (doc.contains("version") && doc["version"] != 1) errors.push_back({0, 0, "version", "only version 1 is known"});
  double scale = 1.0;
  if (doc.contains("units")) {
    if (doc["units"] == "mm") {
      scale = 1e-3;
    } else if (doc["units"] != "m") {
      errors.push_back({0, 0, "units", "expected \"m\" or \"mm\""});
    }
  }
  read.text(doc, "name", "plan", 0, plan.name);

  const auto points = doc.find("points");
  if (points == doc.end() || !points->is_array()) {
    errors.push_back({0, 0, "points", "missing: expected an array of points"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  const std::vector<int> lines = lines_of_array_objects(text, "points");
  for (std::size_t i = 0; i < points->size(); ++i) {
    const json& p = (*points)[i];
    const int line = i < lines.size() ? lines[i] : 0;
    const std::string where = "points[" + std::to_string(i) + "]";
    if (!p.is_object()) {
      errors.push_back({line, 0, where, "expected an object"});
      continue;
    }
    PlanPoint point;
    point.line = line;
    if (!read.text(p, "id", where, line, point.id)) {
      if (!p.contains("id")) errors.push_back({line, 0, where + ".id", "missing"});
    }
    read.text(p, "description", where, line, point.description);
    double x = 0.0, y = 0.0, z = 0.0;
    const bool has_x = read.number(p, "x", where, line, x);
    const bool has_y = read.number(p, "y", where, line, y);
    if (!has_x && !p.contains("x")) errors.push_back({line, 0, where + ".x", "missing"});
    if (!has_y && !p.contains("y")) errors.push_back({line, 0, where + ".y", "missing"});
    point.has_z = read.number(p, "z", where, line, z);
    point.p_B = Eigen::Vector3d(x, y, z) * scale;
    double tolerance_mm = options.default_tolerance * 1e3;
    read.number(p, "tolerance_mm", where, line, tolerance_mm);
    point.tolerance = tolerance_mm * 1e-3;
    plan.points.push_back(std::move(point));
  }

  if (const auto groups = doc.find("groups"); groups != doc.end()) {
    if (!groups->is_array()) {
      errors.push_back({0, 0, "groups", "expected an array"});
    } else {
      for (std::size_t i = 0; i < groups->size(); ++i) {
        const json& g = (*groups)[i];
        const std::string where = "groups[" + std::to_string(i) + "]";
        if (!g.is_object()) {
          errors.push_back({0, 0, where, "expected an object"});
          continue;
        }
        PlanGroup group;
        if (!read.text(g, "id", where, 0, group.id)) group.id = "group-" + std::to_string(i + 1);
        const auto ids = g.find("points");
        if (ids == g.end() || !ids->is_array()) {
          errors.push_back({0, 0, where + ".points", "missing: expected an array of point ids"});
        } else {
          for (const json& id : *ids) {
            if (id.is_string()) {
              group.point_ids.push_back(id.get<std::string>());
            } else if (id.is_number_integer()) {
              group.point_ids.push_back(std::to_string(id.get<long long>()));
            } else {
              errors.push_back({0, 0, where + ".points", "expected point ids (strings)"});
            }
          }
        }
        double rel_mm = 0.0;
        if (!read.number(g, "relative_tolerance_mm", where, 0, rel_mm) && !g.contains("relative_tolerance_mm")) {
          errors.push_back({0, 0, where + ".relative_tolerance_mm", "missing"});
        }
        group.relative_tolerance = rel_mm * 1e-3;
        plan.groups.push_back(std::move(group));
      }
    }
  }
  return finish_parse(std::move(plan), std::move(errors), options);
}

std::string plan_to_json(const Plan& plan) {
  json points = json::array();
  for (const PlanPoint& p : plan.points) {
    json j = {{"id", p.id}, {"x", p.p_B.x()}, {"y", p.p_B.y()}};
    if (p.has_z) j["z"] = p.p_B.z();
    j["tolerance_mm"] = p.tolerance * 1e3;
    if (!p.description.empty()) j["description"] = p.description;
    points.push_back(std::move(j));
  }
  json groups = json::array();
  for (const PlanGroup& g : plan.groups) {
    groups.push_back({{"id", g.id}, {"points", g.point_ids}, {"relative_tolerance_mm", g.relative_tolerance * 1e3}});
  }
  json doc = {{"format", "plumbline.plan"}, {"version", 1}, {"name", plan.name}, {"units", "m"}, {"points", points}};
  if (!plan.groups.empty()) doc["groups"] = groups;
  return doc.dump(2) + "\n";
}

}  // namespace plumbline::missions
