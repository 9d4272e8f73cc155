// The SO(3) helpers of math/so3.hpp: skew, exp and log against Eigen's AngleAxis, their
// round trips across angles from 0 to pi (Taylor branches, the switch to the symmetric
// part near a half turn, exactly pi), and the left Jacobian and its inverse against
// central differences and against each other.
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "concerto/core/so3.hpp"
#include "expr/finite_difference.hpp"

namespace concerto::test {
namespace {

constexpr double kPi = std::numbers::pi;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using Rng = std::mt19937_64;

V3 random_unit(Rng& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  V3 v;
  do {
    v = V3(n(rng), n(rng), n(rng));
  } while (v.norm() < 1e-3);
  return v.normalized();
}

// Angles where so3 changes formula or loses digits, and a spread between them.
std::vector<double> test_angles() {
  std::vector<double> a = {0.0,  1e-300, 1e-15, 1e-12, 1e-9,  1e-6,  1e-4,  9.999e-4, 1e-3,
                           1.001e-3, 2e-3, 1e-2,  0.1,   0.5,   1.0,   2.0,   3.0,      kPi - 0.1003,
                           kPi - 0.1001, kPi - 1e-2, kPi - 1e-3, kPi - 1e-4, kPi - 1e-5, kPi - 1e-6, kPi - 1e-9};
  for (int k = 0; k < 60; ++k) a.push_back(kPi * (k + 0.5) / 60.0);
  // Just above the Taylor switch, densely: a closed form's loss to cancellation there
  // depends on how each angle's cosine happens to round, so one angle can look exact.
  for (int k = 0; k < 100; ++k) a.push_back(1e-3 * std::pow(30.0, k / 99.0));
  return a;
}

M3 angle_axis(double angle, const V3& axis) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

TEST(So3, SkewIsTheCrossProduct) {
  Rng rng(601);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int n = 0; n < 1000; ++n) {
    const V3 a(u(rng), u(rng), u(rng)), b(u(rng), u(rng), u(rng));
    EXPECT_TRUE(agree(so3::skew(a) * b, a.cross(b), {1e-15, 1e-15}));
    EXPECT_TRUE(agree(so3::skew(a).transpose(), -so3::skew(a), {0.0, 0.0}));
  }
}

TEST(So3, RotationAboutMatchesAngleAxis) {
  Rng rng(602);
  for (double angle : test_angles()) {
    for (int n = 0; n < 20; ++n) {
      const V3 axis = random_unit(rng);
      EXPECT_TRUE(agree(so3::rotation_about(axis, angle), angle_axis(angle, axis), {4e-15, 0.0})) << angle;
      EXPECT_TRUE(agree(so3::rotation_about(axis, -angle), angle_axis(-angle, axis), {4e-15, 0.0})) << angle;
    }
  }
}

// Two formulas of the same rotation agree to a few roundings of O(1) entries (4e-15).
TEST(So3, ExpMatchesAngleAxis) {
  Rng rng(603);
  for (double angle : test_angles()) {
    for (int n = 0; n < 20; ++n) {
      const V3 axis = random_unit(rng);
      EXPECT_TRUE(agree(so3::exp(angle * axis), angle_axis(angle, axis), {4e-15, 0.0})) << angle;
    }
  }
  // Past a half turn and a full turn.
  for (int n = 0; n < 200; ++n) {
    const V3 axis = random_unit(rng);
    const double angle = std::uniform_real_distribution<double>(kPi, 3.0 * kPi)(rng);
    EXPECT_TRUE(agree(so3::exp(angle * axis), angle_axis(angle, axis), {1e-14, 0.0})) << angle;
  }
}

// log(exp(phi)) == phi for |phi| < pi, to 1e-14: log is well conditioned up to pi
// (J_l^-1 stays bounded), so a rounding error of 1e-16 in R moves phi by about as much.
TEST(So3, LogInvertsExpFromZeroToAHalfTurn) {
  Rng rng(604);
  for (double angle : test_angles()) {
    for (int n = 0; n < 20; ++n) {
      const V3 phi = angle * random_unit(rng);
      const M3 r = angle_axis(angle, phi.norm() > 0 ? V3(phi.normalized()) : V3::UnitX());
      EXPECT_TRUE(agree(so3::log(r), phi, {1e-14, 0.0})) << "angle " << angle;
      EXPECT_TRUE(agree(so3::log(so3::exp(phi)), phi, {1e-14, 0.0})) << "angle " << angle;
    }
  }
}

// exp(log(R)) == R for rotations drawn uniformly (random unit quaternions).
TEST(So3, ExpInvertsLogOnRandomRotations) {
  Rng rng(605);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    const M3 r = q.normalized().toRotationMatrix();
    const V3 phi = so3::log(r);
    EXPECT_LE(phi.norm(), kPi + 1e-15);
    EXPECT_TRUE(agree(so3::exp(phi), r, {1e-14, 0.0}));
    EXPECT_TRUE(agree(phi, rotation_vector<double>(r), {1e-13, 1e-13}));
  }
}

