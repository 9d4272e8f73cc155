// The controller cycle on one iiwa14 with a three-state machine (a Cartesian motion, then
// hold; any fault leads to a safe hold): the motion through the cycle, input faults and
// solver failures giving their status and a safe ramp (never a NaN, never a jump), the
// latched fault and its reset through the hand-off, the flange speed limit, the tracking
// bound of q_cmd, the cycle report, and no allocation in a cycle.
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

#include <gtest/gtest.h>

#include "concerto/control/controller.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

using Arm = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<5, 1>;
using Space = expr::VariableSpace<Arm, Chi>;
using Context = expr::EvalContext<Space, 8, 8>;
constexpr int kWrenchSlot = 0;

struct Move { static constexpr const char* kName = "move"; };
struct Stay { static constexpr const char* kName = "stay"; };
struct Safe { static constexpr const char* kName = "safe"; };
using Motion = skill::CartesianMotion<Arm, Chi>;
using Region = fsm::Region<Move,
                           fsm::StateList<fsm::State<Move, Motion>, fsm::State<Stay, skill::Hold<Arm>>,
                                          fsm::State<Safe, skill::Hold<Arm>>>,
                           fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                fsm::Transition<Move, fsm::Done, Stay>>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using Controller = control::Controller<Machine, Context, 24, 2, control::Robot<Arm, kWrenchSlot>>;
struct NoDevices {};

using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr std::int64_t kPeriodNs = 1'000'000;

Vector7 home() {
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}

// The robot and its port in one: the measured position is the last command (an ideal
// servo) unless frozen; the wrench is zero with a fresh stamp.
struct Cell {
  std::unique_ptr<Controller> controller = std::make_unique<Controller>();
  NoDevices io;
  Vector7 q = home();
  std::int64_t now_ns = 0;
  bool frozen = false;  // the robot does not move (held by an obstacle)

  explicit Cell(const Eigen::Vector3d& offset = Eigen::Vector3d(0.0, -0.2, 0.1), double speed = 0.1,
                const control::ControllerParameters& parameters = {}) {
    controller = std::make_unique<Controller>(parameters);
    EXPECT_EQ(controller->set_chain<0>(robots::kKukaIiwa14), ChainStatus::kOk);
    auto& r = controller->robot<0>();
    for (int j = 0; j < 7; ++j) {
      const ChainSegment* s = robots::kKukaIiwa14.joint(j);
      r.limits.position_min[j] = s->lower;
      r.limits.position_max[j] = s->upper;
      r.limits.velocity_max[j] = s->velocity;
    }
    r.limits.acceleration_max.setConstant(10.0);
    // The target is relative to the start pose: read it from a context at home.
    Context probe;
    EXPECT_EQ(probe.set_chain<Arm>(robots::kKukaIiwa14), ChainStatus::kOk);
    probe.set_values<Arm>(q);
    Motion& m = controller->machine().region<0>().skill<Move>();
    m.parameters.target = probe.kinematics<Arm>().flange();
    m.parameters.target.origin += offset;
    m.parameters.limits = {speed, 0.5, 0.5, 1.0};
    m.weights = {10.0, 1.0};
  }
  void measure() {
    auto& r = controller->robot<0>();
    for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = q[j];
    r.measured.fields = kJointPosition;
    r.measured.valid = true;
    r.measured.stamp_ns = now_ns;
    r.wrench = Wrench{};
    r.wrench.valid = true;
    r.wrench.stamp_ns = now_ns;
  }
  const Controller::Report& cycle() {
    const auto& report = controller->update(now_ns, io);
    apply();
    return report;
  }
  void apply() {
    const auto& c = controller->robot<0>().command;
    if (!frozen && c.mode == CommandMode::kPosition)
      for (int j = 0; j < 7; ++j) q[j] = c.position[static_cast<std::size_t>(j)];
    now_ns += kPeriodNs;
  }
  const Controller::Report& step() {
    measure();
    return cycle();
  }
  [[nodiscard]] Vector7 command() const {
    Vector7 c;
    for (int j = 0; j < 7; ++j) c[j] = controller->robot<0>().command.position[static_cast<std::size_t>(j)];
    return c;
  }
  [[nodiscard]] const Vector7& qdot() const { return controller->robot<0>().qdot; }
};

