#pragma once
// The five navigation policies of SPEC 4 by name, and a set of them switched on. The sequencer decides
// which are on in each phase; the operator may force any of them off (never on).

#include <array>
#include <bitset>
#include <optional>
#include <string_view>

namespace plumbline::missions {

enum class PolicyId { kEeNavigation = 0, kSpringLoading, kDepthServoing, kEeFollowing, kPrismTracking };

inline constexpr std::size_t kPolicyCount = 5;
inline constexpr std::array<std::string_view, kPolicyCount> kPolicyNames = {
    "ee_navigation", "spring_loading", "depth_servoing", "ee_following", "prism_tracking"};

inline std::string_view policy_name(PolicyId id) { return kPolicyNames[static_cast<std::size_t>(id)]; }

inline std::optional<PolicyId> policy_from_name(std::string_view name) {
  for (std::size_t i = 0; i < kPolicyCount; ++i) {
    if (kPolicyNames[i] == name) return static_cast<PolicyId>(i);
  }
  return std::nullopt;
}

class PolicySet {
 public:
  PolicySet() = default;
  PolicySet(std::initializer_list<PolicyId> ids) {
    for (const PolicyId id : ids) set(id, true);
  }
  bool on(PolicyId id) const { return bits_.test(static_cast<std::size_t>(id)); }
  void set(PolicyId id, bool enabled) { bits_.set(static_cast<std::size_t>(id), enabled); }
  PolicySet without(const PolicySet& off) const {
    PolicySet s;
    s.bits_ = bits_ & ~off.bits_;
    return s;
  }
  bool operator==(const PolicySet&) const = default;

 private:
  std::bitset<kPolicyCount> bits_;
};

}  // namespace plumbline::missions
