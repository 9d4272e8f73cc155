// CollisionAvoidance in a two-arm simple simulation (an iiwa14 and an LWR4 facing it):
// its rows against J_d and K (margin - d), the saturated return of a violated pair, and two
// arms driven toward each other that keep their distance while the lower-weighted one yields.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"
#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/geometry/sphere_capsule_distance.hpp"
#include "concerto/geometry/sphere_distance.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/skill/collision_avoidance.hpp"
#include "concerto/skill/skill_concept.hpp"
#include "concerto/task/qp_assembly.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "concerto/task/velocity_constraint.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace concerto::test {
namespace {

using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using Space = expr::VariableSpace<Iiwa, Lwr>;
using Context = expr::EvalContext<Space, 8, 8>;
using Layout = expr::ColumnLayout<Space>;
constexpr int kMaxRows = 32;
using Problem = qp::HierarchicalProblem<14, 0, kMaxRows>;
using Solver = qp::HierarchicalSolver<14, 0, kMaxRows, 3>;
using Writer = task::TaskRowWriter<Problem, Layout>;
using Vector7 = Eigen::Matrix<double, 7, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The LWR4's base 1.2 m along the iiwa's x, turned by pi about z so that the two face each
// other. The kinematics has no base-offset parameter, but a chain may start with a fixed
// segment: this one makes every LWR4 frame and Jacobian come out in the iiwa's base frame
// (the world of this test). 1.2 m rather than 0.9 m: both flanges then point at each other
// 0.3 m apart with both elbows well inside their limits (closer, the elbows must fold to
// within 0.1 rad of their 2.09 rad limits).
constexpr double kBaseDistance = 1.2;  // m
SerialChain<8> lwr4_facing_iiwa() {
  SerialChain<8> chain;
  chain.segments[0] = {JointType::kFixed, {kBaseDistance, 0.0, 0.0}, {0.0, 0.0, std::numbers::pi}, {1.0, 0.0, 0.0},
                       0.0, 0.0, 0.0};
  for (int i = 0; i < 7; ++i) chain.segments[static_cast<std::size_t>(i + 1)] = robots::kKukaLwr4.segments[static_cast<std::size_t>(i)];
  chain.segment_count = 8;
  return chain;
}

// Start: both arms in their x-z plane, elbows up, flanges pointing at each other and 0.39
// rad down; iiwa flange at (0.415, 0, 0.713), LWR4 flange at (0.828, 0, 0.730) m (world).
Vector7 iiwa_start() {
  Vector7 q;
  q << 0.0, -0.244, 0.0, -1.83, 0.0, 0.38, 0.0;
  return q;
}
Vector7 lwr_start() {
  Vector7 q;
  q << 0.0, 0.216, 0.0, 1.634, 0.0, -0.55, 0.0;
  return q;
}

// The pairs. A: the tool capsules (last link to a tool tip 6 cm out along the flange z,
// radius 5 cm) of the two arms; B: the iiwa's tool-tip ball (4 cm) against the LWR4's
// forearm capsule (link 3 to link 5 origins, 7 cm); C: the two elbows as 10 cm balls.
// All points in world coordinates, m.
constexpr double kToolLength = 0.06;
constexpr double kToolRadius = 0.05;
const Eigen::Vector3d kTool(0.0, 0.0, kToolLength);  // in flange coordinates
auto iiwa_tip() { return expr::apply(expr::flange<Iiwa>(), kTool); }
auto lwr_tip() { return expr::apply(expr::flange<Lwr>(), kTool); }
auto tool_capsules() {
  return geometry::capsule_distance(expr::origin(expr::link_frame<Iiwa>(6)), iiwa_tip(), kToolRadius,
                                    expr::origin(expr::link_frame<Lwr>(5)), lwr_tip(), kToolRadius);
}
auto make_avoidance() {
  return skill::collision_avoidance(
      tool_capsules(),
      geometry::sphere_capsule_distance(iiwa_tip(), 0.04, expr::origin(expr::link_frame<Lwr>(3)),
                                        expr::origin(expr::link_frame<Lwr>(5)), 0.07),
      geometry::sphere_distance(expr::origin(expr::link_frame<Iiwa>(3)), 0.1, expr::origin(expr::link_frame<Lwr>(3)),
                                0.1));
}
using Avoidance = decltype(make_avoidance());
static_assert(skill::Skill<Avoidance>);
static_assert(Avoidance::kType == skill::SkillType::kIII);
static_assert(Avoidance::kRows == 3);

// A constant desired flange twist [v; 0] (m/s, world), on level 2.
using FlangeMotion = task::VelocityConstraint<expr::RobotFrame<Iiwa>, expr::Constant<expr::Vector6>>;
using LwrFlangeMotion = task::VelocityConstraint<expr::RobotFrame<Lwr>, expr::Constant<expr::Vector6>>;

void set_limits(const SerialChain<8>& chain, task::JointLimits<7>& limits) {
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = chain.joint(j);
    limits.position_min[j] = s->lower;
    limits.position_max[j] = s->upper;
    limits.velocity_max[j] = s->velocity;
  }
  limits.acceleration_max.setConstant(10.0);  // rad/s^2
}