TEST(Controller, RunsTheMotionThenHoldsWithItsReport) {
  Cell cell;
  const auto& first = cell.step();
  EXPECT_EQ(first.status, control::CycleStatus::kOk);
  EXPECT_EQ(first.qp_status, qp::QpStatus::kOptimal);
  EXPECT_STREQ(first.state_name[0], "move");
  // Blocks: the recovery rows (none written), the motion state (6 task + 1 progress), the
  // flange speed limit.
  ASSERT_EQ(first.constraint_count, 3);
  EXPECT_STREQ(first.constraints[0].name, "joint recovery");
  EXPECT_EQ(first.constraints[0].rows, 0);
  EXPECT_STREQ(first.constraints[1].name, "move");
  EXPECT_EQ(first.constraints[1].rows, 7);
  EXPECT_STREQ(first.constraints[2].name, "flange speed");
  double worst_task_residual = 0.0;
  int k = 0;
  for (; k < 5000 && cell.controller->machine().region<0>().is_active<Move>(); ++k) {
    const auto& r = cell.step();
    ASSERT_EQ(r.status, control::CycleStatus::kOk) << k;
    ASSERT_TRUE(cell.command().allFinite());
    worst_task_residual = std::max(worst_task_residual, r.constraints[1].residual);
  }
  // 0.224 m at 0.1 m/s, 0.5 m/s^2: 2.24 + 0.2 = 2.44 s of profile.
  EXPECT_NEAR(k * 1e-3, 2.44, 0.01);
  EXPECT_STREQ(cell.controller->report().state_name[0], "stay");
  EXPECT_EQ(cell.controller->report().transitions, 1u);
  EXPECT_STREQ(cell.controller->report().event[0], "done");
  const Frame& flange = cell.controller->context().kinematics<Arm>().flange();
  const Frame& target = cell.controller->machine().region<0>().skill<Move>().parameters.target;
  EXPECT_LT((flange.origin - target.origin).norm(), 1e-3);
  EXPECT_GT(worst_task_residual, 0.0) << "the progress row and the task rows trade off: not all are met exactly";
  EXPECT_EQ(cell.controller->report().fallbacks, 0u);
}

// A fault: the status, the bit, commands finite, each joint's velocity falls by at most
// a_max dt per cycle to zero, q_cmd moves by qdot dt (no jump), the machine goes to safe.
void expect_safe_ramp(Cell& cell, std::uint32_t bit, const std::function<void()>& corrupt) {
  for (int k = 0; k < 800; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  Vector7 qdot = cell.qdot();
  Vector7 command = cell.command();
  ASSERT_GT(qdot.norm(), 0.05) << "the arm moves when the fault comes";
  for (int k = 0; k < 300; ++k) {
    cell.measure();
    corrupt();
    const auto& r = cell.cycle();
    ASSERT_EQ(r.status, control::CycleStatus::kSafeStop) << k;
    ASSERT_NE(r.faults & bit, 0u) << control::fault_name(r.faults);
    const Vector7 now = cell.command();
    ASSERT_TRUE(now.allFinite());
    for (int j = 0; j < 7; ++j) {
      ASSERT_LE(std::abs(cell.qdot()[j]), std::abs(qdot[j]) + 1e-15);
      ASSERT_LE(std::abs(cell.qdot()[j] - qdot[j]), 10.0 * 1e-3 + 1e-12);
      ASSERT_NEAR(now[j] - command[j], cell.qdot()[j] * 1e-3, 1e-12);
    }
    qdot = cell.qdot();
    command = now;
  }
  EXPECT_EQ(cell.qdot().norm(), 0.0) << "standstill within 300 ms";
  EXPECT_STREQ(cell.controller->report().state_name[0], "safe");
}

TEST(Controller, NanJointReadingGivesASafeRamp) {
  Cell cell;
  expect_safe_ramp(cell, control::kJointStateInvalid, [&] {
    cell.controller->robot<0>().measured.position[3] = std::numeric_limits<double>::quiet_NaN();
  });
}

TEST(Controller, StaleJointStateGivesASafeRamp) {
  Cell cell;
  expect_safe_ramp(cell, control::kJointStateInvalid,
                   [&] { cell.controller->robot<0>().measured.stamp_ns = cell.now_ns - 10 * kPeriodNs; });
}

TEST(Controller, WrenchSpikeGivesASafeRamp) {
  Cell cell;
  expect_safe_ramp(cell, control::kWrenchLimit, [&] { cell.controller->robot<0>().wrench.force.x() = 400.0; });
}

TEST(Controller, WrenchTorqueSpikeGivesASafeRamp) {
  Cell cell;
  expect_safe_ramp(cell, control::kWrenchLimit, [&] { cell.controller->robot<0>().wrench.torque.y() = 1e300; });
}

// The joint's limit is moved to 15 mrad below its reading (a reading that jumped there
// would be a measurement fault first): 10 mrad beyond the limit plus the hard margin.
TEST(Controller, JointBeyondItsHardThresholdGivesASafeRamp) {
  Cell cell;
  expect_safe_ramp(cell, control::kBeyondHardLimit, [&] {
    auto& r = cell.controller->robot<0>();
    r.limits.hard_margin = 0.005;
    r.limits.position_max[0] = r.measured.position[0] - 0.015;
  });
}

TEST(Controller, LatchedFaultClearsOnlyThroughTheHandOff) {
  Cell cell;
  for (int k = 0; k < 100; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  cell.measure();
  cell.controller->robot<0>().measured.valid = false;
  EXPECT_EQ(cell.cycle().status, control::CycleStatus::kSafeStop);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(cell.step().status, control::CycleStatus::kSafeStop) << "latched";
  control::ControllerParameters p = cell.controller->parameters();
  p.fault_reset += 1;
  cell.controller->parameter_handoff().publish(p);
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);
  EXPECT_EQ(cell.controller->latched_faults(), 0u);
}

TEST(Controller, IterationCapGivesTheCountedFallback) {
  Cell cell;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  const Vector7 before = cell.qdot();
  cell.controller->qp_settings().max_iterations = 0;  // every level stops at once
  const auto& r = cell.step();
  EXPECT_EQ(r.status, control::CycleStatus::kFallback);
  EXPECT_EQ(r.qp_status, qp::QpStatus::kIterationLimit);
  EXPECT_NE(r.faults & control::kSolveFailed, 0u);
  EXPECT_EQ(r.fallbacks, 1u);
  for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(cell.qdot()[j] - before[j]), 10.0 * 1e-3 + 1e-12);
  EXPECT_LE(cell.qdot().cwiseAbs().maxCoeff(), before.cwiseAbs().maxCoeff());
  EXPECT_STREQ(r.state_name[0], "safe") << "a failed solve is a fault event for the machine";
  // Failures in a row latch after max_fallback_time_ns (20 ms: 20 cycles at 1 kHz).
  for (int k = 1; k < 19; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kFallback) << k;
  EXPECT_EQ(cell.step().status, control::CycleStatus::kSafeStop);
  EXPECT_NE(cell.controller->latched_faults() & control::kFallbackLimit, 0u);
  EXPECT_EQ(cell.controller->report().fallbacks, 20u);
}

