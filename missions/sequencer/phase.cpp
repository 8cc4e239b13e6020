#include "missions/sequencer/phase.hpp"

namespace plumbline::missions {

std::string_view phase_name(Phase phase) {
  switch (phase) {
    case Phase::kIdle: return "IDLE";
    case Phase::kPreflight: return "PREFLIGHT";
    case Phase::kTakeoff: return "TAKEOFF";
    case Phase::kTransit: return "TRANSIT";
    case Phase::kDepthServo: return "DEPTH_SERVO";
    case Phase::kSpringLoad: return "SPRING_LOAD";
    case Phase::kNavigate: return "NAVIGATE";
    case Phase::kMark: return "MARK";
    case Phase::kRetract: return "RETRACT";
    case Phase::kReturn: return "RETURN";
    case Phase::kLand: return "LAND";
    case Phase::kDone: return "DONE";
    case Phase::kPaused: return "PAUSED";
    case Phase::kAborting: return "ABORTING";
    case Phase::kFailsafe: return "FAILSAFE";
  }
  return "UNKNOWN";
}

std::optional<Phase> phase_from_name(std::string_view name) {
  for (const Phase p : kAllPhases) {
    if (phase_name(p) == name) return p;
  }
  return std::nullopt;
}

bool is_flying(Phase phase) {
  return phase != Phase::kIdle && phase != Phase::kPreflight && phase != Phase::kDone;
}

bool is_contact_phase(Phase phase) {
  return phase == Phase::kSpringLoad || phase == Phase::kNavigate || phase == Phase::kMark;
}

}  // namespace plumbline::missions
