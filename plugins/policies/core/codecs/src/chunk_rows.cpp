#include "action_codecs/chunk_rows.hpp"

#include <stdexcept>

namespace gambench::action_codecs {

void check_same_shape(const std::vector<Eigen::MatrixXd>& chunks, const std::string& codec) {
  if (chunks.empty()) throw std::invalid_argument(codec + ": no training chunks");
  for (const auto& chunk : chunks) {
    if (chunk.rows() != chunks.front().rows() || chunk.cols() != chunks.front().cols()) {
      throw std::invalid_argument(codec + ": the training chunks differ in shape");
    }
  }
}

Eigen::MatrixXd stacked_rows(const std::vector<Eigen::MatrixXd>& chunks, const std::string& codec) {
  check_same_shape(chunks, codec);
  const Eigen::Index length = chunks.front().rows();
  Eigen::MatrixXd rows(static_cast<Eigen::Index>(chunks.size()) * length, chunks.front().cols());
  for (std::size_t c = 0; c < chunks.size(); ++c) rows.middleRows(static_cast<Eigen::Index>(c) * length, length) = chunks[c];
  return rows;
}

}  // namespace gambench::action_codecs