// A skill whose hard bounds on its feature variable contradict each other: no solution.
struct ContradictoryBounds : skill::ReactiveSkill {
  static constexpr int kRows = 1;
  using Operands = expr::Operands<>;  // its rows are bounds on chi itself
  template <class Ctx, class W>
  bool write_task_rows(const Ctx&, W& writer, skill::SkillWeights) noexcept {
    writer.template bound_variable<Chi>(0, 1.0, 2.0);
    writer.template bound_variable<Chi>(0, -2.0, -1.0);
    const int row = writer.template claim<1>(1, 1.0);
    return row >= 0;
  }
};
struct Broken { static constexpr const char* kName = "broken"; };
using BrokenRegion = fsm::Region<Broken, fsm::StateList<fsm::State<Broken, ContradictoryBounds>>, fsm::TransitionTable<>>;
using BrokenController =
    control::Controller<fsm::Machine<fsm::Regions<BrokenRegion>>, Context, 16, 1, control::Robot<Arm, kWrenchSlot>>;

TEST(Controller, InfeasibleConstraintSetGivesTheFallbackNeverANan) {
  auto controller = std::make_unique<BrokenController>();
  ASSERT_EQ(controller->set_chain<0>(robots::kKukaIiwa14), ChainStatus::kOk);
  auto& r = controller->robot<0>();
  r.limits.acceleration_max.setConstant(10.0);
  for (int j = 0; j < 7; ++j) {
    r.limits.position_min[j] = -3.0;
    r.limits.position_max[j] = 3.0;
    r.limits.velocity_max[j] = 1.0;
  }
  NoDevices io;
  const Vector7 q = home();
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = q[j];
    r.measured.fields = kJointPosition;
    r.measured.valid = true;
    r.measured.stamp_ns = k * kPeriodNs;
    r.wrench.valid = true;
    r.wrench.stamp_ns = k * kPeriodNs;
    const auto& report = controller->update(k * kPeriodNs, io);
    EXPECT_EQ(report.status, control::CycleStatus::kFallback);
    EXPECT_NE(report.qp_status, qp::QpStatus::kOptimal);
    EXPECT_NE(report.faults & control::kSolveFailed, 0u);
    for (int j = 0; j < 7; ++j) {
      EXPECT_EQ(r.command.position[static_cast<std::size_t>(j)], q[j]) << "at rest, the fallback holds";
    }
  }
}

