#include "service/api/authenticator.hpp"

#include <algorithm>
#include <cctype>

namespace plumbline::service {

bool constant_time_equal(std::string_view a, std::string_view b) {
  const std::size_t n = std::max(a.size(), b.size());
  // volatile: the compiler may not stop at the first difference.
  volatile unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    const unsigned char y = i < b.size() ? static_cast<unsigned char>(b[i]) : 0;
    diff = static_cast<unsigned char>(diff | (x ^ y));
  }
  return diff == 0;
}

std::optional<Role> Authenticator::role_of(std::string_view token) const {
  std::optional<Role> found;
  // No early return: every token is compared, so the time does not tell which one matched.
  for (const TokenConfig& t : tokens_) {
    if (constant_time_equal(token, t.token)) found = t.role;
  }
  if (token.empty()) return std::nullopt;
  return found;
}

std::optional<Role> Authenticator::role_of_authorization(std::string_view header) const {
  constexpr std::string_view kBearer = "Bearer ";
  if (header.size() <= kBearer.size()) return std::nullopt;
  for (std::size_t i = 0; i < kBearer.size(); ++i) {
    // The scheme is case-insensitive (RFC 7235).
    if (std::tolower(static_cast<unsigned char>(header[i])) != std::tolower(static_cast<unsigned char>(kBearer[i]))) {
      return std::nullopt;
    }
  }
  std::string_view token = header.substr(kBearer.size());
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);
  return role_of(token);
}

}  // namespace plumbline::service
