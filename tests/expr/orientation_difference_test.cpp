// orientation_difference log(Ra' Rb) and pose_difference [pb - pa; log(Rb Ra')]: values
// against Eigen's AngleAxis, Jacobians against central differences, for random rotations,
// near the identity (|angle| < 1e-4, and exactly 0) and near a half turn (pi - 0.2 ..
// pi - 1e-6), 1000 seeded random cases each.
//
// Near a half turn log has a kink: at pi the rotation vector jumps from phi to -phi. There
// the finite difference is taken of an independent long double model of the same
// function (the operands' formulas, Eigen's quaternion-based AngleAxis in long double),
// with a step adapted to the distance delta = pi - angle: h = min(1e-6, delta / 100). With
// |d angle / dx| < 10 for these operands, x +- h stays on the same side of pi; the test
// checks this (the two sides differ by much less than the 2 pi of a jump) and checks the
// model's value against the expression's, so the model is the expression. Long double
// rounding (1e-19 / h) stays below 1e-10 down to delta = 1e-6.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
constexpr double kPi = std::numbers::pi;
using V3 = Eigen::Vector3d;
using M3 = Eigen::Matrix3d;
using LongPoint = PointOf<long double>;
using LM3 = Eigen::Matrix<long double, 3, 3>;
using LV3 = Eigen::Matrix<long double, 3, 1>;

class OrientationDifference : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

V3 random_unit(Rng& rng) {
  V3 v;
  do {
    v = V3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  } while (v.norm() < 0.25 || v.norm() > 1.0);
  return v.normalized();
}
M3 rotation_by(const V3& rotation_vector) {
  const double angle = rotation_vector.norm();
  return angle == 0.0 ? M3(M3::Identity()) : M3(Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix());
}

TEST_F(OrientationDifference, RandomRotationsAwayFromAHalfTurn) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 401, kCases,
      cases_of<LeftRotation, RightRotation>([](auto a, auto b) { return expr::orientation_difference(a, b); },
                                            [](M3 a, M3 b) { return rotation_vector<double>(a.transpose() * b); },
                                            [](M3 a, M3 b) { return rotation_vector<double>(a.transpose() * b).norm() < kPi - 0.05; })));
}
TEST_F(OrientationDifference, PoseDifferenceOfRandomFramesAwayFromAHalfTurn) {
  using V6 = Eigen::Matrix<double, 6, 1>;
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 402, kCases,
      cases_of<LeftFrame, RightFrame>([](auto a, auto b) { return expr::pose_difference(a, b); },
                                      [](Frame a, Frame b) {
                                        V6 d;
                                        d << b.origin - a.origin, rotation_vector<double>(b.rotation * a.rotation.transpose());
                                        return d;
                                      },
                                      [](Frame a, Frame b) {
                                        return rotation_vector<double>(b.rotation * a.rotation.transpose()).norm() < kPi - 0.05;
                                      })));
}

// Operands a and b = c * K where the constant K makes the relative rotation at the drawn
// point exp(axis * angle): Ra' Rb for orientation_difference (kBase false), Rb Ra' for
// pose_difference (kBase true).
template <bool kBase>
struct RelativePair {
  LeftFrame a;
  RightFrame c;
  Frame k;
  Point x;

  static RelativePair draw(Rng& rng, double angle) {
    RelativePair p{LeftFrame::random(rng), RightFrame::random(rng), Frame{}, random_point(rng)};
    const M3 ra = p.a.rotation.template value<double>(p.x);
    const M3 rc = p.c.rotation.template value<double>(p.x);
    const M3 relative = rotation_by(angle * random_unit(rng));
    p.k.rotation = kBase ? M3(rc.transpose() * relative * ra) : M3(rc.transpose() * ra * relative);
    p.k.origin = V3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    return p;
  }
  [[nodiscard]] auto b_expression() const { return c.expression() * expr::constant(k); }
  // Rb comes from the rotation of the frame product c * K for orientation_difference.
  [[nodiscard]] auto expression() const {
    if constexpr (kBase) {
      return expr::pose_difference(a.expression(), b_expression());
    } else {
      return expr::orientation_difference(a.rotation.expression(), expr::rotation(b_expression()));
    }
  }
  // The value of expression() at x, by the operands' formulas in T.
  template <class T>
  [[nodiscard]] auto model(const PointOf<T>& xt) const {
    using M = Eigen::Matrix<T, 3, 3>;
    using V = Eigen::Matrix<T, 3, 1>;
    const M ra = a.rotation.template value<T>(xt);
    const M rc = c.rotation.template value<T>(xt);
    const M rk = k.rotation.template cast<T>();
    if constexpr (kBase) {
      const V pa = a.origin.template value<T>(xt);
      const V pb = c.origin.template value<T>(xt) + rc * k.origin.template cast<T>();
      Eigen::Matrix<T, 6, 1> d;
      d << pb - pa, rotation_vector<T>(M(rc * rk * ra.transpose()));
      return d;
    } else {
      return rotation_vector<T>(M(ra.transpose() * rc * rk));
    }
  }
};

