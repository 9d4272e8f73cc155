// Column sets: an expression's Jacobian holds exactly the blocks it reads, ordered by id
// with time last and only when used; results read by group; ColumnLayout scatters a
// Jacobian into the right QP columns; inputs and parameters read their slots with a zero
// Jacobian.
#include <type_traits>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

using expr::Block;
using expr::Columns;
using expr::TimeBlock;
using expr::Union;

// Union orders blocks by id, merges shared ones and keeps time last.
static_assert(std::is_same_v<Union<Columns<Block<5, 2>>, Columns<Block<1, 3>>>, Columns<Block<1, 3>, Block<5, 2>>>);
static_assert(std::is_same_v<Union<Columns<Block<1, 3>, TimeBlock>, Columns<Block<5, 2>>>,
                             Columns<Block<1, 3>, Block<5, 2>, TimeBlock>>);
static_assert(std::is_same_v<Union<Columns<Block<4, 1>, Block<9, 2>>, Columns<Block<2, 6>, Block<9, 2>>>,
                             Columns<Block<2, 6>, Block<4, 1>, Block<9, 2>>>);
static_assert(std::is_same_v<expr::UnionOfAll<Columns<Block<3, 1>>, expr::NoColumns, Columns<Block<0, 2>>,
                                              Columns<TimeBlock>>::type,
                             Columns<Block<0, 2>, Block<3, 1>, TimeBlock>>);
using Mixed = Columns<Block<0, 7>, Block<2, 3>, TimeBlock>;
static_assert(Mixed::kSize == 11 && Mixed::kVariableSize == 10 && Mixed::has_time);
static_assert(Mixed::offset_of(0) == 0 && Mixed::offset_of(2) == 7 && Mixed::offset_of(expr::kTimeBlockId) == 10);
static_assert(Mixed::offset_of(1) == -1 && !Mixed::contains(1) && Mixed::contains(2));

// One robot's expression has that robot's 7 columns only, and no time column.
using IiwaFlangeZ = decltype(expr::z_of(expr::origin(expr::flange<Iiwa>())));
static_assert(IiwaFlangeZ::Cols::kSize == 7 && !IiwaFlangeZ::Cols::has_time);
static_assert(std::is_same_v<IiwaFlangeZ::Cols, Columns<Iiwa::BlockType>>);
using LwrLinkAxis = decltype(expr::unit_z(expr::link_frame<Lwr>(3)));
static_assert(std::is_same_v<LwrLinkAxis::Cols, Columns<Lwr::BlockType>>);
// A pose difference between the two robots has both robots' 14 columns.
using BetweenRobots = decltype(expr::pose_difference(expr::flange<Lwr>(), expr::flange<Iiwa>()));
static_assert(BetweenRobots::Cols::kSize == 14 && !BetweenRobots::Cols::has_time);
static_assert(std::is_same_v<BetweenRobots::Cols, Columns<Iiwa::BlockType, Lwr::BlockType>>);
// Time appears only when used, and then last.
using Timed = decltype(expr::time() * expr::norm(expr::origin(expr::flange<Lwr>())) + expr::feature<MoreFeatures>(1));
static_assert(std::is_same_v<Timed::Cols, Columns<Lwr::BlockType, MoreFeatures::BlockType, TimeBlock>>);
// Constants, inputs and parameters add no columns.
using Untimed = decltype(expr::feature<Features>(0) * expr::parameter<expr::Scalar, 0>() +
                         expr::input<expr::Scalar, 1>() + 2.0);
static_assert(std::is_same_v<Untimed::Cols, Columns<Features::BlockType>>);
static_assert(decltype(expr::constant(1.0) + expr::input<expr::Scalar, 0>())::Cols::kSize == 0);

