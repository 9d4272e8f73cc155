// Exact equality of double matrices for the round-trip tests of the text formats: the same
// doubles bit for bit (-0 told from 0), not within a tolerance.
#pragma once

#include <cstddef>
#include <cstring>

#include <Eigen/Core>

namespace concerto::test {

// Same sizes and the same bytes (no NaN is expected where it is used).
inline bool same_bits(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         (a.size() == 0 || std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0);
}

}  // namespace concerto::test