// Near the identity: angles 10^U(-8, -4) and, one case in ten, exactly 0. log is smooth
// there, so the ordinary double-precision check applies (h = 1e-6 may cross the identity).
template <bool kBase>
auto near_identity_cases() {
  return [](Rng& rng) {
    const double angle = rng() % 10 == 0 ? 0.0 : std::pow(10.0, uniform(rng, -8.0, -4.0));
    const RelativePair<kBase> p = RelativePair<kBase>::draw(rng, angle);
    using E = decltype(p.expression());
    const auto expected = p.template model<double>(p.x);
    return std::optional<Case<E, Point>>{Case<E, Point>{p.expression(), p.x, expected}};
  };
}
TEST_F(OrientationDifference, NearTheIdentity) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 403, kCases, near_identity_cases<false>()));
}
TEST_F(OrientationDifference, PoseDifferenceNearTheIdentity) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 404, kCases, near_identity_cases<true>()));
}

// Near a half turn: delta = pi - angle = 10^U(-6, -0.7), so both sides of so3::log's
// switch to the symmetric part (at about pi - 0.1) and the band pi - 1e-3 .. pi - 1e-6 are
// drawn. See the top of the file for the adapted step in long double.
template <bool kBase>
::testing::AssertionResult check_near_half_turn(TestContext& ctx, std::uint64_t seed, int& in_band) {
  Rng rng(seed);
  const CheckSettings settings;
  double worst = 0.0;
  for (int n = 0; n < kCases; ++n) {
    const double delta = std::pow(10.0, uniform(rng, -6.0, -0.7));
    in_band += delta < 1e-3;
    const RelativePair<kBase> p = RelativePair<kBase>::draw(rng, kPi - delta);
    const auto e = p.expression();
    Points::load(ctx, p.x);
    const auto r = e.eval(ctx);
    const LongPoint xl = p.x.template cast<long double>();
    const auto value = p.template model<long double>(xl);
    const LV3 phi = value.template tail<3>();
    const long double distance = std::numbers::pi_v<long double> - phi.norm();
    if (!(distance > 0.5L * delta && distance < 2.0L * delta))
      return ::testing::AssertionFailure() << "case " << n << ": distance to pi " << static_cast<double>(distance)
                                           << " for delta " << delta;
    const auto value_ok = agree(r.value, value.template cast<double>(), settings.value);
    if (!value_ok) return ::testing::AssertionFailure() << "case " << n << ", delta " << delta << ": value\n" << value_ok.message();

    const long double h = std::min(1e-6L, static_cast<long double>(delta) / 100.0L);
    Eigen::Matrix<double, std::remove_cvref_t<decltype(value)>::RowsAtCompileTime, Points::kSize> fd;
    for (int i = 0; i < Points::kSize; ++i) {
      LongPoint moved = xl;
      moved(i) += h;
      const auto plus = p.template model<long double>(moved);
      moved(i) = xl(i) - h;
      const auto minus = p.template model<long double>(moved);
      if ((plus - minus).norm() > 1.0L)  // a jump across pi is about 2 pi
        return ::testing::AssertionFailure() << "case " << n << ": x +- h straddles the half turn, delta " << delta
                                             << " column " << i << " plus " << plus.transpose().template cast<double>()
                                             << " minus " << minus.transpose().template cast<double>()
                                             << " at x " << value.transpose().template cast<double>();
      fd.col(i) = ((plus - minus) / (2.0L * h)).template cast<double>();
    }
    const auto analytic = Points::full_jacobian(r);
    worst = std::max(worst, worst_entry(analytic, fd, settings.jacobian).ratio);
    const auto jac_ok = agree(analytic, fd, settings.jacobian);
    if (!jac_ok)
      return ::testing::AssertionFailure() << "case " << n << ", delta " << delta << ": Jacobian\n" << jac_ok.message();
  }
  if (std::getenv("CONCERTO_FD_REPORT") != nullptr) std::printf("  worst Jacobian error / tolerance: %.3g\n", worst);
  return ::testing::AssertionSuccess();
}
TEST_F(OrientationDifference, NearAHalfTurn) {
  int in_band = 0;
  EXPECT_TRUE(check_near_half_turn<false>(ctx_, 405, in_band));
  EXPECT_GT(in_band, kCases / 3);
}
TEST_F(OrientationDifference, PoseDifferenceNearAHalfTurn) {
  int in_band = 0;
  EXPECT_TRUE(check_near_half_turn<true>(ctx_, 406, in_band));
  EXPECT_GT(in_band, kCases / 3);
}

}  // namespace
}  // namespace concerto::test
