// The rows each constraint writes, against the control laws of DESIGN.md section 1 computed
// independently here (the flange Jacobian from the kinematics, the orientation error by
// Eigen's AngleAxis): position level with feed-forward and the time derivative, targets on
// feature variables, saturation, the model/measurement split, bounds, velocity level, weights.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "concerto/task/position_bounds.hpp"
#include "concerto/task/position_constraint.hpp"
#include "concerto/task/velocity_constraint.hpp"
#include "task_fixture.hpp"

namespace concerto::test {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

class ConstraintRows : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_TRUE(problem_.resize(kColumns, 0, 12)); }
  ArmContext ctx_ = make_arm_context(arm_home());
  ArmLayout layout_ = make_arm_layout();
  ArmProblem problem_;
};

TEST_F(ConstraintRows, FramePositionConstraintIsTheProportionalLaw) {
  const Frame flange = ctx_.kinematics<Arm>().flange();
  Frame target;
  target.rotation = Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, -1).normalized()).toRotationMatrix() * flange.rotation;
  target.origin = flange.origin + Eigen::Vector3d(0.03, -0.02, 0.05);
  auto c = task::position_constraint(expr::flange<Arm>(), expr::constant(target), 4.0);
  c.level = 2;
  ASSERT_TRUE(c.weight.reset(3.0));
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 0.5));
  EXPECT_EQ(writer.rows_written(), 6);
  Vector6 expected;
  expected << 4.0 * Eigen::Vector3d(0.03, -0.02, 0.05), 4.0 * rotation_vector(target.rotation * flange.rotation.transpose());
  const auto jacobian = ctx_.kinematics<Arm>().flange_jacobian();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(problem_.lo[i], expected[i], 1e-12) << i;
    EXPECT_EQ(problem_.lo[i], problem_.hi[i]);
    EXPECT_EQ(problem_.level[static_cast<std::size_t>(i)], 2);
    EXPECT_DOUBLE_EQ(problem_.weight[i], 1.5);  // weight times the factor
    for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(problem_.J(i, j), jacobian(i, j));
    EXPECT_EQ(problem_.J(i, 7), 0.0);  // the target does not move with chi
  }
  EXPECT_NEAR(c.residual(), (expected / 4.0).norm(), 1e-12);
}

// Target p(chi, t) = p0 + chi (p1 - p0) + t v: the target's Jacobian enters with a minus
// sign in chi's column, its time derivative v as feed-forward.
TEST_F(ConstraintRows, TargetOnAFeatureVariableAndTime) {
  const Eigen::Vector3d p0(0.4, 0.1, 0.5), p1(0.6, -0.1, 0.4), v(0.01, 0.02, -0.03);
  const double chi = 0.3, t = 2.0;
  Eigen::Matrix<double, 1, 1> chi_value;
  chi_value << chi;
  ctx_.set_values<Path>(chi_value);
  ctx_.set_time(t);
  const auto target = expr::constant(p0) + expr::feature<Path>(0) * expr::constant(Eigen::Vector3d(p1 - p0)) +
                      expr::time() * expr::constant(v);
  auto c = task::position_constraint(expr::origin(expr::flange<Arm>()), target, 2.0);
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 1.0));
  const Eigen::Vector3d flange = ctx_.kinematics<Arm>().flange().origin;
  const Eigen::Vector3d expected = 2.0 * (p0 + chi * (p1 - p0) + t * v - flange) + v;
  const auto jacobian = ctx_.kinematics<Arm>().flange_jacobian();
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(problem_.lo[i], expected[i], 1e-12);
    for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(problem_.J(i, j), jacobian(i, j));
    EXPECT_DOUBLE_EQ(problem_.J(i, 7), -(p1 - p0)[i]);
  }
}

TEST_F(ConstraintRows, SaturationKeepsTheDirection) {
  const Frame flange = ctx_.kinematics<Arm>().flange();
  Frame target = flange;
  target.origin += Eigen::Vector3d(0.3, 0.4, 0.0);  // 0.5 m away
  target.rotation = Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ()).toRotationMatrix() * flange.rotation;
  auto c = task::position_constraint(expr::flange<Arm>(), expr::constant(target), 4.0);
  c.saturation = {0.25, 0.5};  // m/s, rad/s
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 1.0));
  const Eigen::Vector3d linear(problem_.lo[0], problem_.lo[1], problem_.lo[2]);
  const Eigen::Vector3d angular(problem_.lo[3], problem_.lo[4], problem_.lo[5]);
  EXPECT_NEAR(linear.norm(), 0.25, 1e-12);
  EXPECT_NEAR(linear.normalized().dot(Eigen::Vector3d(0.6, 0.8, 0.0)), 1.0, 1e-12);
  EXPECT_NEAR(angular.norm(), 0.5, 1e-12);
  EXPECT_NEAR(angular.normalized().dot(Eigen::Vector3d::UnitZ()), 1.0, 1e-9);
  // Below the limit nothing changes.
  c.saturation = {10.0, 10.0};
  ArmWriter again(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, again, 1.0));
  EXPECT_NEAR(problem_.lo[0], 4.0 * 0.3, 1e-12);
}

// Jacobian from the model (joint 2), error from a measured input.
TEST_F(ConstraintRows, ModelMeasurementSplit) {
  ctx_.inputs()[3] = 0.7;  // the measured value
  auto c = task::measured_position_constraint(expr::joint<Arm>(2), expr::input<expr::Scalar, 3>(), expr::constant(1.0),
                                              5.0);
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 1.0));
  EXPECT_NEAR(problem_.lo[0], 5.0 * (1.0 - 0.7), 1e-12);
  for (int j = 0; j < kColumns; ++j) EXPECT_EQ(problem_.J(0, j), j == 2 ? 1.0 : 0.0);
}