TEST(Columns, OperandOrderDoesNotChangeTheColumnOrder) {
  const auto ab = expr::feature<MoreFeatures>(0) + 3.0 * expr::feature<Features>(2);
  const auto ba = 3.0 * expr::feature<Features>(2) + expr::feature<MoreFeatures>(0);
  static_assert(std::is_same_v<decltype(ab)::Cols, decltype(ba)::Cols>);
  static_assert(std::is_same_v<decltype(ab)::Cols, Columns<Features::BlockType, MoreFeatures::BlockType>>);
  TestContext ctx = make_context();
  const auto rab = ab.eval(ctx);
  const auto rba = ba.eval(ctx);
  Eigen::Matrix<double, 1, 5> expected;
  expected << 0, 0, 3, 1, 0;
  EXPECT_EQ(rab.jacobian, expected);
  EXPECT_EQ(rba.jacobian, expected);
}

TEST(Columns, ResultsReadByGroup) {
  TestContext ctx = make_context();
  Rng rng(701);
  const Point x = random_point(rng);
  Points::load(ctx, x);
  const auto e = expr::origin(expr::flange<Iiwa>()) * (expr::time() + 2.0 * expr::feature<Features>(1));
  const auto r = e.eval(ctx);
  static_assert(decltype(r)::Jacobian::ColsAtCompileTime == 11);
  const Eigen::Vector3d p = ctx.kinematics<Iiwa>().flange().origin;
  const double s = x(Points::kTimeIndex) + 2.0 * x(Points::index_of<Features>(1));
  // The robot's columns: s times the flange's linear Jacobian.
  EXPECT_TRUE(agree(r.jacobian_of<Iiwa>(), (s * ctx.kinematics<Iiwa>().flange_jacobian().topRows<3>()).eval(),
                    {1e-15, 1e-15}));
  Eigen::Matrix3d features = Eigen::Matrix3d::Zero();
  features.col(1) = 2.0 * p;
  EXPECT_TRUE(agree(r.jacobian_of<Features>(), features, {1e-15, 1e-15}));
  EXPECT_TRUE(agree(r.time_derivative(), p, {1e-15, 1e-15}));
  // A group the expression does not read gives zero columns.
  EXPECT_EQ(r.jacobian_of<Lwr>(), (Eigen::Matrix<double, 3, 7>::Zero()));
  EXPECT_EQ(r.jacobian_of<MoreFeatures>(), (Eigen::Matrix<double, 3, 2>::Zero()));
  // Without time the time derivative is zero.
  const auto untimed = expr::origin(expr::flange<Iiwa>()).eval(ctx);
  EXPECT_EQ(untimed.time_derivative(), Eigen::Vector3d::Zero());
}

// add_jacobian adds each group's block at the group's QP offset, drops the time column
// and groups without a place, and keeps what the QP matrix held.
TEST(Columns, ColumnLayoutScattersIntoTheQpColumns) {
  TestContext ctx = make_context();
  Rng rng(702);
  Points::load(ctx, random_point(rng));
  const auto e = expr::pose_difference(expr::flange<Iiwa>(),
                                       expr::flange<Lwr>() * expr::make_frame(expr::rot_z(expr::time()),
                                                                              expr::make_vector(expr::feature<Features>(0),
                                                                                                expr::feature<MoreFeatures>(1), 0.0)));
  const auto r = e.eval(ctx);
  static_assert(decltype(r)::ColumnsType::kSize == 7 + 7 + 3 + 2 + 1);

  expr::ColumnLayout<TestSpace> layout;
  layout.place<Lwr>(0);
  layout.place<Features>(7);
  layout.place<Iiwa>(12);  // MoreFeatures has no place in this QP
  EXPECT_EQ(layout.offset<Iiwa>(), 12);
  EXPECT_EQ(layout.offset<MoreFeatures>(), -1);
  Eigen::Matrix<double, 6, 20> qp = Eigen::Matrix<double, 6, 20>::Constant(0.5);
  layout.add_jacobian(r, qp);

  Eigen::Matrix<double, 6, 20> expected = Eigen::Matrix<double, 6, 20>::Constant(0.5);
  expected.middleCols<7>(0) += r.jacobian_of<Lwr>();
  expected.middleCols<3>(7) += r.jacobian_of<Features>();
  expected.middleCols<7>(12) += r.jacobian_of<Iiwa>();
  EXPECT_EQ(qp, expected);
  // The scattered blocks are not zero (so the test would notice a block left out).
  EXPECT_GT(r.jacobian_of<Lwr>().norm(), 0.1);
  EXPECT_GT(r.jacobian_of<Iiwa>().norm(), 0.1);
  EXPECT_GT(r.jacobian_of<Features>().norm(), 0.1);
  EXPECT_GT(r.jacobian_of<MoreFeatures>().norm(), 0.1);
  EXPECT_GT(r.time_derivative().norm(), 0.1);
}

