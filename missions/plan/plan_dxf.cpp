#include "missions/plan/plan_dxf.hpp"

#include <algorithm>
#include <cmath>
#include <dl_creationadapter.h>
#include <dl_dxf.h>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace plumbline::missions {
namespace {

struct Label {
  std::string text;
  std::string layer;
  double x = 0.0;
  double y = 0.0;
  bool used = false;
};

struct RawPoint {
  double x = 0.0, y = 0.0, z = 0.0;
  std::string layer;
  int line = 0;
};

class Collector : public DL_CreationAdapter {
 public:
  explicit Collector(std::vector<int> point_lines) : point_lines_(std::move(point_lines)) {}

  void addBlock(const DL_BlockData&) override { ++block_depth_; }
  void endBlock() override { block_depth_ = std::max(0, block_depth_ - 1); }

  void addPoint(const DL_PointData& data) override {
    const int line = seen_ < point_lines_.size() ? point_lines_[seen_] : 0;
    ++seen_;
    if (block_depth_ > 0) return;
    points.push_back({data.x, data.y, data.z, getAttributes().getLayer(), line});
  }
  void addText(const DL_TextData& data) override {
    if (block_depth_ > 0) return;
    labels.push_back({data.text, getAttributes().getLayer(), data.ipx, data.ipy});
  }
  void addMText(const DL_MTextData& data) override {
    if (block_depth_ > 0) return;
    labels.push_back({data.text, getAttributes().getLayer(), data.ipx, data.ipy});
  }
  void setVariableInt(const std::string& key, int value, int) override {
    if (key == "$INSUNITS") insunits = value;
  }

  std::vector<RawPoint> points;
  std::vector<Label> labels;
  int insunits = 0;

 private:
  std::vector<int> point_lines_;
  std::size_t seen_ = 0;
  int block_depth_ = 0;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// Lines (1-based) of every "0 / POINT" group pair, in file order.
std::vector<int> point_entity_lines(std::string_view text) {
  std::vector<int> lines;
  std::string previous;
  int number = 0;
  bool code_line = true;  // DXF alternates group-code and value lines
  std::istringstream in{std::string(text)};
  std::string line;
  while (std::getline(in, line)) {
    ++number;
    const std::string t = trim(line);
    if (!code_line && previous == "0" && t == "POINT") lines.push_back(number - 1);
    previous = t;
    code_line = !code_line;
  }
  return lines;
}

}  // namespace

PlanParseResult parse_plan_dxf(std::string_view text, const PlanParseOptions& options) {
  Plan plan;
  std::vector<PlanIssue> errors;
  if (text.size() > options.max_bytes) {
    errors.push_back({0, 0, "", "the file is larger than the limit of " + std::to_string(options.max_bytes) + " bytes"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  if (text.find("SECTION") == std::string_view::npos) {
    errors.push_back({1, 0, "", "not a DXF file: no SECTION"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  Collector collector(point_entity_lines(text));
  try {
    std::istringstream in{std::string(text)};
    DL_Dxf dxf;
    if (!dxf.in(in, &collector)) errors.push_back({0, 0, "", "dxflib could not read the file"});
  } catch (const std::exception& e) {
    errors.push_back({0, 0, "", std::string("malformed DXF: ") + e.what()});
  }
  if (!errors.empty()) return finish_parse(std::move(plan), std::move(errors), options);

  double scale = 1.0;
  switch (collector.insunits) {
    case 0: case 6: scale = 1.0; break;
    case 4: scale = 1e-3; break;
    case 5: scale = 1e-2; break;
    default:
      errors.push_back({0, 0, "$INSUNITS", "unsupported drawing units code " + std::to_string(collector.insunits) +
                                               " (use 4 mm, 5 cm or 6 m)"});
      return finish_parse(std::move(plan), std::move(errors), options);
  }
  if (collector.points.empty()) {
    errors.push_back({0, 0, "POINT", "the drawing has no POINT entities"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }

  // Nearest label on the same layer, nearest pairs first, each label used once.
  struct Pair {
    double d2;
    std::size_t point, label;
  };
  std::vector<Pair> pairs;
  const double r2 = options.dxf_label_radius / scale * options.dxf_label_radius / scale;
  for (std::size_t i = 0; i < collector.points.size(); ++i) {
    for (std::size_t j = 0; j < collector.labels.size(); ++j) {
      const RawPoint& p = collector.points[i];
      const Label& l = collector.labels[j];
      if (p.layer != l.layer) continue;
      const double d2 = (p.x - l.x) * (p.x - l.x) + (p.y - l.y) * (p.y - l.y);
      if (d2 <= r2) pairs.push_back({d2, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) { return a.d2 < b.d2; });
  std::vector<std::string> ids(collector.points.size());
  for (const Pair& pair : pairs) {
    if (!ids[pair.point].empty() || collector.labels[pair.label].used) continue;
    const std::string label = trim(collector.labels[pair.label].text);
    if (label.empty()) continue;
    ids[pair.point] = label;
    collector.labels[pair.label].used = true;
  }

  const bool flat = std::all_of(collector.points.begin(), collector.points.end(),
                                [](const RawPoint& p) { return p.z == 0.0; });
  for (std::size_t i = 0; i < collector.points.size(); ++i) {
    const RawPoint& p = collector.points[i];
    PlanPoint point;
    point.id = ids[i].empty() ? "P" + std::to_string(i + 1) : ids[i];
    point.description = p.layer;
    point.p_B = Eigen::Vector3d(p.x, p.y, flat ? 0.0 : p.z) * scale;
    point.has_z = !flat;
    point.tolerance = options.default_tolerance;
    point.line = p.line;
    plan.points.push_back(std::move(point));
  }
  return finish_parse(std::move(plan), std::move(errors), options);
}

}  // namespace plumbline::missions
