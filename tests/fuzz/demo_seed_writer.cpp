// Writes the demo-file fuzzer's seed: two short demos of our own layout, with every
// dataset and attribute the reader reads. Generated at fuzz time, not kept in git.
//   demo_seed_writer OUT.hdf5
#include <cstdio>

#include "files/demo_file.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: demo_seed_writer OUT.hdf5\n");
    return 2;
  }
  gambench::Dataset dataset;
  for (int d = 0; d < 2; ++d) {
    gambench::Demo demo;
    demo.task = "seed_task";
    demo.instruction = "pick up the block";
    demo.spec.task = "seed_task";
    demo.spec.seed = static_cast<std::uint64_t>(d);
    demo.strategy = d == 0 ? "left" : "right";
    demo.held_out = d == 1;
    for (int i = 0; i < 6; ++i) {
      gambench::Observation observation;
      observation.proprio.end_effector.position = {0.2 + 0.01 * i, 0.01 * d, 0.15};
      observation.proprio.joint_positions = {0.1 * i, 0.2, 0.3};
      observation.objects = {{"block", {{0.3, 0.0, 0.02}, {0, 0, 0.5}}}};
      gambench::Action action;
      action.position = {0.21 + 0.01 * i, 0.01 * d, 0.14};
      action.gripper = i < 3 ? 1.0 : -1.0;
      demo.observations.push_back(observation);
      demo.actions.push_back(action);
    }
    dataset.demos.push_back(demo);
  }
  gambench::host::write_demo_file(argv[1], {"seed_task", "pick up the block", {{"control_hz", 5.0}}, {}}, dataset);
  return 0;
}
