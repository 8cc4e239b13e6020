// libFuzzer target for one plan parser (PLUMBLINE_FUZZ_FORMAT). Beyond "never crash or hang", a plan a
// parser accepts must survive plan JSON and back unchanged in size, and a rejected one must carry errors.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "missions/plan/plan_format.hpp"
#include "missions/plan/plan_json.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace plumbline::missions;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const PlanFormat format = *plan_format_from_name(PLUMBLINE_FUZZ_FORMAT);
  PlanParseOptions options;
  options.max_points = 1000;
  const PlanParseResult result = parse_plan(text, format, options);
  if (!result.ok() && result.errors.empty()) __builtin_trap();
  if (result.ok()) {
    const PlanParseResult again = parse_plan_json(plan_to_json(*result.plan), options);
    if (!again.ok() || again.plan->points.size() != result.plan->points.size()) __builtin_trap();
  }
  if (format == PlanFormat::kCsv) {
    options.columns = "PENZD";
    (void)parse_plan(text, format, options);
  }
  return 0;
}