TEST(Controller, FlangeSpeedStaysWithinTheLimitsTangentBound) {
  // Asked for 0.6 m/s along a 0.5 m line: the speed row (hard) holds the flange to
  // 0.25 m/s; the bound for a tangent plane one cycle old is sqrt(v^2 + (|J_v| a dt)^2)
  // with |J_v| <= 1.3 m (the iiwa's reach) and |delta qdot| <= a dt sqrt(7).
  Cell cell(Eigen::Vector3d(0.0, -0.5, 0.0), 0.6);
  cell.controller->machine().region<0>().skill<Move>().parameters.limits = {0.6, 2.0, 0.5, 2.0};
  const double bound = std::hypot(0.25, 1.3 * 10.0 * 1e-3 * std::sqrt(7.0));
  double fastest = 0.0;
  bool bound_seen_binding = false;
  for (int k = 0; k < 4000 && cell.controller->machine().region<0>().is_active<Move>(); ++k) {
    const auto& r = cell.step();
    ASSERT_EQ(r.status, control::CycleStatus::kOk);
    fastest = std::max(fastest, cell.controller->robot<0>().flange_velocity.norm());
    bound_seen_binding = bound_seen_binding || r.constraints[static_cast<std::size_t>(r.constraint_count - 1)].binding;
  }
  EXPECT_LE(fastest, bound);
  EXPECT_GT(fastest, 0.24) << "the motion does reach the limit";
  EXPECT_TRUE(bound_seen_binding);
}

TEST(Controller, CommandStaysWithinTheTrackingBoundOfAStuckRobot) {
  Cell cell;
  cell.frozen = true;  // the robot does not follow
  for (int k = 0; k < 1500; ++k) {
    const auto& r = cell.step();
    ASSERT_NE(r.status, control::CycleStatus::kNotStarted);
    for (int j = 0; j < 7; ++j) ASSERT_LE(std::abs(cell.command()[j] - cell.q[j]), 0.02 + 1e-15);
  }
}

// A robot that stops accepting commands mid-motion (its FRI session left commanding) and
// does not move: held at rest, its command the last one it took every cycle, reported;
// when it accepts commands again it starts from rest from there: no catch-up step.
TEST(Controller, ARobotNotAcceptingCommandsIsHeldAndRestartsFromRest) {
  Cell cell(Eigen::Vector3d(0.0, -0.3, 0.1), 0.2);
  auto& robot = cell.controller->robot<0>();
  for (int k = 0; k < 600; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  ASSERT_GT(cell.qdot().norm(), 0.05) << "moving when the robot drops out";
  robot.accepts_commands = false;
  cell.frozen = true;
  const Vector7 last_taken = cell.command();  // where the robot holds itself
  for (int k = 0; k < 300; ++k) {
    const auto& r = cell.step();
    ASSERT_EQ(r.status, control::CycleStatus::kOk) << k;
    ASSERT_EQ(r.held, 1u);
    ASSERT_EQ(cell.qdot().norm(), 0.0) << k;
    for (int j = 0; j < 7; ++j) ASSERT_EQ(cell.command()[j], last_taken[j]) << "cycle " << k << " joint " << j;
  }
  robot.accepts_commands = true;
  cell.frozen = false;
  const double a_dt = 10.0 * 1e-3;  // the test arm's a_max times dt
  Vector7 previous_qdot = Vector7::Zero();
  for (int k = 0; k < 400; ++k) {
    const Vector7 before = cell.q;
    const auto& r = cell.step();
    ASSERT_EQ(r.status, control::CycleStatus::kOk) << k;
    ASSERT_EQ(r.held, 0u);
    for (int j = 0; j < 7; ++j) {
      ASSERT_LE(std::abs(cell.qdot()[j] - previous_qdot[j]), a_dt + 1e-12) << "cycle " << k << " joint " << j;
      ASSERT_NEAR(cell.command()[j] - before[j], cell.qdot()[j] * 1e-3, 1e-15) << "no step beyond qdot dt";
    }
    previous_qdot = cell.qdot();
  }
  EXPECT_GT(cell.qdot().norm(), 0.05) << "the motion resumed";
}

TEST(Controller, OverrunsInARowLatchAFault) {
  Cell cell;
  control::ControllerParameters p = cell.controller->parameters();
  p.compute_budget_ns = 1.0;  // every cycle takes longer than 1 ns
  p.max_overrun_time_ns = 3'000'000;  // 3 cycles at 1 kHz
  cell.controller->parameter_handoff().publish(p);
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);  // overrun 1 (counted at the end of the cycle)
  EXPECT_TRUE(cell.controller->report().overrun);
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);  // 2
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);  // 3: latched for the next cycle
  const auto& r = cell.step();
  EXPECT_EQ(r.status, control::CycleStatus::kSafeStop);
  EXPECT_NE(r.faults & control::kOverrunLimit, 0u);
  EXPECT_EQ(r.overruns, 4u);
}

// The joint's velocity limit times the cycle, rad: no command step may exceed it.
double step_limit(const Cell& cell, int j) { return cell.controller->robot<0>().limits.velocity_max[j] * 1e-3; }

