// put_carrot: "put carrot on plate" (SimplerEnv's WidowX carrot task).
#include <cmath>
#include <gambench/plugin.hpp>

#include "sim/pick_place_task.hpp"

namespace {

gambench::sim::PickPlaceDefinition put_carrot() {
  gambench::sim::PickPlaceDefinition d;
  d.name = "put_carrot";
  d.instruction = "put carrot on plate";
  d.max_steps = 60;
  d.source_asset = "objects/carrot.urdf";
  d.target_asset = "objects/plate.urdf";
  d.source_rest_z = 0.016;
  d.source_material.friction = 0.9;
  d.source_material.rolling_friction = 0.01;  // a round carrot should not roll off the plate
  d.gap_limit = 0.02;
  d.exclusive_contact = true;  // resting on the plate only, not on the table
  d.grid = gambench::sim::corner_pair_grid(d.name, {0.30, 0.0, 0.0}, 0.075, {M_PI, -M_PI / 2});
  d.source_yaws = {M_PI, -M_PI / 2};
  d.min_separation = 0.15;
  d.strategies = {{"approach_left_low", 1, 0.07}, {"approach_right_low", -1, 0.07},
                  {"approach_left_high", 1, 0.11}, {"approach_right_high", -1, 0.11}};
  d.grasp_along = -0.015;
  d.grasp_height = 0.0;
  d.release_clearance = 0.004;  // set it down rather than drop it: it rolls
  return d;
}

}  // namespace

GAMBENCH_REGISTER_PICK_PLACE_TASK(PutCarrotTask, put_carrot, "put_carrot", "WidowX: put carrot on plate")
