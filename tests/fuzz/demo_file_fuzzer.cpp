// The demo-file reader on arbitrary bytes: a file libhdf5 cannot read, or crashes on,
// is refused with a DemoFileError naming it; this process never dies of it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "files/demo_file.hpp"
#include "fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = gambench::fuzz::write_input(data, size, "demos.hdf5");
  try {
    (void)gambench::host::read_demo_file(file);
  } catch (const gambench::host::DemoFileError& error) {
    // Refused: the message must name the file.
    if (std::strstr(error.what(), file.c_str()) == nullptr) std::abort();
  }
  return 0;
}
