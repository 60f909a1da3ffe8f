#include "engine/run.hpp"

#include <charconv>
#include <string_view>

namespace snake {

const char* event_kind_name(EventKind k) {
  switch (k) {
    case EventKind::ContactClose:
      return "contact_close";
    case EventKind::ContactOpen:
      return "contact_open";
    case EventKind::Stick:
      return "stick";
    case EventKind::Slip:
      return "slip";
    case EventKind::Impact:
      return "impact";
  }
  return "unknown";
}

char* write_target_name(char* out, int target) {
  auto put = [&out](std::string_view t) {
    t.copy(out, t.size());
    out += t.size();
  };
  if (target == kGroundFront) {
    put("ground_front");
    return out;
  }
  if (target == kGroundRear) {
    put("ground_rear");
    return out;
  }
  const bool terrain = is_terrain_target(target);
  put(terrain ? "terrain_" : "obstacle_");
  return std::to_chars(out, out + 12, (terrain ? terrain_index(target) : target) + 1).ptr;
}

std::string target_name(int target) {
  char buf[kTargetNameChars];
  return std::string(buf, write_target_name(buf, target));
}

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::Completed:
      return "completed";
    case StopReason::NonFinite:
      return "non_finite_state";
    case StopReason::Unconverged:
      return "solver_unconverged";
    case StopReason::JointGap:
      return "joint_gap_exceeded";
    case StopReason::Penetration:
      return "penetration_exceeded";
    case StopReason::Interrupted:
      return "interrupted";
    case StopReason::WriteFailed:
      return "write_failed";
    case StopReason::ContactLimit:
      return "contact_limit";
    case StopReason::OutOfMemory:
      return "out_of_memory";
  }
  return "unknown";
}

}  // namespace snake
