#include "action_codecs/dct.hpp"

#include <gtest/gtest.h>

namespace gambench::action_codecs {
namespace {

TEST(Dct, TheMatrixIsOrthonormal) {
  for (const Eigen::Index length : {1, 2, 7, 16}) {
    const Eigen::MatrixXd c = dct_matrix(length);
    EXPECT_LT((c * c.transpose() - Eigen::MatrixXd::Identity(length, length)).cwiseAbs().maxCoeff(), 1e-12) << length;
  }
}

TEST(Dct, RoundTripIsExactBeforeRounding) {
  const Eigen::MatrixXd signal = Eigen::MatrixXd::Random(16, 7);
  EXPECT_LT((inverse_dct(dct(signal)) - signal).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Dct, AConstantSignalHasOnlyTheZeroFrequency) {
  const Eigen::MatrixXd signal = Eigen::MatrixXd::Constant(8, 2, 0.5);
  const Eigen::MatrixXd coefficients = dct(signal);
  EXPECT_NEAR(coefficients(0, 0), 0.5 * std::sqrt(8.0), 1e-12);
  EXPECT_LT(coefficients.bottomRows(7).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Dct, RefusesAnEmptyLength) { EXPECT_THROW(dct_matrix(0), std::invalid_argument); }

}  // namespace
}  // namespace gambench::action_codecs
