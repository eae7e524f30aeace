// The orthonormal DCT-II along a chunk's time axis, and its inverse (FAST's transform).
#pragma once

#include <Eigen/Dense>

namespace gambench::action_codecs {

// The N x N orthonormal DCT-II matrix C: C(k, n) = s_k cos(pi (n + 1/2) k / N), with
// s_0 = sqrt(1/N) and s_k = sqrt(2/N). C is orthogonal, so its inverse is its transpose.
Eigen::MatrixXd dct_matrix(Eigen::Index length);

// Row k of the result is frequency k of every column of `signal` (time x dimensions).
Eigen::MatrixXd dct(const Eigen::MatrixXd& signal);
Eigen::MatrixXd inverse_dct(const Eigen::MatrixXd& coefficients);

}  // namespace gambench::action_codecs