// Two arms, joints integrating the commanded velocities exactly, dt = 1 ms, one prioritized
// QP a cycle: the joint limits hard, recovery rows and collision rows on level 1 (or the
// skill's level), the flange motions on theirs.
struct TwoArmSimulation {
  double dt = 0.001;  // s
  Context ctx;
  Layout layout;
  task::JointLimits<7> iiwa_limits;
  task::JointLimits<7> lwr_limits;
  Vector7 q_iiwa = iiwa_start();
  Vector7 q_lwr = lwr_start();
  Vector7 qdot_iiwa = Vector7::Zero();
  Vector7 qdot_lwr = Vector7::Zero();
  task::JointVelocityBounds<7> iiwa_bounds;
  task::JointVelocityBounds<7> lwr_bounds;
  std::unique_ptr<Problem> problem = std::make_unique<Problem>();
  std::unique_ptr<Solver> solver = std::make_unique<Solver>();
  qp::QpStatus status = qp::QpStatus::kOptimal;  // of the last solve

  TwoArmSimulation() {
    const SerialChain<8> lwr = lwr4_facing_iiwa();
    EXPECT_EQ(ctx.set_chain<Iiwa>(robots::kKukaIiwa14), ChainStatus::kOk);
    EXPECT_EQ(ctx.set_chain<Lwr>(lwr), ChainStatus::kOk);
    ctx.set_values<Iiwa>(q_iiwa);
    ctx.set_values<Lwr>(q_lwr);
    layout.place<Iiwa>(0);
    layout.place<Lwr>(7);
    set_limits(robots::kKukaIiwa14, iiwa_limits);
    set_limits(lwr, lwr_limits);
  }

  // One cycle: the skill's rows, then each motion's; false on any failure.
  template <class... Rows>
  [[nodiscard]] bool cycle(Avoidance& avoidance, Rows&... motions) {
    if (task::joint_velocity_bounds(iiwa_limits, q_iiwa, qdot_iiwa, dt, iiwa_bounds) != task::JointLimitStatus::kOk ||
        task::joint_velocity_bounds(lwr_limits, q_lwr, qdot_lwr, dt, lwr_bounds) != task::JointLimitStatus::kOk)
      return false;
    const int rows = Avoidance::kRows + task::kRowsOf<Rows...> + iiwa_bounds.outside_count + lwr_bounds.outside_count;
    if (!problem->resize(14, 0, rows)) return false;
    task::set_joint_bounds<Iiwa>(layout, iiwa_bounds, *problem);
    task::set_joint_bounds<Lwr>(layout, lwr_bounds, *problem);
    Writer writer(*problem, layout);
    if (!task::write_recovery_rows<Iiwa>(writer, iiwa_bounds, 1.0) ||
        !task::write_recovery_rows<Lwr>(writer, lwr_bounds, 1.0))
      return false;
    if (!avoidance.write_task_rows(ctx, writer, {}) || !avoidance.write_progress_rows(ctx, writer, {})) return false;
    if (!(motions.write(ctx, writer, 1.0) && ...)) return false;
    status = solver->solve(*problem, qp::QpSettings{});
    if (status != qp::QpStatus::kOptimal) return false;
    const auto& x = solver->x();
    qdot_iiwa = x.head<7>();
    qdot_lwr = x.segment<7>(7);
    q_iiwa += qdot_iiwa * dt;
    q_lwr += qdot_lwr * dt;
    ctx.set_values<Iiwa>(q_iiwa);
    ctx.set_values<Lwr>(q_lwr);
    ctx.set_time(ctx.time() + dt);
    avoidance.step(ctx, dt);
    return true;
  }
  [[nodiscard]] Eigen::Vector3d iiwa_flange() const { return ctx.kinematics<Iiwa>().flange().origin; }
  [[nodiscard]] Eigen::Vector3d lwr_flange() const { return ctx.kinematics<Lwr>().flange().origin; }
};

