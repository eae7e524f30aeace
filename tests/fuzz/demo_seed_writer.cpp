// Writes the demo-file fuzzer's seed: the demo-file tests' two synthetic demos, images
// included, so every dataset and attribute the reader reads is there. Generated at fuzz
// time, not kept in git.
//   demo_seed_writer OUT.hdf5
#include <cstdio>

#include "../support/synthetic_demos.hpp"
#include "files/demo_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: demo_seed_writer OUT.hdf5\n");
    return 2;
  }
  gambench::host::write_demo_file(argv[1],
                                  {"stack_block", "stack the green block on the yellow block", {{"control_hz", 5.0}}, {}},
                                  gambench::test::synthetic_demos(/*with_images=*/true));
  return 0;
}
