// put_spoon: "put the spoon on the towel" (SimplerEnv's WidowX spoon task).
#include <cmath>
#include <gambench/plugin.hpp>

#include "sim/pick_place_task.hpp"

namespace {

gambench::sim::PickPlaceDefinition put_spoon() {
  gambench::sim::PickPlaceDefinition d;
  d.name = "put_spoon";
  d.instruction = "put the spoon on the towel";
  d.max_steps = 60;
  d.source_asset = "objects/spoon.urdf";
  d.target_asset = "objects/towel.urdf";
  d.source_rest_z = 0.004;
  d.source_material.friction = 0.9;
  d.gap_limit = 0.02;
  d.grid = gambench::sim::corner_pair_grid(d.name, {0.30, 0.0, 0.0}, 0.075, {0.0, M_PI / 2});
  d.source_yaws = {0.0, M_PI / 2};
  // Across the handle, swinging out to the left or the right, lifting low or high.
  d.strategies = {{"approach_left_low", 1, 0.06}, {"approach_right_low", -1, 0.06},
                  {"approach_left_high", 1, 0.10}, {"approach_right_high", -1, 0.10}};
  d.grasp_along = -0.015;
  d.grasp_height = 0.008;
  return d;
}

}  // namespace

GAMBENCH_REGISTER_PICK_PLACE_TASK(PutSpoonTask, put_spoon, "put_spoon", "WidowX: put the spoon on the towel")
