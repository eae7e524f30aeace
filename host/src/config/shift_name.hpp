// An evaluation shift by name, as experiment files, the CLI and result files write it.
#pragma once

#include <gambench/types.hpp>
#include <string>

namespace gambench::host {

// "none", "visual", "camera:0.5": a shift kind and magnitude (default 1). Throws
// std::invalid_argument naming the text.
Shift parse_shift(const std::string& text);
std::string shift_name(const Shift& shift);  // inverse of parse_shift

}  // namespace gambench::host