// Inputs and parameters read their slots (a rotation column-major, a frame's rotation
// then its origin) and have no Jacobian columns.
TEST(Columns, InputsAndParametersReadTheirSlots) {
  TestContext ctx = make_context();
  for (int i = 0; i < TestContext::kInputs; ++i) ctx.inputs()[i] = 0.25 * i;
  for (int i = 0; i < TestContext::kParameters; ++i) ctx.parameters()[i] = -0.5 * i;
  EXPECT_EQ((expr::input<expr::Scalar, 3>().eval(ctx).value), 0.75);
  EXPECT_EQ((expr::parameter<expr::Vector3, 2>().eval(ctx).value), Eigen::Vector3d(-1.0, -1.5, -2.0));
  Eigen::Matrix3d r;
  r << 1, 4, 7, 2, 5, 8, 3, 6, 9;
  EXPECT_EQ((expr::input<expr::Rotation, 4>().eval(ctx).value), (0.25 * (r + 3.0 * Eigen::Matrix3d::Ones())).eval());
  const Frame f = expr::parameter<expr::FrameKind, 10>().eval(ctx).value;
  EXPECT_EQ(f.rotation, (-0.5 * (r + 9.0 * Eigen::Matrix3d::Ones())).eval());
  EXPECT_EQ(f.origin, Eigen::Vector3d(-9.5, -10.0, -10.5));
  // Inside an expression: the Jacobian of p * x is p in x's column, nothing for p.
  Points::load(ctx, Point::Zero());
  const auto e = expr::parameter<expr::Scalar, 4>() * expr::feature<Features>(2);
  static_assert(std::is_same_v<decltype(e)::Cols, Columns<Features::BlockType>>);
  EXPECT_EQ(e.eval(ctx).jacobian, (Eigen::Matrix<double, 1, 3>(0.0, 0.0, -2.0)));
}

// set_values recomputes the robot's kinematics at once: a frame read after it reflects
// the new joints.
TEST(Columns, SettingJointsRecomputesTheKinematics) {
  TestContext ctx = make_context();
  const auto flange = expr::flange<Lwr>();
  const Eigen::Vector3d straight = flange.eval(ctx).value.origin;
  EXPECT_TRUE(agree(straight, Eigen::Vector3d(0, 0, 0.11 + 0.2005 + 0.2 + 0.2 + 0.2 + 0.19 + 0.078), {1e-15, 0.0}));
  Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::Zero();
  q(1) = 0.5;
  ctx.set_values<Lwr>(q);
  const Frame bent = flange.eval(ctx).value;
  const double arm = 0.2 + 0.2 + 0.2 + 0.19 + 0.078;  // from joint 2 to the flange
  // Joint 2 turns about -y: the arm tips towards -x.
  EXPECT_TRUE(agree(bent.origin, Eigen::Vector3d(-arm * std::sin(0.5), 0, 0.11 + 0.2005 + arm * std::cos(0.5)),
                    {1e-15, 0.0}));
}

}  // namespace
}  // namespace concerto::test
