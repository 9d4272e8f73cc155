// Comparing concerto's kinematics with Orocos KDL's in tests: frames as 4x4 matrices and an
// entry-wise comparison that names the worst entry. Not RT.
#pragma once

#include <Eigen/Core>
#include <gtest/gtest.h>
#include <kdl/frames.hpp>

#include "concerto/core/frame.hpp"

namespace concerto::test {

inline Eigen::Matrix4d to_matrix(const Frame& f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = f.rotation;
  m.topRightCorner<3, 1>() = f.origin;
  return m;
}

inline Eigen::Matrix4d to_matrix(const KDL::Frame& f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = f.M(r, c);
    m(r, 3) = f.p(r);
  }
  return m;
}

// Every entry within tol (NaN fails); the message names the worst entry.
template <class A, class B>
::testing::AssertionResult all_near(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b, double tol) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "size " << a.rows() << "x" << a.cols() << " vs " << b.rows() << "x"
                                         << b.cols();
  }
  const Eigen::MatrixXd diff = (a - b).cwiseAbs();
  if ((diff.array() <= tol).all()) return ::testing::AssertionSuccess();
  Eigen::Index r = 0, c = 0;
  const double worst = diff.maxCoeff(&r, &c);
  return ::testing::AssertionFailure() << "entry (" << r << "," << c << "): " << a(r, c) << " vs " << b(r, c)
                                       << ", difference " << worst << " > " << tol << "\nfirst:\n"
                                       << a << "\nsecond:\n"
                                       << b;
}

}  // namespace concerto::test
