#pragma once
// The API's resources as JSON, shared by the HTTP endpoints and the WebSocket requests so both say the
// same thing: uploading a plan (parse, then store only a plan without errors), plans and missions as
// listed and fetched, and a mission's stake-out report rebuilt from the stored marks and statuses.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "missions/plan/plan.hpp"
#include "missions/report/stakeout_report.hpp"
#include "service/store/store.hpp"

namespace plumbline::service {

/// The outcome of a request: a result object, or an error code with its message and details.
struct ApiOutcome {
  bool ok = true;
  nlohmann::json value;  ///< the result's fields when ok
  std::string code;      ///< error code when not ok
  std::string message;
  nlohmann::json details;  ///< null, or the error's details

  static ApiOutcome success(nlohmann::json value) { return {true, std::move(value), {}, {}, nullptr}; }
  static ApiOutcome failure(std::string_view code, std::string message, nlohmann::json details = nullptr) {
    return {false, nullptr, std::string(code), std::move(message), std::move(details)};
  }
};

struct PlanUpload {
  std::string format;                  ///< json, csv, dxf, landxml
  std::string content;                 ///< the file
  std::string name;                    ///< empty: from the file, or "plan"
  std::optional<std::string> columns;  ///< CSV column order, e.g. PENZD
};

/// Parses and, only when the plan has no error, stores it (waiting for the commit):
/// {plan_id, name, points} or invalid_argument with details [{line, column, field, message}].
ApiOutcome upload_plan(Store& store, const PlanUpload& upload);

nlohmann::json plan_summary_json(const PlanSummary& plan);
/// The summary and the parsed plan ("plan": plan JSON).
nlohmann::json plan_json(const StoredPlan& plan);
nlohmann::json mission_json(const MissionRecord& mission);

/// The stored plan parsed back (the plan JSON the upload stored).
std::optional<missions::Plan> stored_plan(const Store& store, std::int64_t plan_id);

/// The stake-out report of a stored mission, or nullopt when there is no such mission.
std::optional<missions::StakeoutReport> mission_report(const Store& store, std::int64_t mission_id);

}  // namespace plumbline::service
