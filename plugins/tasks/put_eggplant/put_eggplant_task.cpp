// put_eggplant: "put eggplant into yellow basket" (SimplerEnv's WidowX sink task).
#include <cmath>
#include <gambench/plugin.hpp>

#include "sim/pick_place_task.hpp"

namespace {

const double kSourceX = 0.28, kSourceY = 0.11;   // centre of the source positions
const double kBasketX = 0.28, kBasketY = -0.10;  // the basket never moves

std::vector<gambench::EpisodeSpec> eggplant_grid() {
  std::vector<gambench::EpisodeSpec> grid;
  for (double yaw : {0.0, M_PI / 4, -M_PI / 4}) {
    for (double dx : {-0.01, 0.01}) {
      for (double dy : {-0.015, -0.005, 0.005, 0.015}) {
        gambench::EpisodeSpec spec;
        spec.task = "put_eggplant";
        spec.index = static_cast<std::uint32_t>(grid.size());
        spec.parameters = {{"source_x", kSourceX + dx}, {"source_y", kSourceY + dy}, {"source_yaw", yaw},
                           {"target_x", kBasketX},      {"target_y", kBasketY},      {"target_yaw", 0.0}};
        grid.push_back(spec);
      }
    }
  }
  return grid;
}

gambench::sim::PickPlaceDefinition put_eggplant() {
  gambench::sim::PickPlaceDefinition d;
  d.name = "put_eggplant";
  d.instruction = "put eggplant into yellow basket";
  d.max_steps = 120;
  d.source_asset = "objects/eggplant.urdf";
  d.target_asset = "objects/yellow_basket.urdf";
  d.source_rest_z = 0.02;
  d.source_material.friction = 0.9;
  d.source_material.rolling_friction = 0.002;
  d.gap_limit = 0.06;
  d.below_rim_ok = true;
  d.grid = eggplant_grid();
  d.source_box = {kSourceX - 0.03, kSourceY - 0.03, kSourceX + 0.03, kSourceY + 0.03};
  d.target_box = {kBasketX, kBasketY, kBasketX, kBasketY};
  d.min_separation = 0.0;
  d.source_yaws = {0.0, M_PI / 4, -M_PI / 4};
  d.strategies = {{"approach_left_low", 1, 0.10}, {"approach_right_low", -1, 0.10},
                  {"approach_left_high", 1, 0.14}, {"approach_right_high", -1, 0.14}};
  d.grasp_height = 0.002;
  d.speed_min = 0.7;
  d.speed_max = 1.2;
  return d;
}

}  // namespace

GAMBENCH_REGISTER_PICK_PLACE_TASK(PutEggplantTask, put_eggplant, "put_eggplant", "WidowX: put eggplant into yellow basket")
