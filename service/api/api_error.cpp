#include "service/api/api_error.hpp"

namespace plumbline::service {

nlohmann::json error_object(std::string_view code, std::string_view message, const nlohmann::json& details) {
  nlohmann::json e = {{"code", code}, {"message", message}};
  if (!details.is_null()) e["details"] = details;
  return e;
}

int http_status_of(std::string_view code) {
  if (code == error_code::kUnauthenticated) return 401;
  if (code == error_code::kForbidden) return 403;
  if (code == error_code::kInvalidArgument) return 400;
  if (code == error_code::kInvalidState) return 409;
  if (code == error_code::kNotFound) return 404;
  if (code == error_code::kTooLarge) return 413;
  if (code == error_code::kRateLimited) return 429;
  return 500;
}

std::string dump_json(const nlohmann::json& value) {
  return value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace plumbline::service
