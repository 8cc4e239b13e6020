#include "missions/plan/plan_csv.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

namespace plumbline::missions {
namespace {

struct Cell {
  std::string text;
  int column = 1;  // 1-based position of the cell's first character in its line
};

struct Row {
  std::vector<Cell> cells;
  int line = 0;
};

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return std::string(s.substr(b, e - b));
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Splits one line; delimiter ' ' means runs of blanks (spaces or tabs). Double quotes group a cell and
// "" inside quotes is a literal quote, as RFC 4180.
std::vector<Cell> split(std::string_view line, char delimiter) {
  std::vector<Cell> cells;
  std::size_t i = 0;
  const auto is_delim = [&](char c) { return delimiter == ' ' ? (c == ' ' || c == '\t') : c == delimiter; };
  while (true) {
    if (delimiter == ' ') {
      while (i < line.size() && is_delim(line[i])) ++i;
      if (i >= line.size()) break;
    }
    Cell cell;
    cell.column = static_cast<int>(i) + 1;
    std::string text;
    bool quoted = false;
    while (i < line.size() && line[i] == ' ' && delimiter != ' ') ++i;
    if (i < line.size() && line[i] == '"') {
      quoted = true;
      ++i;
      while (i < line.size()) {
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            text += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        text += line[i++];
      }
    }
    while (i < line.size() && !is_delim(line[i])) text += line[i++];
    cell.text = quoted ? text : trim(text);
    cells.push_back(std::move(cell));
    if (i >= line.size()) break;
    ++i;  // the delimiter
    if (delimiter != ' ' && i >= line.size()) {
      cells.push_back({"", static_cast<int>(i) + 1});  // a trailing empty cell
      break;
    }
  }
  return cells;
}

char detect_delimiter(std::string_view line) {
  if (line.find('\t') != std::string_view::npos) return '\t';
  if (line.find(';') != std::string_view::npos) return ';';
  if (line.find(',') != std::string_view::npos) return ',';
  return ' ';
}

// Column roles by header name, or 0 for an unknown name.
char role_of_header(const std::string& name) {
  static const std::array<std::pair<const char*, char>, 27> kNames = {{
      {"p", 'P'},           {"pt", 'P'},         {"point", 'P'},      {"name", 'P'},       {"id", 'P'},
      {"pnt", 'P'},         {"point id", 'P'},   {"n", 'N'},          {"northing", 'N'},   {"north", 'N'},
      {"y", 'N'},           {"e", 'E'},          {"easting", 'E'},    {"east", 'E'},       {"x", 'E'},
      {"z", 'Z'},           {"elevation", 'Z'},  {"elev", 'Z'},       {"height", 'Z'},     {"h", 'Z'},
      {"d", 'D'},           {"desc", 'D'},       {"description", 'D'}, {"code", 'D'},      {"tolerance_mm", 'T'},
      {"tolerance", 'T'},   {"tol_mm", 'T'},
  }};
  const std::string n = lower(trim(name));
  for (const auto& [key, role] : kNames) {
    if (n == key) return role;
  }
  return 0;
}

bool parse_number(std::string s, bool decimal_comma, double& out) {
  if (decimal_comma) std::replace(s.begin(), s.end(), ',', '.');
  if (!s.empty() && s.front() == '+') s.erase(0, 1);
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

const char* role_name(char role) {
  switch (role) {
    case 'P': return "point id";
    case 'N': return "northing";
    case 'E': return "easting";
    case 'Z': return "elevation";
    case 'D': return "description";
    case 'T': return "tolerance_mm";
    default: return "column";
  }
}

// Checks a column order: letters of PNEZDT-, P, N and E exactly once, the others at most once.
std::string check_order(const std::string& order) {
  for (const char c : std::string("PNEZDT")) {
    const auto n = std::count(order.begin(), order.end(), c);
    if (n > 1) return std::string("column '") + c + "' appears more than once";
    if (n == 0 && (c == 'P' || c == 'N' || c == 'E')) return std::string("column '") + c + "' is required";
  }
  for (const char c : order) {
    if (std::string("PNEZDT-").find(c) == std::string::npos) {
      return std::string("unknown column letter '") + c + "' (use P, N, E, Z, D, T or -)";
    }
  }
  return "";
}

}  // namespace

PlanParseResult parse_plan_csv(std::string_view text, const PlanParseOptions& options) {
  Plan plan;
  std::vector<PlanIssue> errors;
  if (text.size() > options.max_bytes) {
    errors.push_back({0, 0, "", "the file is larger than the limit of " + std::to_string(options.max_bytes) + " bytes"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);  // UTF-8 byte order mark

  // Non-empty, non-comment lines with their numbers.
  std::vector<std::pair<int, std::string_view>> lines;
  int number = 0;
  for (std::size_t start = 0; start <= text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number;
    const std::string t = trim(line);
    if (!t.empty() && t[0] != '#') lines.emplace_back(number, line);
    start = end + 1;
    if (end == text.size()) break;
  }
  if (lines.empty()) {
    errors.push_back({0, 0, "", "the file has no points"});
    return finish_parse(std::move(plan), std::move(errors), options);
  }

  const char delimiter = detect_delimiter(lines.front().second);
  std::vector<Row> rows;
  for (const auto& [n, line] : lines) rows.push_back({split(line, delimiter), n});

  // The column order: option, header or column count.
  std::string order;
  std::size_t first_data = 0;
  const Row& head = rows.front();
  // A header row holds no number (a data row always does: its coordinates).
  const bool header = std::none_of(head.cells.begin(), head.cells.end(), [](const Cell& c) {
    double x;
    return parse_number(c.text, false, x) || parse_number(c.text, true, x);
  });
  if (header) first_data = 1;
  if (options.columns) {
    order = *options.columns;
    std::transform(order.begin(), order.end(), order.begin(), [](unsigned char c) { return std::toupper(c); });
    if (const std::string why = check_order(order); !why.empty()) {
      errors.push_back({0, 0, "columns", "'" + *options.columns + "': " + why});
    }
  } else if (header) {
    for (const Cell& c : head.cells) {
      const char role = role_of_header(c.text);
      order += role ? role : '-';
    }
    if (const std::string why = check_order(order); !why.empty()) {
      errors.push_back({head.line, 0, "header", why + "; give the order with --columns (e.g. PENZD)"});
    }
  } else if (delimiter == ' ' && head.cells.size() > 5) {
    order = "PNEZD";  // blanks inside a space-delimited description split it: D takes the rest
  } else {
    switch (head.cells.size()) {
      case 5: order = "PNEZD"; break;
      case 4: order = "PNEZ"; break;
      case 3: order = "PNE"; break;
      default:
        errors.push_back({head.line, 0, "columns",
                          "cannot tell the columns of a headerless file with " + std::to_string(head.cells.size()) +
                              " columns; give the order with --columns (e.g. PENZD)"});
    }
  }
  if (!errors.empty()) return finish_parse(std::move(plan), std::move(errors), options);

  const bool decimal_comma = delimiter == ';';
  const std::size_t needed = order.find_last_not_of("D-T") + 1;  // trailing D, T and - are optional
  const std::size_t description_index = order.find('D');
  for (std::size_t r = first_data; r < rows.size(); ++r) {
    const Row& row = rows[r];
    if (row.cells.size() < needed) {
      errors.push_back({row.line, 0, "",
                        "expected at least " + std::to_string(needed) + " columns (" + order + "), found " +
                            std::to_string(row.cells.size())});
      continue;
    }
    PlanPoint point;
    point.line = row.line;
    point.tolerance = options.default_tolerance;
    double value[3] = {0.0, 0.0, 0.0};  // E, N, Z
    for (std::size_t c = 0; c < order.size() && c < row.cells.size(); ++c) {
      const char role = order[c];
      const Cell& cell = row.cells[c];
      if (role == 'P') {
        point.id = cell.text;
        if (point.id.empty()) errors.push_back({row.line, cell.column, "point id", "empty"});
      } else if (role == 'D') {
        point.description = cell.text;
      } else if (role == 'E' || role == 'N' || role == 'Z' || role == 'T') {
        if (role == 'Z' && cell.text.empty()) continue;  // a 2-D point in a 3-D list
        if (role == 'T' && cell.text.empty()) continue;
        double x = 0.0;
        if (!parse_number(cell.text, decimal_comma, x)) {
          errors.push_back({row.line, cell.column, role_name(role), "'" + cell.text + "' is not a number"});
          continue;
        }
        if (role == 'E') value[0] = x;
        if (role == 'N') value[1] = x;
        if (role == 'Z') {
          value[2] = x;
          point.has_z = true;
        }
        if (role == 'T') point.tolerance = x * 1e-3;
      }
    }
    // Space-delimited descriptions may contain blanks: the cells past the last column belong to D when
    // D is the last column.
    if (description_index != std::string::npos && description_index + 1 == order.size()) {
      for (std::size_t c = order.size(); c < row.cells.size(); ++c) {
        point.description += (delimiter == ' ' ? " " : std::string(1, delimiter)) + row.cells[c].text;
      }
    }
    point.p_B = Eigen::Vector3d(value[0], value[1], value[2]);
    plan.points.push_back(std::move(point));
  }
  return finish_parse(std::move(plan), std::move(errors), options);
}

}  // namespace plumbline::missions