// The motions of the issue: each flange at 0.25 m/s toward the other's start, no rotation.
struct Motions {
  FlangeMotion iiwa;
  LwrFlangeMotion lwr;
  Eigen::Vector3d v_iiwa;  // m/s, world
  Eigen::Vector3d v_lwr;
};
Motions toward_each_other(const TwoArmSimulation& sim, double speed, double iiwa_weight, double lwr_weight) {
  const Eigen::Vector3d u = (sim.lwr_flange() - sim.iiwa_flange()).normalized();
  Vector6 ti = Vector6::Zero();
  Vector6 tl = Vector6::Zero();
  ti.head<3>() = speed * u;
  tl.head<3>() = -speed * u;
  Motions m{task::velocity_constraint(expr::flange<Iiwa>(), expr::constant(ti)),
            task::velocity_constraint(expr::flange<Lwr>(), expr::constant(tl)), ti.head<3>(), tl.head<3>()};
  m.iiwa.level = 2;
  m.lwr.level = 2;
  m.iiwa.weight = task::ConstraintWeight(iiwa_weight);
  m.lwr.weight = task::ConstraintWeight(lwr_weight);
  return m;
}

TEST(CollisionAvoidance, ParametersCheck) {
  skill::CollisionAvoidanceParameters p;
  EXPECT_EQ(p.check(), skill::CollisionAvoidanceCheck::kOk);
  p.level = 0;  // hard: refused
  EXPECT_EQ(p.check(), skill::CollisionAvoidanceCheck::kInvalid);
  p = {};
  p.margin = -0.01;
  EXPECT_EQ(p.check(), skill::CollisionAvoidanceCheck::kInvalid);
  p = {};
  p.gain = 0.0;
  EXPECT_EQ(p.check(), skill::CollisionAvoidanceCheck::kInvalid);
  p = {};
  p.max_return_speed = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.check(), skill::CollisionAvoidanceCheck::kInvalid);
}

// Distance of two segments by brute force over a grid of (s, t), m: an independent check of
// the closest-point value.
double brute_segment_distance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& q0,
                              const Eigen::Vector3d& q1) {
  constexpr int kN = 1000;
  double best = kInf;
  for (int i = 0; i <= kN; ++i) {
    const Eigen::Vector3d p = p0 + (static_cast<double>(i) / kN) * (p1 - p0);
    for (int k = 0; k <= kN; ++k) best = std::min(best, (p - (q0 + (static_cast<double>(k) / kN) * (q1 - q0))).norm());
  }
  return best;
}

