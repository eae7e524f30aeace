// gambench-saf's trajectory CSV reader on arbitrary text: it may refuse (naming the
// file and line), never crash, and what it accepts holds only finite numbers.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>

#include "chunk_csv.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gambench::fuzz::write_input(data, size, "chunk.csv");
  try {
    const auto chunk = gambench::policy_core::read_chunk_csv(file);
    for (const auto& waypoint : chunk.waypoints) {
      for (double value : waypoint) {
        if (!std::isfinite(value)) std::abort();
      }
    }
  } catch (const std::runtime_error&) {
    // Refused with a message: what a bad file should get.
  }
  return 0;
}