TEST_F(ConstraintRows, BoundsAtPositionLevel) {
  const double q1 = arm_home()[1];  // 0.6
  Eigen::Vector2d lower(q1 - 0.1, -kInf), upper(kInf, 0.5);
  const auto e = expr::stack(expr::joint<Arm>(1), expr::joint<Arm>(3) + expr::time());
  ctx_.set_time(1.0);  // joint 3 + t = -0.2: inside (-inf, 0.5]
  auto c = task::position_bounds(e, lower, upper, 3.0);
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 1.0));
  EXPECT_NEAR(problem_.lo[0], 3.0 * (-0.1), 1e-12);
  EXPECT_EQ(problem_.hi[0], kInf);
  EXPECT_EQ(problem_.lo[1], -kInf);
  EXPECT_NEAR(problem_.hi[1], 3.0 * (0.5 - (-1.2 + 1.0)) - 1.0, 1e-12);  // minus de/dt|partial = 1
  EXPECT_EQ(c.residual(), 0.0);
  // A violated bound asks for a return at K times the violation, saturated.
  c.lower[0] = q1 + 0.2;
  c.saturation.linear = 0.4;
  ArmWriter again(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, again, 1.0));
  EXPECT_NEAR(problem_.lo[0], 0.4, 1e-12);  // min(3 * 0.2, 0.4)
  EXPECT_NEAR(c.residual(), 0.2, 1e-12);
}

// Admittance: flange twist = A W_meas, A = 0.0025 (m/s)/N, W read from the inputs.
TEST_F(ConstraintRows, VelocityLevelReadsInputs) {
  Vector6 wrench;
  wrench << 20.0, -4.0, 0.0, 0.5, 0.0, -1.0;
  for (int i = 0; i < 6; ++i) ctx_.inputs()[i] = wrench[i];
  auto c = task::velocity_constraint(expr::flange<Arm>(), 0.0025 * expr::input<expr::Vector6, 0>());
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(c.write(ctx_, writer, 1.0));
  const auto jacobian = ctx_.kinematics<Arm>().flange_jacobian();
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(problem_.lo[i], 0.0025 * wrench[i], 1e-15);
    EXPECT_EQ(problem_.hi[i], problem_.lo[i]);
    for (int j = 0; j < 7; ++j) EXPECT_DOUBLE_EQ(problem_.J(i, j), jacobian(i, j));
  }
}

// A weight faded to 0 makes free rows (no Jacobian, unbounded); the rows after it are
// written normally; a writer without room reports it and writes nothing.
TEST_F(ConstraintRows, ZeroWeightRowsAreFreeAndCapacityIsChecked) {
  auto faded = task::position_constraint(expr::joint<Arm>(0), expr::constant(1.0), 1.0);
  auto kept = task::position_constraint(expr::joint<Arm>(1), expr::constant(1.0), 1.0);
  ASSERT_TRUE(faded.weight.reset(0.0));
  ArmWriter writer(problem_, layout_);
  ASSERT_TRUE(faded.write(ctx_, writer, 1.0));
  ASSERT_TRUE(kept.write(ctx_, writer, 2.0));
  EXPECT_EQ(problem_.J.row(0).norm(), 0.0);
  EXPECT_EQ(problem_.lo[0], -kInf);
  EXPECT_EQ(problem_.hi[0], kInf);
  EXPECT_GT(problem_.weight[0], 0.0);  // a valid QP weight
  EXPECT_EQ(problem_.J(1, 1), 1.0);
  EXPECT_NEAR(problem_.lo[1], 1.0 - 0.6, 1e-15);
  EXPECT_EQ(problem_.weight[1], 2.0);
  ASSERT_TRUE(problem_.resize(kColumns, 0, 2));
  auto frame = task::position_constraint(expr::flange<Arm>(), expr::constant(Frame{}), 1.0);
  ArmWriter small(problem_, layout_);
  EXPECT_FALSE(frame.write(ctx_, small, 1.0));
  EXPECT_TRUE(small.overflowed());
  EXPECT_EQ(small.rows_written(), 0);
}

TEST(ConstraintWeight, FadesWithoutAJump) {
  task::ConstraintWeight w(1.0, 0.1);
  ASSERT_TRUE(w.set(11.0));
  EXPECT_EQ(w.value(), 1.0);  // nothing changes before a cycle
  const double dt = 0.001;
  double previous = w.value();
  for (int k = 1; k <= 1000; ++k) {
    w.step(dt);
    const double expected = 11.0 - 10.0 * std::exp(-k * dt / 0.1);
    ASSERT_NEAR(w.value(), expected, 1e-9) << k;
    ASSERT_LE(w.value() - previous, 10.0 * dt / 0.1 + 1e-12);  // at most the lag's initial slope
    previous = w.value();
  }
  EXPECT_FALSE(w.set(-1.0));
  EXPECT_FALSE(w.set(std::nan("")));
  EXPECT_FALSE(w.set(kInf));
  EXPECT_EQ(w.target(), 11.0);
  task::ConstraintWeight instant(2.0, 0.0);
  ASSERT_TRUE(instant.set(5.0));
  instant.step(dt);
  EXPECT_EQ(instant.value(), 5.0);
}

}  // namespace
}  // namespace concerto::test
