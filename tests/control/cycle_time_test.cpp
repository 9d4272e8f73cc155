// One cycle time: the controller's dt (the period of the clock that drives the cycle)
// reaches the skills and their profiles through the evaluation context, so a trapezoidal
// Cartesian motion and a joint motion take their planned duration at 1, 2 and 4 ms alike,
// and the fault limits that are times (failed solves, overruns in a row) are the same
// time at every period.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include "concerto/control/controller.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/joint_motion.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

namespace concerto::test {
namespace {

using Arm = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<5, 1>;
using Space = expr::VariableSpace<Arm, Chi>;
using Context = expr::EvalContext<Space, 8, 8>;
using Vector7 = Eigen::Matrix<double, 7, 1>;
struct NoDevices {};

struct Move { static constexpr const char* kName = "move"; };
struct Stay { static constexpr const char* kName = "stay"; };
struct Safe { static constexpr const char* kName = "safe"; };

// A machine of one region: the motion, then hold; any fault leads to a safe hold.
template <class Motion>
using MotionRegion = fsm::Region<Move,
                                 fsm::StateList<fsm::State<Move, Motion>, fsm::State<Stay, skill::Hold<Arm>>,
                                                fsm::State<Safe, skill::Hold<Arm>>>,
                                 fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                      fsm::Transition<Move, fsm::Done, Stay>>>;
template <class Motion>
using MotionController =
    control::Controller<fsm::Machine<fsm::Regions<MotionRegion<Motion>>>, Context, 24, 2, control::Robot<Arm>>;
using CartesianController = MotionController<skill::CartesianMotion<Arm, Chi>>;
using JointController = MotionController<skill::JointMotion<Arm, Chi>>;

Vector7 home() {
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}

// The controller's parameters at a period: dt, a sample age limit of three periods (the
// default 3 ms is below a 4 ms period, which check() refuses) and the period as the compute
// budget (at 4 ms the 3 ms overrun limit is one cycle: a cycle slowed past the default
// 0.5 ms, as under the sanitizers, would latch it though it fits its period).
control::ControllerParameters at_period(std::int64_t period_ns) {
  control::ControllerParameters p;
  p.cycle_time = static_cast<double>(period_ns) / 1e9;
  p.max_sample_age_ns = 3 * period_ns;
  p.compute_budget_ns = static_cast<double>(period_ns);
  return p;
}

// The same for a run in simulated time, as AssemblySimulation's: the host's compute time
// moves no robot (a sanitizer's first cycle takes milliseconds), so overruns never latch.
control::ControllerParameters simulated_at_period(std::int64_t period_ns) {
  control::ControllerParameters p = at_period(period_ns);
  p.max_overrun_time_ns = std::numeric_limits<std::int64_t>::max();
  return p;
}

// An ideal servo around a controller clocked at period_ns: the measured position is the
// last command, stamped at the cycle.
template <class C>
struct PeriodicCell {
  std::int64_t period_ns;
  std::unique_ptr<C> controller;
  NoDevices io;
  Vector7 q = home();
  std::int64_t now_ns = 0;

