// The task-file reader on arbitrary text: it may refuse (TaskFileError, located), never
// crash. The text is placed in the shipped task folder so relative asset paths resolve.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "tabletop/task_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    (void)gambench::tabletop::parse_task_text(text, GAMBENCH_FUZZ_TASK_DIR "/widowx/fuzz.toml");
  } catch (const std::runtime_error&) {
    // Refused with a message: what a bad file should get.
  }
  return 0;
}