// The hand-placed configuration: the start, the LWR4's wrist turned a little so the tool
// capsules are not coplanar. Rows: J equals the distance expression's Jacobian in the
// columns of both robots (and central differences of its value), bounds [K (margin - d),
// +inf), level and weight w_t times the factor.
TEST(CollisionAvoidance, RowsAreTheDistanceJacobianAndTheProportionalBound) {
  TwoArmSimulation sim;
  Vector7 q_lwr = lwr_start();
  q_lwr[4] = 0.3;
  q_lwr[6] = -0.4;
  sim.ctx.set_values<Lwr>(q_lwr);
  Avoidance ca = make_avoidance();
  ca.parameters.margin = 0.06;
  ca.parameters.gain = 4.0;
  ca.parameters.level = 2;
  ca.weights.task = 2.0;
  ASSERT_EQ(ca.parameters.check(), skill::CollisionAvoidanceCheck::kOk);
  ASSERT_TRUE(sim.problem->resize(14, 0, Avoidance::kRows));
  Writer writer(*sim.problem, sim.layout);
  ASSERT_TRUE(ca.write_task_rows(sim.ctx, writer, {1.5, 1.0}));
  ASSERT_TRUE(ca.write_progress_rows(sim.ctx, writer, {1.5, 1.0}));
  EXPECT_EQ(writer.rows_written(), 3);  // one row per pair, no progress rows

  // Pair A by hand: the axes' distance minus both radii.
  const auto& ki = sim.ctx.kinematics<Iiwa>();
  const auto& kl = sim.ctx.kinematics<Lwr>();
  const Eigen::Vector3d tip_i = ki.flange().origin + ki.flange().rotation * kTool;
  const Eigen::Vector3d tip_l = kl.flange().origin + kl.flange().rotation * kTool;
  const double d_a = brute_segment_distance(ki.link_frame(6).origin, tip_i, kl.link_frame(5).origin, tip_l) - 0.1;
  EXPECT_NEAR(ca.distance(0), d_a, 1e-6);  // the grid's resolution: 0.1 mm spacing, near the tips
  // Pair C by hand: centre distance minus both radii.
  EXPECT_NEAR(ca.distance(2), (ki.link_frame(3).origin - kl.link_frame(3).origin).norm() - 0.2, 1e-12);
  std::printf("hand-placed distances: A %.4f m, B %.4f m, C %.4f m\n", ca.distance(0), ca.distance(1), ca.distance(2));
  EXPECT_GT(ca.distance(0), 0.06);  // not violated: the bound is K (margin - d) < 0
  EXPECT_DOUBLE_EQ(ca.minimum_distance(), std::min({ca.distance(0), ca.distance(1), ca.distance(2)}));

  // J_d from the expressions themselves, placed in the 14 columns [iiwa | LWR4].
  Eigen::Matrix<double, 3, 14> jd = Eigen::Matrix<double, 3, 14>::Zero();
  std::apply(
      [&](const auto&... pair) {
        int i = 0;
        ((sim.layout.add_jacobian(pair.eval(sim.ctx), jd.middleRows<1>(i)), ++i), ...);
      },
      ca.pairs());
  // ... and against central differences of the distance values (h = 1e-6 rad).
  const auto values = [&](const Vector7& qi, const Vector7& ql) {
    Context c = sim.ctx;
    c.set_values<Iiwa>(qi);
    c.set_values<Lwr>(ql);
    return std::apply([&](const auto&... pair) { return Eigen::Vector3d(pair.eval(c).value...); }, ca.pairs());
  };
  Eigen::Matrix<double, 3, 14> fd;
  constexpr double kH = 1e-6;
  for (int j = 0; j < 14; ++j) {
    Vector7 qi_p = iiwa_start(), qi_m = iiwa_start(), ql_p = q_lwr, ql_m = q_lwr;
    (j < 7 ? qi_p[j] : ql_p[j - 7]) += kH;
    (j < 7 ? qi_m[j] : ql_m[j - 7]) -= kH;
    fd.col(j) = (values(qi_p, ql_p) - values(qi_m, ql_m)) / (2.0 * kH);
  }
  EXPECT_LE((fd - jd).cwiseAbs().maxCoeff(), 1e-7) << "\nfd\n" << fd << "\nJ\n" << jd;
  // Every pair reads both robots: non-zero columns on both sides.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT((jd.block<1, 7>(i, 0).norm()), 1e-3) << i;
    EXPECT_GT((jd.block<1, 7>(i, 7).norm()), 1e-3) << i;
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE((sim.problem->J.row(i) - jd.row(i)).cwiseAbs().maxCoeff(), 0.0) << i;  // the same numbers
    EXPECT_DOUBLE_EQ(sim.problem->lo[i], 4.0 * (0.06 - ca.distance(i))) << i;
    EXPECT_EQ(sim.problem->hi[i], kInf) << i;
    EXPECT_EQ(sim.problem->level[static_cast<std::size_t>(i)], 2) << i;
    EXPECT_DOUBLE_EQ(sim.problem->weight[i], 3.0) << i;  // w_t 2 times the factor 1.5
  }
  EXPECT_EQ(ca.progress(), 0.0);
  EXPECT_EQ(ca.progress_rate(), 0.0);
  EXPECT_EQ(ca.nominal_progress_rate(), 0.0);
}

