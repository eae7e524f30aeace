// Reads a task file (TOML) into a TaskDefinition and checks it: unknown keys (with the
// nearest known key), wrong types, bad values, unknown assets and objects, placements
// the arm cannot reach and objects that overlap at reset. Every problem of the file is
// reported at once as a TaskFileError with file:line:column.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include <gambench/task_family.hpp>

#include "tabletop/task_definition.hpp"

namespace gambench::tabletop {

// The WidowX's reach for placements: xy distance of an object from the arm's base axis.
inline constexpr double kMinReach = 0.12;
inline constexpr double kMaxReach = 0.45;

TaskDefinition read_task_file(const std::filesystem::path& file);
// `file` names the text in messages and anchors relative asset paths.
TaskDefinition parse_task_text(std::string_view text, const std::filesystem::path& file);

}  // namespace gambench::tabletop