// Exactly a half turn: R = 2 a a' - I, the skew part is zero and carries no axis.
TEST(So3, LogOfExactHalfTurns) {
  Rng rng(606);
  std::vector<V3> axes = {V3::UnitX(), V3::UnitY(), V3::UnitZ(), -V3::UnitX(), V3(1, 1, 0).normalized(),
                          V3(1, -1, 1).normalized()};
  for (int n = 0; n < 200; ++n) axes.push_back(random_unit(rng));
  for (const V3& a : axes) {
    const M3 r = 2.0 * a * a.transpose() - M3::Identity();
    const V3 phi = so3::log(r);
    EXPECT_NEAR(phi.norm(), kPi, 1e-14) << a.transpose();
    EXPECT_NEAR(std::abs(phi.normalized().dot(a)), 1.0, 1e-14) << a.transpose();  // the axis, either sign
    EXPECT_TRUE(agree(so3::exp(phi), r, {1e-14, 0.0})) << a.transpose();
  }
  EXPECT_TRUE(agree(so3::log(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix()), V3(kPi, 0, 0), {1e-15, 0.0}));
}

// The left Jacobian is the angular velocity (base coordinates) of exp per unit change of
// phi: column i == log(exp(phi + h e_i) exp(phi - h e_i)') / 2h, h = 1e-6.
TEST(So3, LeftJacobianIsTheDerivativeOfExp) {
  Rng rng(607);
  const double h = 1e-6;
  for (double angle : test_angles()) {
    for (int n = 0; n < 10; ++n) {
      const V3 phi = angle * random_unit(rng);
      M3 fd;
      for (int i = 0; i < 3; ++i) {
        const M3 plus = so3::exp(phi + h * V3::Unit(i));
        const M3 minus = so3::exp(phi - h * V3::Unit(i));
        fd.col(i) = rotation_vector<double>(M3(plus * minus.transpose())) / (2.0 * h);
      }
      EXPECT_TRUE(agree(so3::left_jacobian(phi), fd, {1e-8, 1e-7})) << "angle " << angle;
    }
  }
}

// d log(R) / dt == J_l^-1(log R) w for R turning at w (base coordinates): the difference of
// log(exp(+h w) R) and log(exp(-h w) R), with h = 1e-6 kept below (pi - angle) / 10.
TEST(So3, LeftJacobianInverseIsTheDerivativeOfLog) {
  Rng rng(608);
  for (double angle : test_angles()) {
    if (kPi - angle < 1e-5) continue;  // the step would reach the kink at pi
    const double h = std::min(1e-6, (kPi - angle) / 10.0);
    for (int n = 0; n < 10; ++n) {
      const V3 phi = angle * random_unit(rng);
      const M3 r = so3::exp(phi);
      M3 fd;
      for (int i = 0; i < 3; ++i) {
        const V3 plus = so3::log(M3(angle_axis(h, V3::Unit(i)) * r));
        const V3 minus = so3::log(M3(angle_axis(-h, V3::Unit(i)) * r));
        fd.col(i) = (plus - minus) / (2.0 * h);
      }
      EXPECT_TRUE(agree(so3::left_jacobian_inverse(phi), fd, {1e-8, 1e-7})) << "angle " << angle;
    }
  }
}

// J_l(phi) J_l^-1(phi) == I to rounding (1e-13, about 500 eps for products of O(1) 3x3
// matrices), on both sides of the Taylor switches at 1e-3, where a closed form that
// cancels (1 - cos t for small t) would lose digits.
TEST(So3, LeftJacobianTimesItsInverseIsTheIdentity) {
  Rng rng(609);
  for (double angle : test_angles()) {
    for (int n = 0; n < 20; ++n) {
      const V3 phi = angle * random_unit(rng);
      const M3 product = so3::left_jacobian(phi) * so3::left_jacobian_inverse(phi);
      EXPECT_TRUE(agree(product, M3::Identity(), {1e-13, 0.0})) << "angle " << angle;
      const M3 other = so3::left_jacobian_inverse(phi) * so3::left_jacobian(phi);
      EXPECT_TRUE(agree(other, M3::Identity(), {1e-13, 0.0})) << "angle " << angle;
    }
  }
}

// J_l(phi) = exp(phi) J_l(-phi): the left and right Jacobians differ by the rotation; to
// 1e-14 (about 50 eps) on both sides of the Taylor switch.
TEST(So3, LeftJacobianRelatesToTheRightJacobian) {
  Rng rng(610);
  for (double angle : test_angles()) {
    const V3 phi = angle * random_unit(rng);
    EXPECT_TRUE(agree(so3::left_jacobian(phi), M3(so3::exp(phi) * so3::left_jacobian(-phi)), {1e-14, 0.0}))
        << "angle " << angle;
  }
}

}  // namespace
}  // namespace concerto::test