// A violated pair: the bound is K (margin - d) up to max_return_speed, then that speed.
// Then the skill alone in the simulation, violated by 0.1 m (K (margin - d) = 0.5 m/s): its
// level is the last, whose regularization picks the smallest joint velocities meeting the
// row, so the pair separates at exactly max_return_speed = 0.1 m/s (after the first cycles'
// acceleration ramp), never faster.
TEST(CollisionAvoidance, ViolatedPairReturnsAtMostTheMaxReturnSpeed) {
  TwoArmSimulation sim;
  Avoidance ca = make_avoidance();
  {
    ASSERT_TRUE(sim.problem->resize(14, 0, Avoidance::kRows));
    Writer writer(*sim.problem, sim.layout);
    ASSERT_TRUE(ca.write_task_rows(sim.ctx, writer, {}));
  }
  const double d0 = ca.distance(0);
  ca.parameters.margin = d0 + 0.1;  // m: violated by 0.1 m
  ca.parameters.gain = 5.0;
  ca.parameters.max_return_speed = 0.1;
  {
    Writer writer(*sim.problem, sim.layout);
    ASSERT_TRUE(ca.write_task_rows(sim.ctx, writer, {}));
    EXPECT_DOUBLE_EQ(sim.problem->lo[0], 0.1);  // saturated: 5 /s * 0.1 m = 0.5 m/s asked, 0.1 given
    EXPECT_EQ(sim.problem->hi[0], kInf);
  }
  ca.parameters.margin = d0 + 0.01;  // below saturation: 5 /s * 0.01 m = 0.05 m/s
  {
    Writer writer(*sim.problem, sim.layout);
    ASSERT_TRUE(ca.write_task_rows(sim.ctx, writer, {}));
    EXPECT_NEAR(sim.problem->lo[0], 0.05, 1e-12);
  }

  ca.parameters.margin = d0 + 0.1;
  double worst_rate = -kInf;  // m/s, of pair A, measured from the distances of successive cycles
  double settled_min_rate = kInf;
  double previous = ca.distance(0);
  for (int k = 0; k < 400; ++k) {
    ASSERT_TRUE(sim.cycle(ca)) << k << " " << qp::to_string(sim.status);
    if (k == 0) continue;  // ca.distance is this cycle's pre-solve value: rates from k = 1
    const double rate = (ca.distance(0) - previous) / sim.dt;
    previous = ca.distance(0);
    worst_rate = std::max(worst_rate, rate);
    if (k >= 50) settled_min_rate = std::min(settled_min_rate, rate);
  }
  const double violation_left = ca.parameters.margin - ca.distance(0);
  std::printf("violated pair: return rate up to %.5f m/s, %.5f m/s at least after 50 ms; violation left %.4f m\n",
              worst_rate, settled_min_rate, violation_left);
  EXPECT_GT(violation_left, 0.02);  // still saturated (K * violation > 0.1 m/s) at the end
  EXPECT_LE(worst_rate, 0.1 + 1e-4);
  EXPECT_GE(settled_min_rate, 0.1 - 1e-4);
}

