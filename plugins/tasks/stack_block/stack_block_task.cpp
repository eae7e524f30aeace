// stack_block: "stack the green block on the yellow block" (SimplerEnv's WidowX task).
#include <cmath>
#include <gambench/plugin.hpp>

#include "sim/pick_place_task.hpp"

namespace {

gambench::sim::PickPlaceDefinition stack_block() {
  gambench::sim::PickPlaceDefinition d;
  d.name = "stack_block";
  d.instruction = "stack the green block on the yellow block";
  d.max_steps = 60;
  d.source_asset = "objects/green_block.urdf";
  d.target_asset = "objects/yellow_block.urdf";
  d.target_static = false;
  d.source_rest_z = 0.015;
  d.target_rest_z = 0.015;
  d.source_material.friction = 0.8;
  d.target_material.friction = 0.8;
  d.gap_limit = 0.02;
  d.exclusive_contact = true;
  // Two squares (half-edges 5 and 10 cm), 12 ordered corner pairs each, one yaw.
  d.grid = gambench::sim::corner_pair_grid(d.name, {0.30, 0.0, 0.0}, 0.05, {0.0});
  const auto wide = gambench::sim::corner_pair_grid(d.name, {0.30, 0.0, 0.0}, 0.10, {0.0}, 12);
  d.grid.insert(d.grid.end(), wide.begin(), wide.end());
  d.min_separation = 0.08;
  d.source_yaws = {0.0};
  // A cube is the same grasp across either pair of faces: the expert takes the pair
  // nearest the gripper's heading.
  d.grasp_symmetry = M_PI / 2;
  d.strategies = {{"approach_left_low", 1, 0.06}, {"approach_right_low", -1, 0.06},
                  {"approach_left_high", 1, 0.10}, {"approach_right_high", -1, 0.10}};
  d.grasp_height = 0.003;
  d.release_clearance = 0.0;  // the block sits ~2.5 mm above the grasp point: a short, gentle drop
  return d;
}

}  // namespace

GAMBENCH_REGISTER_PICK_PLACE_TASK(StackBlockTask, stack_block, "stack_block", "WidowX: stack the green block on the yellow block")
