// The control-point rule: a controller whose skills act on a point other than the one its
// robot's compensated wrench is taken about does not start, and says why; skills of every
// state count, active or not, and each skill inside a composition; skills that read no
// wrench, or choose no point, are not held to it.
#include <memory>

#include <gtest/gtest.h>

#include "concerto/control/controller.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/guarded_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/weight_scaling.hpp"

namespace concerto::test {
namespace {

using Arm = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<1, 1>;
using Context = expr::EvalContext<expr::VariableSpace<Arm, Chi>, 6, 4>;
constexpr int kWrench = 0;
using Motion = skill::CartesianMotion<Arm, Chi>;
using Push = skill::Admittance<Arm, kWrench>;
using ForceNorm = decltype(expr::norm(expr::input<expr::Vector3, kWrench>()));
using PushableMotion = skill::WeightScaling<Motion, Push, ForceNorm>;
using Guarded = skill::GuardedMotion<Arm, kWrench>;
struct Approach { static constexpr const char* kName = "approach"; };
struct Find { static constexpr const char* kName = "find"; };
struct Rest { static constexpr const char* kName = "rest"; };
using Region = fsm::Region<Approach,
                           fsm::StateList<fsm::State<Approach, PushableMotion>, fsm::State<Find, Guarded>,
                                          fsm::State<Rest, skill::Hold<Arm>>>,
                           fsm::TransitionTable<>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using ArmRobot = control::Robot<Arm, kWrench>;
using Controller = control::Controller<Machine, Context, 32, 2, ArmRobot>;
struct NoDevices {};

// One iiwa14 with valid limits, a valid joint state and a zero wrench; its wrench about `about`.
std::unique_ptr<Controller> make_controller(WrenchReference about) {
  auto c = std::make_unique<Controller>();
  EXPECT_EQ(c->set_chain<0>(robots::kKukaIiwa14), ChainStatus::kOk);
  auto& r = c->robot<0>();
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    r.limits.position_min[j] = s->lower;
    r.limits.position_max[j] = s->upper;
    r.limits.velocity_max[j] = s->velocity;
  }
  r.limits.acceleration_max.setConstant(10.0);
  WrenchCompensationSettings wrench;
  wrench.about = about;
  EXPECT_EQ(r.wrench_compensation.configure(wrench), WrenchCompensationConfigStatus::kOk);
  const double q[7] = {0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1};
  for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = q[j];
  r.measured.fields = kJointPosition;
  r.measured.valid = true;
  r.measured.stamp_ns = 0;
  r.wrench = Wrench{};
  r.wrench.valid = true;
  r.wrench.stamp_ns = 0;
  return c;
}
Region& region(Controller& c) { return c.machine().region<0>(); }

void expect_refused(Controller& c) {
  EXPECT_EQ(c.check_configuration(), control::ConfigurationCheck::kControlPointDiffersFromWrenchReference);
  NoDevices io;
  const auto& report = c.update(0, io);
  EXPECT_EQ(report.status, control::CycleStatus::kNotStarted);
  EXPECT_NE(report.faults & control::kConfigurationInvalid, 0u);
  EXPECT_EQ(c.robot<0>().command.mode, CommandMode::kNone);  // nothing reaches the robot
}
void expect_started(Controller& c) {
  EXPECT_EQ(c.check_configuration(), control::ConfigurationCheck::kOk);
  NoDevices io;
  const auto& report = c.update(0, io);
  EXPECT_EQ(report.status, control::CycleStatus::kOk);
  EXPECT_EQ(report.faults, 0u);
  EXPECT_EQ(c.robot<0>().command.mode, CommandMode::kPosition);
}

TEST(ControlPointRule, TheDefaultsAgree) {  // every skill on the TCP, the wrench about the TCP
  auto c = make_controller(WrenchReference::kTcp);
  expect_started(*c);
}

TEST(ControlPointRule, SkillsOnTheTcpWithAFlangeWrenchAreRefused) {
  auto c = make_controller(WrenchReference::kFlange);
  expect_refused(*c);
  EXPECT_STREQ(control::to_string(c->check_configuration()),
               "a skill's control point (TCP or flange) differs from the point its robot's wrench is taken about "
               "(WrenchCompensationSettings::about)");
}

TEST(ControlPointRule, SkillsOnTheFlangeWithAFlangeWrenchStart) {  // the paper's cell's configuration
  auto c = make_controller(WrenchReference::kFlange);
  region(*c).skill<Approach>().second.parameters.control_point = skill::ControlPoint::kFlange;
  region(*c).skill<Find>().parameters.control_point = skill::ControlPoint::kFlange;
  // The motion reads no wrench: its point is its own business (left on the TCP).
  expect_started(*c);
}

TEST(ControlPointRule, AnInactiveStatesSkillCounts) {  // the guarded motion is not the initial state
  auto c = make_controller(WrenchReference::kFlange);
  region(*c).skill<Approach>().second.parameters.control_point = skill::ControlPoint::kFlange;
  expect_refused(*c);
}

TEST(ControlPointRule, ASkillInsideACompositionCounts) {
  auto c = make_controller(WrenchReference::kFlange);
  region(*c).skill<Find>().parameters.control_point = skill::ControlPoint::kFlange;
  expect_refused(*c);  // the weight scaling's admittance is still on the TCP
}

TEST(ControlPointRule, AFlangeSkillWithATcpWrenchIsRefused) {
  auto c = make_controller(WrenchReference::kTcp);
  region(*c).skill<Find>().parameters.control_point = skill::ControlPoint::kFlange;
  expect_refused(*c);
  // Fixed before the next cycle, it starts (the check runs every cycle until the start).
  region(*c).skill<Find>().parameters.control_point = skill::ControlPoint::kTcp;
  expect_started(*c);
}

// The rule on its own: a skill reading another robot's wrench answers to that robot's
// reference; one reading no robot's, to none.
TEST(ControlPointRule, TheRobotWhoseWrenchIsReadDecides) {
  using Lwr = expr::JointGroup<2, 7>;
  using ArmRobotHere = control::Robot<Arm, 0>;
  using LwrRobot = control::Robot<Lwr, 6>;
  skill::Admittance<Arm, 6> reads_lwr;  // moves the arm with the LWR's wrench (a teleoperation)
  reads_lwr.parameters.control_point = skill::ControlPoint::kFlange;
  const std::array<WrenchReference, 2> arm_tcp_lwr_flange{WrenchReference::kTcp, WrenchReference::kFlange};
  const std::array<WrenchReference, 2> arm_flange_lwr_tcp{WrenchReference::kFlange, WrenchReference::kTcp};
  EXPECT_TRUE((control::control_point_agrees<ArmRobotHere, LwrRobot>(reads_lwr, arm_tcp_lwr_flange)));
  EXPECT_FALSE((control::control_point_agrees<ArmRobotHere, LwrRobot>(reads_lwr, arm_flange_lwr_tcp)));
  Motion reads_nothing;
  reads_nothing.parameters.control_point = skill::ControlPoint::kFlange;
  EXPECT_TRUE((control::control_point_agrees<ArmRobotHere, LwrRobot>(reads_nothing, arm_flange_lwr_tcp)));
  EXPECT_TRUE((control::control_point_agrees<ArmRobotHere, LwrRobot>(skill::Hold<Arm>{}, arm_flange_lwr_tcp)));
}

}  // namespace
}  // namespace concerto::test