  PeriodicCell(std::int64_t period, const control::ControllerParameters& parameters)
      : period_ns(period), controller(std::make_unique<C>(parameters)) {
    EXPECT_EQ(controller->template set_chain<0>(robots::kKukaIiwa14), ChainStatus::kOk);
    auto& r = controller->template robot_configuration<0>();
    for (int j = 0; j < 7; ++j) {
      const ChainSegment* s = robots::kKukaIiwa14.joint(j);
      r.limits.position_min[j] = s->lower;
      r.limits.position_max[j] = s->upper;
      r.limits.velocity_max[j] = s->velocity;
    }
    r.limits.acceleration_max.setConstant(10.0);
  }
  const typename C::Report& step() {
    auto& r = controller->template robot_inputs<0>();
    for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = q[j];
    r.measured.fields = kJointPosition;
    r.measured.valid = true;
    r.measured.stamp_ns = now_ns;
    const auto& report = controller->update(now_ns, io);
    const auto& c = controller->template robot_output<0>().command;
    if (c.mode == CommandMode::kPosition)
      for (int j = 0; j < 7; ++j) q[j] = c.position[static_cast<std::size_t>(j)];
    now_ns += period_ns;
    return report;
  }
  // s from the first cycle (the motion's activation) to the cycle whose Done entered "stay";
  // negative when it did not within `limit` s.
  double time_to_done(double limit) {
    const double dt = static_cast<double>(period_ns) / 1e9;
    const auto cycles = static_cast<int>(std::ceil(limit / dt));
    for (int k = 0; k < cycles; ++k) {
      const auto& r = step();
      EXPECT_EQ(r.status, control::CycleStatus::kOk) << "cycle " << k;
      EXPECT_EQ(controller->context().cycle_time(), dt) << "the context carries the controller's dt";
      if (std::string_view(r.state_name[0]) == "stay") return static_cast<double>(k + 1) * dt;
    }
    return -1.0;
  }
};

class AtPeriod : public ::testing::TestWithParam<std::int64_t> {};

// A straight flange motion of 0.3 m at 0.1 m/s, 0.5 m/s^2 (about 3.2 s): chi's profile is
// planned one cycle ahead with the cycle's dt, so the motion ends on its planned duration.
TEST_P(AtPeriod, ACartesianMotionTakesItsPlannedDuration) {
  const std::int64_t period_ns = GetParam();
  PeriodicCell<CartesianController> cell(period_ns, simulated_at_period(period_ns));
  Context probe;  // the target relative to the start pose
  ASSERT_EQ(probe.set_chain<Arm>(robots::kKukaIiwa14), ChainStatus::kOk);
  probe.set_values<Arm>(home());
  auto& motion = cell.controller->machine().region<0>().skill<Move>();
  motion.parameters.target = probe.kinematics<Arm>().flange();
  motion.parameters.target.origin += Eigen::Vector3d(0.0, -0.24, 0.18);
  motion.parameters.limits = {0.1, 0.5, 0.5, 1.0};
  motion.weights = {10.0, 1.0};

  const double elapsed = cell.time_to_done(10.0);
  const double planned = motion.profile().duration();
  ASSERT_GT(planned, 3.0);
  ASSERT_GT(elapsed, 0.0) << "the motion never finished";
  EXPECT_NEAR(elapsed, planned, 0.01 * planned) << "period " << period_ns << " ns";
  // It followed the profile the whole way: at the end the flange is at the target.
  const Frame flange = cell.controller->context().kinematics<Arm>().flange();
  EXPECT_LT((flange.origin - motion.parameters.target.origin).norm(), 1e-3);
}

// Every joint from home to home + d, synchronized (the slowest joint, 0.6 rad at 0.25 rad/s
// and 0.5 rad/s^2, sets 2.9 s; slow enough for the flange to stay below its 0.25 m/s limit).
TEST_P(AtPeriod, AJointMotionTakesItsPlannedDuration) {
  const std::int64_t period_ns = GetParam();
  PeriodicCell<JointController> cell(period_ns, simulated_at_period(period_ns));
  auto& motion = cell.controller->machine().region<0>().skill<Move>();
  Vector7 d;
  d << 0.3, -0.2, 0.25, 0.6, -0.4, 0.3, 0.5;
  motion.parameters.goal = home() + d;
  motion.parameters.velocity_max.setConstant(0.25);
  motion.parameters.acceleration_max.setConstant(0.5);
  motion.weights = {10.0, 1.0};

  const double elapsed = cell.time_to_done(10.0);
  const double planned = motion.profile().duration();
  ASSERT_GT(planned, 2.8);
  ASSERT_GT(elapsed, 0.0) << "the motion never finished";
  EXPECT_NEAR(elapsed, planned, 0.01 * planned) << "period " << period_ns << " ns";
  EXPECT_LT((cell.q - motion.parameters.goal).cwiseAbs().maxCoeff(), 1e-3);
}

// Failed solves in a row latch after 20 ms and overruns in a row after 3 ms, whatever the
// period: 20, 10 and 5 failed solves, 3, 2 and 1 overruns at 1, 2 and 4 ms.
TEST_P(AtPeriod, TheFaultLimitsAreTimesNotCycleCounts) {
  const std::int64_t period_ns = GetParam();
  const auto cycles_for = [&](std::int64_t limit_ns) { return static_cast<int>((limit_ns + period_ns - 1) / period_ns); };
  {
    PeriodicCell<JointController> cell(period_ns, simulated_at_period(period_ns));
    cell.controller->machine().region<0>().skill<Move>().parameters.goal = home();
    ASSERT_EQ(cell.step().status, control::CycleStatus::kOk);
    cell.controller->qp_settings().max_iterations = 0;  // every solve stops at once: a fallback
    const int latch = cycles_for(cell.controller->parameters().max_fallback_time_ns);
    for (int k = 1; k < latch; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kFallback) << k;
    const auto& r = cell.step();  // the fallback that completes the time latches at once
    EXPECT_EQ(r.status, control::CycleStatus::kSafeStop);
    EXPECT_NE(cell.controller->latched_faults() & control::kFallbackLimit, 0u);
    EXPECT_EQ(r.fallbacks, static_cast<std::uint64_t>(latch));
  }
  {
    PeriodicCell<JointController> cell(period_ns, at_period(period_ns));
    cell.controller->machine().region<0>().skill<Move>().parameters.goal = home();
    control::ControllerParameters p = cell.controller->parameters();
    p.compute_budget_ns = 1.0;  // every cycle overruns
    cell.controller->parameter_handoff().publish(p);
    const int latch = cycles_for(p.max_overrun_time_ns);
    for (int k = 0; k < latch; ++k) ASSERT_EQ(cell.step().status, control::CycleStatus::kOk) << k;  // latched at its end
    const auto& r = cell.step();
    EXPECT_EQ(r.status, control::CycleStatus::kSafeStop);
    EXPECT_NE(r.faults & control::kOverrunLimit, 0u);
    EXPECT_EQ(r.overruns, static_cast<std::uint64_t>(latch + 1));
  }
}

INSTANTIATE_TEST_SUITE_P(Periods, AtPeriod, ::testing::Values(1'000'000, 2'000'000, 4'000'000),
                         [](const ::testing::TestParamInfo<std::int64_t>& period) { return std::to_string(period.param / 1'000'000) + "ms"; });

// A sample age limit below one period is refused by check(), naming it; at three periods it
// passes, and the defaults are the 1 kHz cell's.
TEST(ControllerParameters, ASampleAgeLimitBelowOnePeriodIsRefused) {
  control::ControllerParameters p = at_period(4'000'000);
  EXPECT_EQ(p.check(), control::ParametersCheck::kOk);
  p.max_sample_age_ns = 3'999'999;
  EXPECT_EQ(p.check(), control::ParametersCheck::kMaxSampleAge);
  EXPECT_NE(std::string_view(control::to_string(p.check())).find("max_sample_age_ns"), std::string_view::npos);
  p.max_sample_age_ns = 4'000'000;
  EXPECT_EQ(p.check(), control::ParametersCheck::kOk);
  const control::ControllerParameters defaults;
  EXPECT_EQ(defaults.cycle_period_ns(), 1'000'000);
  EXPECT_EQ(defaults.max_fallback_time_ns, 20'000'000);
  EXPECT_EQ(defaults.max_overrun_time_ns, 3'000'000);
}

}  // namespace
}  // namespace concerto::test
