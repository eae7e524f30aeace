#include "config/shift_name.hpp"

#include <sstream>
#include <stdexcept>

namespace gambench::host {

Shift parse_shift(const std::string& text) {
  const auto colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  Shift shift;
  if (kind == "none") return shift;
  if (kind == "visual") shift.kind = ShiftKind::visual;
  else if (kind == "camera") shift.kind = ShiftKind::camera;
  else if (kind == "dynamics") shift.kind = ShiftKind::dynamics;
  else throw std::invalid_argument("shift '" + text + "': kind must be none, visual, camera or dynamics");
  shift.magnitude = 1.0;
  if (colon != std::string::npos) {
    try {
      std::size_t used = 0;
      shift.magnitude = std::stod(text.substr(colon + 1), &used);
      if (used != text.size() - colon - 1) throw std::invalid_argument("trailing text");
    } catch (const std::exception&) {
      throw std::invalid_argument("shift '" + text + "': magnitude must be a number in [0, 1]");
    }
  }
  if (!(shift.magnitude >= 0 && shift.magnitude <= 1)) {
    throw std::invalid_argument("shift '" + text + "': magnitude must be in [0, 1]");
  }
  return shift;
}

std::string shift_name(const Shift& shift) {
  const char* kind = shift.kind == ShiftKind::visual   ? "visual"
                     : shift.kind == ShiftKind::camera ? "camera"
                     : shift.kind == ShiftKind::dynamics ? "dynamics"
                                                         : "none";
  if (shift.kind == ShiftKind::none || shift.magnitude == 1.0) return kind;
  std::ostringstream out;
  out << kind << ":" << shift.magnitude;
  return out.str();
}

}  // namespace gambench::host
