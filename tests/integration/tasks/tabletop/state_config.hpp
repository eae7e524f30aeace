// The tabletop task's config keys for tests: state only, no frames.
#pragma once

#include <gambench/config.hpp>
#include <string>

namespace gambench::tabletop::test {

inline Config state_config(double control_hz = 5.0, std::int64_t max_steps = 60, const std::string& expert = "demonstrator") {
  Config config;
  config.set("control_hz", control_hz, "test");
  config.set("physics_hz", 500.0, "test");
  config.set("max_steps", max_steps, "test");
  config.set("image_size", std::int64_t{0}, "test");
  config.set("wrist_camera", false, "test");
  config.set("expert", expert, "test");
  return config;
}

}  // namespace gambench::tabletop::test
