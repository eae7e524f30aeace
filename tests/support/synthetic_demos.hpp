// Two short demos of every kind of value a demo file stores (spec parameters, a shift,
// strategies, optional scene and wrist images of different sizes): what the demo-file
// tests round-trip and the demo fuzzer starts from.
#pragma once

#include <gambench/dataset.hpp>

namespace gambench::test {

inline Dataset synthetic_demos(bool with_images) {
  Dataset dataset;
  for (int d = 0; d < 2; ++d) {
    Demo demo;
    demo.task = "stack_block";
    demo.instruction = "stack the green block on the yellow block";
    demo.spec.task = "stack_block";
    demo.spec.index = 1000000;
    demo.spec.seed = 40 + d;
    demo.spec.parameters = {{"source_x", 0.3 + d}, {"source_y", -0.1}};
    demo.spec.shift = {ShiftKind::camera, 0.5};
    demo.strategy = d ? "faces_y_low" : "faces_x_high";
    demo.speed_scale = 1.1 + d;
    demo.control_hz = 5;
    for (int i = 0; i < 4 + d; ++i) {
      Observation o;
      o.instruction = demo.instruction;
      o.proprio.end_effector = {{0.1 * i, 0.2, 0.3}, {0.0, 3.0, 0.01 * i}};
      o.proprio.gripper = i % 2 ? -1.0 : 1.0;
      o.proprio.joint_positions = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.02, 0.02};
      o.objects = {{"source", {{0.3, 0.0, 0.015}, {0, 0, 0.1 * i}}}, {"target", {{0.3, 0.1, 0.015}, {0, 0, 0}}}};
      if (with_images) {
        o.rgb = {3, 2, std::vector<std::uint8_t>(18, static_cast<std::uint8_t>(10 * i + d))};
        std::vector<std::uint8_t> wrist(2 * 4 * 3);
        for (std::size_t p = 0; p < wrist.size(); ++p) wrist[p] = static_cast<std::uint8_t>(100 + 7 * i + p);
        o.wrist_rgb = {2, 4, wrist};  // another size than the scene camera's
      }
      demo.observations.push_back(o);
      demo.actions.push_back({{0.1 * i, 0.2, 0.3 - 0.01 * i}, {0.0, 3.0, 0.0}, i > 2 ? -1.0 : 1.0});
    }
    dataset.demos.push_back(demo);
  }
  return dataset;
}

}  // namespace gambench::test