// A finite glitch in one joint's reading (0.5 rad, inside the limits): the reading moved
// further than the joint can between the two samples' stamps, so it is a measurement fault,
// latched; the command does not follow it (it moved 0.48 rad in one cycle, status ok).
TEST(Controller, AReadingThatJumpsFurtherThanTheJointCanMoveIsAMeasurementFault) {
  Cell cell;
  for (int k = 0; k < 500; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  const Vector7 before = cell.command();
  cell.measure();
  cell.controller->robot<0>().measured.position[2] += 0.5;
  const auto& r = cell.cycle();
  EXPECT_EQ(r.status, control::CycleStatus::kSafeStop);
  EXPECT_NE(r.faults & control::kMeasurementJump, 0u) << control::fault_name(r.faults);
  EXPECT_NE(cell.controller->latched_faults() & control::kMeasurementJump, 0u);
  for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(cell.command()[j] - before[j]), step_limit(cell, j) + 1e-12) << j;
}

// The bound, exactly: v_max (dt between the stamps + the allowed sample delay) + the reading
// margin. Just inside it is a reading; just beyond it a fault.
TEST(Controller, TheMeasurementJumpBoundIsTheJointsReachBetweenTheSamples) {
  for (const double side : {-1.0, 1.0}) {
    Cell cell;
    cell.frozen = true;  // readings change only by what the test adds
    for (int k = 0; k < 10; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
    const control::ControllerParameters& p = cell.controller->parameters();
    const double reach = step_limit(cell, 4) + cell.controller->robot<0>().limits.velocity_max[4] * 1e-9 *
                                                   static_cast<double>(p.max_sample_delay_ns) +
                         p.reading_margin;
    cell.q[4] += side * (reach - 1e-9);
    ASSERT_EQ(cell.step().status, control::CycleStatus::kOk) << "inside the bound";
    cell.q[4] += side * (reach + 1e-9);
    EXPECT_EQ(cell.step().faults & control::kMeasurementJump, control::kMeasurementJump) << "beyond it";
  }
}

// The command is kept within max_tracking_error of the reading, but that clamp moves it at
// most the joint's velocity limit per cycle: a reading that moved 40 mrad (no fault: within
// what the joint can do across an allowed sample delay) no longer drags the command 40 mrad
// in one cycle.
TEST(Controller, TheTrackingClampNeverStepsTheCommandFasterThanTheJoint) {
  Cell cell;
  cell.frozen = true;  // the robot does not follow: each command runs to the tracking bound
  for (int k = 0; k < 400; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
  Vector7 previous = cell.command();
  int at_bound = 0;
  for (int j = 0; j < 7; ++j) {
    const double offset = previous[j] - cell.q[j];
    if (std::abs(offset) > 0.019) ++at_bound;
    cell.q[j] -= std::copysign(0.04, offset);  // the reading jumps away from the command
  }
  ASSERT_GT(at_bound, 0) << "some joint's command sits at its tracking bound";
  for (int k = 0; k < 100; ++k) {
    const auto& r = cell.step();
    ASSERT_EQ(r.status, control::CycleStatus::kOk) << k;
    for (int j = 0; j < 7; ++j)
      ASSERT_LE(std::abs(cell.command()[j] - previous[j]), step_limit(cell, j) + 1e-12) << "cycle " << k << " joint " << j;
    previous = cell.command();
  }
  for (int j = 0; j < 7; ++j) EXPECT_LE(std::abs(cell.command()[j] - cell.q[j]), 0.02 + 1e-12) << "back within the bound";
}

// A fault, a safe stop to standstill, then the arm drifts 0.3 rad (the robot not holding its
// command) before the operator's reset: the controller restarts from the position the
// robot's own controller commands (where it reports one; else the reading), at rest, so the
// reset is no step for the robot (it was a 0.28 rad step toward the old command's clamp).
TEST(Controller, AResetRestartsFromTheRobotsOwnCommandAtRest) {
  for (const bool reported : {true, false}) {
    SCOPED_TRACE(reported ? "commanded position reported" : "not reported");
    Cell cell;
    auto& robot = cell.controller->robot<0>();
    for (int k = 0; k < 500; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
    cell.measure();
    robot.measured.valid = false;
    ASSERT_EQ(cell.cycle().status, control::CycleStatus::kSafeStop);
    for (int k = 0; k < 300; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kSafeStop);
    ASSERT_EQ(cell.qdot().norm(), 0.0);
    cell.frozen = true;
    for (int k = 0; k < 3000; ++k) {  // 0.1 rad/s on joint 1 for 3 s: no jump
      cell.q[1] += 1e-4;
      ASSERT_EQ(cell.step().status, control::CycleStatus::kSafeStop);
    }
    const Vector7 robot_command = cell.q + Vector7::Constant(0.005);  // its interpolator, 5 mrad off the reading
    control::ControllerParameters p = cell.controller->parameters();
    p.fault_reset += 1;
    cell.controller->parameter_handoff().publish(p);
    cell.frozen = false;
    cell.measure();
    if (reported) {
      for (int j = 0; j < 7; ++j) robot.measured.commanded_position[static_cast<std::size_t>(j)] = robot_command[j];
      robot.measured.fields |= kJointCommandedPosition;
    }
    const Vector7 reference = reported ? robot_command : cell.q;
    ASSERT_EQ(cell.cycle().status, control::CycleStatus::kOk);
    const double a_dt = 10.0 * 1e-3;
    for (int j = 0; j < 7; ++j) {
      EXPECT_LE(std::abs(cell.qdot()[j]), a_dt + 1e-12) << "from rest, joint " << j;
      EXPECT_NEAR(cell.command()[j], reference[j] + cell.qdot()[j] * 1e-3, 1e-12) << "joint " << j;
    }
  }
}

// The robot's own commanded position is where commanding starts, too (DESIGN.md section 4).
TEST(Controller, CommandingStartsFromTheRobotsOwnCommand) {
  Cell cell;
  cell.measure();
  auto& robot = cell.controller->robot<0>();
  const Vector7 robot_command = cell.q + Vector7::Constant(-0.003);
  for (int j = 0; j < 7; ++j) robot.measured.commanded_position[static_cast<std::size_t>(j)] = robot_command[j];
  robot.measured.fields |= kJointCommandedPosition;
  ASSERT_EQ(cell.cycle().status, control::CycleStatus::kOk);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(cell.command()[j], robot_command[j] + cell.qdot()[j] * 1e-3, 1e-12) << j;
}

// Each parameter's range, and the one it names when it is out of it.
TEST(ControllerParameters, EveryParameterIsCheckedAndNamed) {
  using control::ParametersCheck;
  const control::ControllerParameters good;
  ASSERT_EQ(good.check(), ParametersCheck::kOk);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void(control::ControllerParameters&)> set;
    ParametersCheck expected;
  };
  const Case cases[] = {
      {[](auto& p) { p.cycle_time = 1e6; }, ParametersCheck::kCycleTime},
      {[](auto& p) { p.cycle_time = 0.2; }, ParametersCheck::kCycleTime},
      {[](auto& p) { p.cycle_time = 1e-6; }, ParametersCheck::kCycleTime},
      {[&](auto& p) { p.cycle_time = nan; }, ParametersCheck::kCycleTime},
      {[](auto& p) { p.flange_speed_limit = 0.0; }, ParametersCheck::kFlangeSpeedLimit},
      {[&](auto& p) { p.flange_speed_limit = inf; }, ParametersCheck::kFlangeSpeedLimit},
      {[](auto& p) { p.max_tracking_error = -0.01; }, ParametersCheck::kMaxTrackingError},
      {[](auto& p) { p.max_tracking_error = 2.0; }, ParametersCheck::kMaxTrackingError},
      {[](auto& p) { p.max_sample_age_ns = 0; }, ParametersCheck::kMaxSampleAge},
      {[](auto& p) { p.max_sample_age_ns = 20'000'000'000; }, ParametersCheck::kMaxSampleAge},
      // Below one period: the latest sample may be that old at every cycle.
      {[](auto& p) { p.cycle_time = 0.004; }, ParametersCheck::kMaxSampleAge},
      {[](auto& p) { p.max_sample_age_ns = 999'999; }, ParametersCheck::kMaxSampleAge},
      {[](auto& p) { p.max_sample_delay_ns = -1; }, ParametersCheck::kMaxSampleDelay},
      {[](auto& p) { p.max_sample_delay_ns = 20'000'000'000; }, ParametersCheck::kMaxSampleDelay},
      {[](auto& p) { p.reading_margin = -1e-3; }, ParametersCheck::kReadingMargin},
      {[&](auto& p) { p.reading_margin = nan; }, ParametersCheck::kReadingMargin},
      {[](auto& p) { p.max_force = 0.0; }, ParametersCheck::kMaxForce},
      {[&](auto& p) { p.max_force = nan; }, ParametersCheck::kMaxForce},
      {[](auto& p) { p.max_torque = -1.0; }, ParametersCheck::kMaxTorque},
      {[&](auto& p) { p.max_torque = nan; }, ParametersCheck::kMaxTorque},
      {[&](auto& p) { p.compute_budget_ns = inf; }, ParametersCheck::kComputeBudget},
      {[](auto& p) { p.compute_budget_ns = 0.0; }, ParametersCheck::kComputeBudget},
      {[](auto& p) { p.max_overrun_time_ns = 0; }, ParametersCheck::kMaxOverrunTime},
      {[](auto& p) { p.max_fallback_time_ns = -3; }, ParametersCheck::kMaxFallbackTime},
      {[&](auto& p) { p.feature_rate_limit = inf; }, ParametersCheck::kFeatureRateLimit},
      {[](auto& p) { p.feature_rate_limit = 0.0; }, ParametersCheck::kFeatureRateLimit},
  };
  for (const Case& c : cases) {
    control::ControllerParameters p;
    c.set(p);
    EXPECT_EQ(p.check(), c.expected) << control::to_string(p.check());
    EXPECT_STRNE(control::to_string(c.expected), control::to_string(ParametersCheck::kOk));
  }
  // Infinite force and torque limits are allowed: the check switched off on purpose.
  control::ControllerParameters off;
  off.max_force = inf;
  off.max_torque = inf;
  EXPECT_EQ(off.check(), ParametersCheck::kOk);
}

// Parameters that fail their check at construction: nothing is ever commanded, and the
// report says why, until a valid set arrives through the hand-off.
TEST(Controller, InvalidParametersAtConstructionCommandNothing) {
  control::ControllerParameters bad;
  bad.cycle_time = 1e6;
  Cell cell(Eigen::Vector3d(0.0, -0.2, 0.1), 0.1, bad);
  for (int k = 0; k < 3; ++k) {
    const auto& r = cell.step();
    EXPECT_EQ(r.status, control::CycleStatus::kNotStarted);
    EXPECT_NE(r.faults & control::kConfigurationInvalid, 0u);
    EXPECT_EQ(cell.controller->robot<0>().command.mode, CommandMode::kNone);
  }
  cell.controller->parameter_handoff().publish(control::ControllerParameters{});
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);
  EXPECT_EQ(cell.controller->parameters().cycle_time, 0.001);
}

// Joint limits or QP settings that fail their checks when commanding would start: nothing
// is commanded, the report says why.
TEST(Controller, InvalidLimitsOrSolverSettingsCommandNothing) {
  {
    Cell cell;
    cell.controller->robot<0>().limits.velocity_max[3] = 0.0;
    const auto& r = cell.step();
    EXPECT_EQ(r.status, control::CycleStatus::kNotStarted);
    EXPECT_NE(r.faults & control::kConfigurationInvalid, 0u);
    EXPECT_EQ(cell.controller->robot<0>().command.mode, CommandMode::kNone);
  }
  {
    Cell cell;
    cell.controller->qp_settings().primal_tolerance = std::numeric_limits<double>::quiet_NaN();
    const auto& r = cell.step();
    EXPECT_EQ(r.status, control::CycleStatus::kNotStarted);
    EXPECT_NE(r.faults & control::kConfigurationInvalid, 0u);
    EXPECT_EQ(cell.controller->robot<0>().command.mode, CommandMode::kNone);
  }
}

TEST(Controller, AnInvalidParameterSetIsIgnored) {
  Cell cell;
  control::ControllerParameters p = cell.controller->parameters();
  p.flange_speed_limit = std::numeric_limits<double>::quiet_NaN();
  cell.controller->parameter_handoff().publish(p);
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);
  EXPECT_EQ(cell.controller->parameters().flange_speed_limit, 0.25);
}

TEST(Controller, NothingIsCommandedBeforeAValidJointState) {
  Cell cell;
  cell.measure();
  cell.controller->robot<0>().measured.valid = false;
  const auto& r = cell.cycle();
  EXPECT_EQ(r.status, control::CycleStatus::kNotStarted);
  EXPECT_EQ(cell.controller->robot<0>().command.mode, CommandMode::kNone);
  EXPECT_EQ(cell.step().status, control::CycleStatus::kOk);
  EXPECT_EQ(cell.controller->robot<0>().command.mode, CommandMode::kPosition);
}

TEST(Controller, ACycleAllocatesNothing) {
  Cell cell;
  cell.step();
  CountingScope scope;
  for (int k = 0; k < 3000; ++k) cell.step();  // the motion, its end, the hold
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_STREQ(cell.controller->report().state_name[0], "stay");
  // Positive control: the counter does count in this binary.
  CountingScope control_scope;
  auto* p = new int(3);
  escape(p);
  delete p;
  EXPECT_GT(control_scope.allocations(), 0u);
}

// The wrench the skills read: the raw flange wrench with a 2 kg payload's weight removed,
// moved to the TCP, in cell coordinates, from this cycle's frames (compensation written
// out here from the physics: weight m g at the centre of mass, a known force at the TCP).
TEST(Controller, TheSkillsReadTheCompensatedWrenchAtTheTcp) {
  Cell cell;
  auto& r = cell.controller->robot<0>();
  Frame tool;
  tool.origin = Eigen::Vector3d(0.02, 0.0, 0.14);
  ASSERT_EQ(cell.controller->set_tool<0>(tool), ChainStatus::kOk);
  WrenchCompensationSettings compensation;
  compensation.payload = {2.0, Eigen::Vector3d(0.01, -0.02, 0.07)};
  ASSERT_EQ(r.wrench_compensation.configure(compensation), WrenchCompensationConfigStatus::kOk);
  const Eigen::Vector3d push(4.0, -3.0, 6.0);  // N at the TCP, cell coordinates
  CountingScope scope;
  for (int k = 0; k < 200; ++k) {
    cell.measure();
    // The sensor at the flange sees the weight at the centre of mass and the push at the
    // TCP; the kinematics of the measured pose, as the controller computes it.
    Context probe;
    ASSERT_EQ(probe.set_chain<Arm>(robots::kKukaIiwa14), ChainStatus::kOk);
    ASSERT_EQ(probe.set_tool<Arm>(tool), ChainStatus::kOk);
    probe.set_values<Arm>(cell.q);
    const Frame& flange = probe.kinematics<Arm>().flange();
    const Eigen::Vector3d weight(0.0, 0.0, -9.81 * 2.0);
    const Eigen::Vector3d com = flange.apply(compensation.payload.center_of_mass);
    const Eigen::Vector3d moment =
        (probe.kinematics<Arm>().tool().origin - flange.origin).cross(push) + (com - flange.origin).cross(weight);
    r.wrench.force = flange.rotation.transpose() * (push + weight);
    r.wrench.torque = flange.rotation.transpose() * moment;
    (void)cell.cycle();
    const double* in = cell.controller->context().inputs() + kWrenchSlot;
    EXPECT_LT((Eigen::Vector3d(in[0], in[1], in[2]) - push).norm(), 1e-9) << "cycle " << k;
    EXPECT_LT(Eigen::Vector3d(in[3], in[4], in[5]).norm(), 1e-9) << "no moment about the TCP, cycle " << k;
  }
  EXPECT_EQ(scope.allocations(), 0u);
}

// A robot with joint torques and no wrench: the controller's estimate, from its own
// kinematics of the cycle, equals an estimator fed the same samples with a separate
// forward pass, and takes each sample once; no heap.
TEST(Controller, EstimatesTheWrenchFromJointTorquesWithItsKinematics) {
  Cell cell;
  auto& r = cell.controller->robot<0>();
  FlangeWrenchEstimatorSettings settings;
  settings.sample_period_s = 0.001;
  settings.tare_time_s = 0.005;  // 5 samples
  ASSERT_EQ(r.torque_wrench.configure(settings), FlangeWrenchConfigStatus::kOk);
  r.wrench_from_joint_torques = true;
  FlangeWrenchEstimator<7> reference;
  ASSERT_EQ(reference.configure(settings), FlangeWrenchConfigStatus::kOk);
  ChainKinematics<7> model;
  ASSERT_EQ(model.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  int estimated = 0;
  CountingScope scope;
  for (int k = 0; k < 300; ++k) {
    const Wrench held = r.wrench;  // the port leaves the wrench alone (measure() resets it)
    cell.measure();
    r.wrench = held;
    r.measured.fields = kJointPosition | kJointExternalTorque;
    for (int j = 0; j < 7; ++j)
      r.measured.external_torque[static_cast<std::size_t>(j)] = k < 5 ? 0.1 * j : 0.1 * j + 2.0 * std::sin(0.01 * k + j);
    const bool repeat = k % 4 == 3;  // an old sample again: not taken twice
    if (repeat) r.measured.stamp_ns = cell.now_ns - kPeriodNs;
    FlangeWrenchEstimate expected;
    if (!repeat) {
      model.update(cell.q);
      expected = reference.update(r.measured.external_torque, model.flange_jacobian(), model.flange().rotation,
                                  r.measured.stamp_ns);
      ++estimated;
    }
    const Wrench before = r.wrench;
    (void)cell.cycle();
    if (repeat) {
      EXPECT_EQ(r.wrench.force, before.force) << "cycle " << k;
      continue;
    }
    EXPECT_LT((r.wrench.force - expected.wrench.force).norm(), 1e-12) << "cycle " << k;
    EXPECT_LT((r.wrench.torque - expected.wrench.torque).norm(), 1e-12) << "cycle " << k;
    EXPECT_EQ(r.wrench.valid, expected.wrench.valid) << "cycle " << k;
  }
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_GT(estimated, 200);
  EXPECT_GT(r.wrench.force.norm(), 1.0) << "the estimate follows the torques";
}

}  // namespace
}  // namespace concerto::test
