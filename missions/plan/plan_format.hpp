#pragma once
// One entry point for every plan format: by name (`json`, `csv`, `landxml`, `dxf`) or guessed from a file
// name's extension (.json; .csv and .txt; .xml and .landxml; .dxf).

#include <optional>
#include <string>
#include <string_view>

#include "missions/plan/plan.hpp"

namespace plumbline::missions {

enum class PlanFormat { kJson, kCsv, kLandXml, kDxf };

/// The format named `name`, or nullopt for an unknown name.
std::optional<PlanFormat> plan_format_from_name(std::string_view name);

/// The format a file name's extension implies (case-insensitive), or nullopt.
std::optional<PlanFormat> plan_format_from_extension(std::string_view file_name);

std::string_view plan_format_name(PlanFormat format);

PlanParseResult parse_plan(std::string_view text, PlanFormat format, const PlanParseOptions& options);

/// Reads and parses a file; the format from `format` or else the extension. Unknown formats and
/// unreadable files come back as errors naming the file.
PlanParseResult parse_plan_file(const std::string& path, std::optional<PlanFormat> format, PlanParseOptions options);

}  // namespace plumbline::missions