// The scenario: each flange driven at 0.25 m/s toward the other (level 2, constant
// twist, no rotation), w_iiwa = 10, w_LWR4 = 1, the collision rows on level 1 with equal
// weights (margin 5 cm, K = 5 /s, 0.1 m/s return). Run 1.5 s.
//
// Expected, worked out before the run. Level 1 is satisfied first: J_d x >= K (margin - d).
// Level 2 then minimizes w_i |J_i qdot_i - t_i|^2 over both arms subject to it. The binding
// pair is A, whose closest points are the tool tips, 6 cm out along each flange z; so d-dot
// = n' (v_LWR4 - v_iiwa) plus a rotation term of lever |r x n| ~ 0.06 sin(0.39) = 2.3 cm,
// which is negligible (|g|^2 = 1 + 5e-4). With the 7-dof arms' flange twists free, the
// optimality conditions give twist deviations delta_i = lambda g_i / w_i, g_i = +-[n; r_i x n]
// the row's gradient in arm i's flange twist: the linear parts are -+lambda n / w_i, so in
// every cycle the row binds (and no joint bound does) the LWR4's flange velocity deviation
// is exactly w_iiwa / w_LWR4 = 10 times the iiwa's (asserted within 0.5: the last level's
// 1e-6 regularization and the accuracy of the solve), and opposite to it (cos < -0.99).
// While it binds, the pair closes at c = K (d - margin) and the commanded 0.5 m/s is cut to
// c by taking (0.5 - c) / 11 from the iiwa and 10 (0.5 - c) / 11 from the LWR4: at first
// contact the iiwa keeps advancing at about 0.205 m/s and the LWR4 is pushed back at about
// 0.205 m/s against its commanded 0.25 m/s forward (later the iiwa's tool, 1.7 cm lower,
// slides under the LWR4's, n turns, and the speeds along the initial line drift: not
// asserted). The approach: d0 = 0.20 m, the row binds once d - margin < 0.5 / K = 0.1 m,
// i.e. after about 0.05 m at 0.5 m/s plus the start's acceleration ramp (0.1-0.3 s); then
// d -> margin exponentially with time constant 1 / K = 0.2 s and never below it (up to the
// linearization over one 1 ms cycle): min d >= margin - 1 mm. Over the run, the flange
// position deviations from the commanded straight lines: the same ratio from the contact
// on, but the start (both arms accelerating from rest within the joint acceleration limit,
// no conflict yet) adds the same few mm of lag to both, so asserted above 5 only.
TEST(CollisionAvoidance, TwoArmsDrivenTogetherKeepTheMarginAndTheLighterOneYields) {
  TwoArmSimulation sim;
  Avoidance ca = make_avoidance();
  ca.parameters.margin = 0.05;
  ca.parameters.gain = 5.0;
  ca.parameters.max_return_speed = 0.1;
  ca.parameters.level = 1;
  ASSERT_EQ(ca.parameters.check(), skill::CollisionAvoidanceCheck::kOk);
  ca.activate(sim.ctx);
  Motions m = toward_each_other(sim, 0.25, 10.0, 1.0);
  const Eigen::Vector3d pi0 = sim.iiwa_flange();
  const Eigen::Vector3d pl0 = sim.lwr_flange();
  double min_distance = kInf;
  double bind_start = -1.0;  // s: first cycle with d - margin < 0.5 / K (the row binds)
  double ratio_min = kInf, ratio_max = -kInf, cos_max = -kInf, iiwa_deviation_max = 0.0;
  constexpr int kCycles = 1500;
  for (int k = 0; k < kCycles; ++k) {
    const Eigen::Matrix<double, 6, 7> ji = sim.ctx.kinematics<Iiwa>().flange_jacobian();
    const Eigen::Matrix<double, 6, 7> jl = sim.ctx.kinematics<Lwr>().flange_jacobian();
    ASSERT_TRUE(sim.cycle(ca, m.iiwa, m.lwr)) << k << " " << qp::to_string(sim.status);
    min_distance = std::min(min_distance, ca.minimum_distance());
    if (bind_start < 0.0 && ca.distance(0) - 0.05 < 0.5 / 5.0) bind_start = k * sim.dt;
    // This cycle's flange velocity deviations from the commanded ones, m/s, world.
    const Eigen::Vector3d di = (ji * sim.qdot_iiwa).head<3>() - m.v_iiwa;
    const Eigen::Vector3d dl = (jl * sim.qdot_lwr).head<3>() - m.v_lwr;
    if (k * sim.dt >= 0.4) {  // in contact, past the start's and the braking's acceleration ramps
      ratio_min = std::min(ratio_min, dl.norm() / di.norm());
      ratio_max = std::max(ratio_max, dl.norm() / di.norm());
      cos_max = std::max(cos_max, di.dot(dl) / (di.norm() * dl.norm()));
      iiwa_deviation_max = std::max(iiwa_deviation_max, di.norm());
    }
  }
  // The distance after the last cycle too.
  min_distance = std::min(min_distance, std::get<0>(ca.pairs()).eval(sim.ctx).value);
  const double t = kCycles * sim.dt;
  const double iiwa_deviation = (sim.iiwa_flange() - (pi0 + m.v_iiwa * t)).norm();
  const double lwr_deviation = (sim.lwr_flange() - (pl0 + m.v_lwr * t)).norm();
  std::printf(
      "two arms: min distance %.5f m (margin 0.05), the row binds from t = %.3f s; flange position deviation from "
      "the commanded motion after %.1f s: iiwa %.4f m, LWR4 %.4f m (ratio %.2f); in contact (t >= 0.4 s) velocity "
      "deviation ratio LWR4 / iiwa in [%.4f, %.4f], cos between them at most %.5f, iiwa's up to %.4f m/s\n",
      min_distance, bind_start, t, iiwa_deviation, lwr_deviation, lwr_deviation / iiwa_deviation, ratio_min, ratio_max,
      cos_max, iiwa_deviation_max);
  EXPECT_GE(min_distance, 0.05 - 0.001);
  EXPECT_GT(bind_start, 0.1);
  EXPECT_LT(bind_start, 0.3);
  EXPECT_GT(lwr_deviation, 5.0 * iiwa_deviation);
  EXPECT_GT(iiwa_deviation, 0.0);
  EXPECT_NEAR(ratio_min, 10.0, 0.5);  // w_iiwa / w_LWR4
  EXPECT_NEAR(ratio_max, 10.0, 0.5);
  EXPECT_LE(cos_max, -0.99);  // opposite: both along the pair's separation direction
  EXPECT_GT(iiwa_deviation_max, 0.01);
}

