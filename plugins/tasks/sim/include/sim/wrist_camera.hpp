// A camera fixed to the gripper, like Bridge's WidowX wrist camera and LIBERO's
// eye-in-hand view: behind the tool centre point along the approach axis (the tool's
// x), set off to one side of the fingers (the tool's z), looking past the fingertips,
// with a wide lens. It moves and turns with the tool, so the object to grasp appears
// where the gripper will close on it.
#pragma once

#include "sim/renderer.hpp"

namespace gambench::sim {

struct WristMount {
  double behind = 0.11;       // m behind the tool centre point, along -x
  double aside = 0.04;        // m along the tool's z, off the fingers' closing plane
  double look_ahead = 0.06;   // m past the tool centre point the camera aims at
  double horizontal_fov_degrees = 90.0;
};

// The wrist camera for a tool pose in the world, at width x height pixels.
Camera wrist_camera(const Transform& tool, int width, int height, const WristMount& mount = {});

}  // namespace gambench::sim
