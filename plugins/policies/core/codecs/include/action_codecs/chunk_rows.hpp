// Training chunks (each waypoints x dimensions) as the codecs read them.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace gambench::action_codecs {

// Throws std::invalid_argument, naming `codec`, on no chunks or chunks of different shapes.
void check_same_shape(const std::vector<Eigen::MatrixXd>& chunks, const std::string& codec);
// Every waypoint of every chunk, one row each (after check_same_shape).
Eigen::MatrixXd stacked_rows(const std::vector<Eigen::MatrixXd>& chunks, const std::string& codec);

}  // namespace gambench::action_codecs