// Without the collision skill the same motions would bring the tool capsules into each
// other: the scenario does test the rows (positive control).
TEST(CollisionAvoidance, WithoutTheRowsTheArmsCollide) {
  TwoArmSimulation sim;
  Avoidance ca = make_avoidance();
  ca.weights.task = 0.0;  // free rows: zero Jacobian, unbounded
  Motions m = toward_each_other(sim, 0.25, 10.0, 1.0);
  double min_distance = kInf;
  for (int k = 0; k < 1000; ++k) {
    ASSERT_TRUE(sim.cycle(ca, m.iiwa, m.lwr)) << k << " " << qp::to_string(sim.status);
    min_distance = std::min(min_distance, ca.distance(0));
  }
  std::printf("without collision rows: min distance %.4f m\n", min_distance);
  EXPECT_LT(min_distance, 0.0);
}


// Found with this skill: a violated pair that the acceleration bounds keep from being met,
// on level 1 above both motions on level 2. The first level has no curvature along the
// directions the bounds leave free (its proximal iterations crawled to their cap), and the
// motions' equalities as soft rows beside the small regularization made the second level
// nearly dependent (a false "infeasible"). Every cycle must solve, at a drive's
// acceleration limit of 10 and of 100 rad/s^2, and the pair must never close further.
TEST(CollisionAvoidance, ViolatedPairAboveConflictingMotionsSolvesEveryCycle) {
  for (const double acceleration : {10.0, 100.0}) {
    TwoArmSimulation sim;
    sim.iiwa_limits.acceleration_max.setConstant(acceleration);
    sim.lwr_limits.acceleration_max.setConstant(acceleration);
    Avoidance ca = make_avoidance();
    {
      ASSERT_TRUE(sim.problem->resize(14, 0, Avoidance::kRows));
      Writer writer(*sim.problem, sim.layout);
      ASSERT_TRUE(ca.write_task_rows(sim.ctx, writer, {}));
    }
    const double d0 = ca.distance(0);
    ca.parameters.margin = d0 + 0.1;  // violated by 0.1 m
    Motions m = toward_each_other(sim, 0.25, 10.0, 1.0);
    double smallest = d0;
    for (int k = 0; k < 400; ++k) {
      ASSERT_TRUE(sim.cycle(ca, m.iiwa, m.lwr)) << "a = " << acceleration << ", cycle " << k << ": "
                                                << qp::to_string(sim.status);
      smallest = std::min(smallest, ca.distance(0));
    }
    EXPECT_GE(smallest, d0 - 1e-6) << "a = " << acceleration;  // level 1 holds against level 2
    EXPECT_GT(ca.distance(0), d0 + 0.01) << "a = " << acceleration;  // and it opens up
  }
}
}  // namespace
}  // namespace concerto::test
