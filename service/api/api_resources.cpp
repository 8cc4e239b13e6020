#include "service/api/api_resources.hpp"

#include "missions/plan/plan_format.hpp"
#include "missions/plan/plan_json.hpp"
#include "service/api/api_error.hpp"

namespace plumbline::service {

using nlohmann::json;

ApiOutcome upload_plan(Store& store, const PlanUpload& upload) {
  const auto format = missions::plan_format_from_name(upload.format);
  if (!format) {
    return ApiOutcome::failure(error_code::kInvalidArgument,
                               "format '" + upload.format + "' is not one of json, csv, dxf, landxml",
                               json::array({{{"field", "format"}, {"message", "unknown plan format"}}}));
  }
  missions::PlanParseOptions options;
  options.file_name = upload.name.empty() ? "plan" : upload.name;
  options.columns = upload.columns;
  const missions::PlanParseResult parsed = missions::parse_plan(upload.content, *format, options);
  if (!parsed.ok()) {
    json details = json::array();
    for (const missions::PlanIssue& issue : parsed.errors) {
      json d = {{"line", issue.line}, {"message", issue.message}};
      if (issue.column > 0) d["column"] = issue.column;
      if (!issue.field.empty()) d["field"] = issue.field;
      details.push_back(std::move(d));
    }
    const std::string first = parsed.errors.empty() ? "the plan could not be read"
                                                    : missions::format_issue(options.file_name, parsed.errors.front());
    const std::string message = std::to_string(parsed.errors.size()) + " error(s) in the plan; first: " + first;
    return ApiOutcome::failure(error_code::kInvalidArgument, message, std::move(details));
  }
  NewPlan plan;
  plan.name = upload.name.empty() ? parsed.plan->name : upload.name;
  if (plan.name.empty()) plan.name = "plan";
  plan.format = *format;
  plan.content = upload.content;
  plan.plan_json = missions::plan_to_json(*parsed.plan);
  plan.points = parsed.plan->points.size();
  try {
    const std::int64_t id = store.add_plan(plan).get();
    return ApiOutcome::success({{"plan_id", id}, {"name", plan.name}, {"points", plan.points}});
  } catch (const std::exception& e) {
    return ApiOutcome::failure(error_code::kInternal, std::string("the plan could not be stored: ") + e.what());
  }
}

json plan_summary_json(const PlanSummary& plan) {
  return {{"plan_id", plan.id},
          {"name", plan.name},
          {"format", missions::plan_format_name(plan.format)},
          {"points", plan.points},
          {"created_ms", plan.created_ms}};
}

json plan_json(const StoredPlan& plan) {
  json j = plan_summary_json(plan.summary);
  j["plan"] = json::parse(plan.plan_json, nullptr, false);
  return j;
}

json mission_json(const MissionRecord& mission) {
  return {{"mission_id", mission.id},     {"plan_id", mission.plan_id},
          {"state", mission_state_name(mission.state)},
          {"phase", mission.phase},       {"resumable", mission.resumable()},
          {"created_ms", mission.created_ms}, {"updated_ms", mission.updated_ms}};
}

std::optional<missions::Plan> stored_plan(const Store& store, std::int64_t plan_id) {
  const auto stored = store.plan(plan_id);
  if (!stored) return std::nullopt;
  missions::PlanParseOptions options;
  options.file_name = stored->summary.name;
  missions::PlanParseResult parsed = missions::parse_plan(stored->plan_json, missions::PlanFormat::kJson, options);
  if (!parsed.ok()) return std::nullopt;
  return std::move(*parsed.plan);
}

std::optional<missions::StakeoutReport> mission_report(const Store& store, std::int64_t mission_id) {
  const auto mission = store.mission(mission_id);
  if (!mission) return std::nullopt;
  const auto plan = stored_plan(store, mission->plan_id);
  if (!plan) return std::nullopt;
  std::vector<missions::TargetState> targets;
  for (const missions::PlanPoint& p : plan->points) {
    missions::TargetState t;
    t.id = p.id;
    t.p_B = p.p_B;
    t.has_z = p.has_z;
    t.tolerance = p.tolerance;
    targets.push_back(std::move(t));
  }
  for (const TargetStatusRecord& s : store.target_statuses(mission_id)) {
    if (s.index < targets.size() && targets[s.index].id == s.target_id) {
      targets[s.index].status = s.status;
      targets[s.index].reason = s.reason;
    }
  }
  return missions::build_stakeout_report(std::to_string(mission_id), *plan, targets, store.marks(mission_id));
}

}  // namespace plumbline::service
