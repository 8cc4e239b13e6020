// The service configuration: the shipped demo file loads; a bad field is named; tokens stay out of errors.
#include "service/api/service_config.hpp"

#include <gtest/gtest.h>

#include "config/json_fields.hpp"

namespace plumbline::service {
namespace {

using nlohmann::json;

json minimal() {
  return json::parse(R"({"auth": {"tokens": [{"role": "operator", "token": "0123456789abcdef-op"}]},
                         "data_dir": "/tmp/x"})");
}

std::string error_of(const json& j) {
  try {
    service_config_from_json(j, "service.json");
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ServiceConfig, LoadsTheShippedDemoFile) {
  const ServiceConfig c = load_service_config("deploy/config/demo.json");
  EXPECT_EQ(c.listen.address, "127.0.0.1");
  EXPECT_EQ(c.listen.port, 8080);
  ASSERT_EQ(c.tokens.size(), 3u);
  EXPECT_EQ(c.tokens[0].role, Role::kViewer);
  EXPECT_EQ(c.tokens[2].role, Role::kOperator);
  EXPECT_EQ(c.limits.max_clients, 64u);
  EXPECT_EQ(c.allowed_origins.size(), 2u);
}

TEST(ServiceConfig, KeepsDocumentedDefaults) {
  const ServiceConfig c = service_config_from_json(minimal(), "service.json");
  EXPECT_EQ(c.listen.address, "127.0.0.1");
  EXPECT_EQ(c.limits.max_http_body_bytes, ServiceLimits{}.max_http_body_bytes);
  EXPECT_DOUBLE_EQ(c.limits.max_stream_rate_hz, 50.0);
  EXPECT_TRUE(c.allowed_origins.empty());
}

TEST(ServiceConfig, NamesTheBadField) {
  json j = minimal();
  j["auth"]["tokens"].push_back({{"role", "admin"}, {"token", "fedcba9876543210-xx"}});
  EXPECT_NE(error_of(j).find("auth.tokens[1].role"), std::string::npos) << error_of(j);

  j = minimal();
  j["limits"]["max_clients"] = 0;
  EXPECT_NE(error_of(j).find("limits.max_clients"), std::string::npos) << error_of(j);

  j = minimal();
  j["listen"]["port"] = 70000;
  EXPECT_NE(error_of(j).find("listen.port"), std::string::npos) << error_of(j);

  j = minimal();
  j.erase("data_dir");
  EXPECT_NE(error_of(j).find("data_dir"), std::string::npos) << error_of(j);

  j = minimal();
  j["auth"]["tokens"] = json::array();
  EXPECT_NE(error_of(j).find("auth.tokens"), std::string::npos) << error_of(j);
}

TEST(ServiceConfig, NeverQuotesATokenInAnError) {
  json j = minimal();
  j["auth"]["tokens"].push_back({{"role", "viewer"}, {"token", "short-secret"}});
  const std::string short_error = error_of(j);
  EXPECT_NE(short_error.find("auth.tokens[1].token"), std::string::npos) << short_error;
  EXPECT_EQ(short_error.find("short-secret"), std::string::npos) << short_error;

  j = minimal();
  j["auth"]["tokens"].push_back({{"role", "viewer"}, {"token", "0123456789abcdef-op"}});
  const std::string duplicate_error = error_of(j);
  EXPECT_NE(duplicate_error.find("twice"), std::string::npos) << duplicate_error;
  EXPECT_EQ(duplicate_error.find("0123456789abcdef-op"), std::string::npos) << duplicate_error;
}

}  // namespace
}  // namespace plumbline::service
