#include "service/api/request_target.hpp"

#include <boost/url/parse.hpp>
#include <boost/url/url_view.hpp>

namespace plumbline::service {

std::optional<RequestTarget> parse_request_target(std::string_view target) {
  auto parsed = boost::urls::parse_origin_form(boost::core::string_view(target.data(), target.size()));
  if (!parsed) return std::nullopt;
  const boost::urls::url_view& url = *parsed;
  RequestTarget out;
  out.has_backslash = target.find('\\') != std::string_view::npos ||
                      target.find("%5c") != std::string_view::npos || target.find("%5C") != std::string_view::npos;
  for (const std::string& segment : url.segments()) out.segments.push_back(segment);
  for (const auto& param : url.params()) out.query[std::string(param.key)] = std::string(param.value);
  return out;
}

}  // namespace plumbline::service
