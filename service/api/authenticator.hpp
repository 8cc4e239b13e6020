#pragma once
// Who a bearer token belongs to. Every configured token is compared in full, in time that depends only
// on the lengths involved and never on where a guess first differs, so a client learns nothing from how
// long a refusal takes.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "service/api/role.hpp"
#include "service/api/service_config.hpp"

namespace plumbline::service {

/// True when `a` equals `b`, comparing every byte of the longer one whatever the contents.
bool constant_time_equal(std::string_view a, std::string_view b);

class Authenticator {
 public:
  explicit Authenticator(std::vector<TokenConfig> tokens) : tokens_(std::move(tokens)) {}

  /// The role of `token`, or nullopt when it is none of the configured ones.
  std::optional<Role> role_of(std::string_view token) const;

  /// The role of an `Authorization: Bearer <token>` header value.
  std::optional<Role> role_of_authorization(std::string_view header) const;

 private:
  std::vector<TokenConfig> tokens_;
};

}  // namespace plumbline::service
