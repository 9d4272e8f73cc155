// A user-defined skill in a sequence: an LBR iiwa 14 (concerto's shipped robot) approaches a
// surface, presses on it with PressAndHold (press_and_hold.hpp) until the force has been
// held for a second, and retreats.
//
// The program is its own check: it exits 0 only if the force stayed within 1 N of its
// target over the hold, the sequence finished, and no cycle fell back or faulted.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

#include <Eigen/Core>

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/skill_protocol.hpp"
#include "press_and_hold.hpp"

namespace {

using namespace concerto;

using Iiwa = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<1, 1>;  // the path variable of the approach and the retreat
using Context = expr::EvalContext<expr::VariableSpace<Iiwa, Chi>, 6, 4>;
constexpr int kWrench = 0;  // context inputs [0, 6): the iiwa's wrench at the TCP
using Press = press_and_hold::PressAndHold<Iiwa, kWrench>;
// The whole protocol, checked member by member (a missing one is a static_assert naming it).
static_assert(skill::SkillProtocol<Press>::value);

struct Approach { static constexpr const char* kName = "approach"; };
struct Pressing { static constexpr const char* kName = "press and hold"; };
struct Retreat { static constexpr const char* kName = "retreat"; };
struct Finished { static constexpr const char* kName = "finished"; };
struct SafeStop { static constexpr const char* kName = "safe stop"; };

constexpr double kRetreatHeight = 0.05;  // m straight up from wherever the press ended
// The retreat starts from the pose the press ended in: the TCP's, the point the motion moves.
struct RetreatFromHere {
  template <class Skill, class Ctx, class Io>
  static void on_entry(Skill& motion, Ctx& ctx, Io&) noexcept {
    motion.parameters.target = ctx.template kinematics<Iiwa>().tool();
    motion.parameters.target.origin.z() += kRetreatHeight;
  }
};
using Motion = skill::CartesianMotion<Iiwa, Chi>;
using NeverHeld = fsm::After<4000>;  // ms: a press that does not hold its force by then stops
using Region = fsm::Region<
    Approach,
    fsm::StateList<fsm::State<Approach, Motion>, fsm::State<Pressing, Press>, fsm::State<Retreat, Motion, RetreatFromHere>,
                   fsm::State<Finished, skill::Hold<Iiwa>>, fsm::State<SafeStop, skill::Hold<Iiwa>>>,
    fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, SafeStop>, fsm::Transition<Approach, fsm::Done, Pressing>,
                         fsm::Transition<Pressing, fsm::Done, Retreat>, fsm::Transition<Pressing, NeverHeld, SafeStop>,
                         fsm::Transition<Retreat, fsm::Done, Finished>>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using IiwaRobot = control::Robot<Iiwa, kWrench>;
using Controller = control::Controller<Machine, Context, 32, 2, IiwaRobot>;
static_assert(Controller::kRowsNeeded <= 32);
struct NoDevices {};

using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 kHz

// ---- the cell (m, rad, N; cell frame = the iiwa's base frame, z up) ----------------------------
// Start: the flange at about (0.45, 0, 0.5), pointing down.
Vector7 start_configuration() {
  Vector7 q;
  q << 0.0, 0.1865, 0.0, -1.7598, 0.0, 1.1952, 0.0;
  return q;
}
Frame tool_in_flange() {  // a pressing pin, 0.12 m along flange z
  Frame tool;
  tool.origin = Eigen::Vector3d(0.0, 0.0, 0.12);
  return tool;
}
constexpr double kSurfaceHeight = 0.33;       // m: the TCP starts 5 cm above it
constexpr double kSurfaceStiffness = 20'000.0;  // N/m
constexpr double kNoiseSigma = 0.05;          // N per force axis, the sensor's (seeded)
constexpr double kTargetForce = 12.0;         // N
constexpr double kHoldTime = 1.0;             // s

// not RT: the robot, its limits and tool, each state's parameters.
void configure(Controller& controller) {
  (void)controller.set_chain<0>(robots::kKukaIiwa14);
  (void)controller.set_tool<0>(tool_in_flange());
  auto& robot = controller.robot<0>();
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    robot.limits.position_min[j] = s->lower;
    robot.limits.position_max[j] = s->upper;
    robot.limits.velocity_max[j] = s->velocity;
  }
  robot.limits.acceleration_max.setConstant(10.0);  // rad/s^2
  // The sensor at the flange, no payload past it; the wrench about the TCP (the default).
  (void)robot.wrench_compensation.configure(WrenchCompensationSettings{});

  Context probe;  // the start pose, from the model: the skills move the TCP (their default)
  (void)probe.set_chain<Iiwa>(robots::kKukaIiwa14);
  (void)probe.set_tool<Iiwa>(tool_in_flange());
  probe.set_values<Iiwa>(start_configuration());
  auto& region = controller.machine().region<0>();
  Motion& approach = region.skill<Approach>();
  approach.parameters.target = probe.kinematics<Iiwa>().tool();
  approach.parameters.target.origin.z() -= 0.04;  // the TCP 1 cm above the surface
  approach.weights = {10.0, 1.0};
  region.skill<Retreat>().weights = {10.0, 1.0};
  Press& press = region.skill<Pressing>();
  press.parameters.axis = -Eigen::Vector3d::UnitZ();
  press.parameters.force = kTargetForce;
  press.parameters.force_gain = 0.004;  // (m/s)/N: 4.8 cm/s to the surface, then 80 1/s on the force
  press.parameters.tolerance = 0.5;
  press.parameters.hold_time = kHoldTime;
}

// The iiwa behind an ideal position servo, its flange sensor with seeded Gaussian noise on
// the force, and the surface: a spring under the TCP.
struct Simulation {
  Vector7 q = start_configuration();
  Context model;
  std::mt19937 random{16};
  std::normal_distribution<double> noise{0.0, kNoiseSigma};
  double contact_force = 0.0;  // N along +z, at the TCP

  Simulation() {
    (void)model.set_chain<Iiwa>(robots::kKukaIiwa14);
    (void)model.set_tool<Iiwa>(tool_in_flange());
  }
  void sense(control::RobotChannel<IiwaRobot>& robot, std::int64_t now_ns) {
    model.set_values<Iiwa>(q);
    const Frame& flange = model.kinematics<Iiwa>().flange();
    const Frame& tcp = model.kinematics<Iiwa>().tool();
    contact_force = kSurfaceStiffness * std::max(0.0, kSurfaceHeight - tcp.origin.z());
    const Eigen::Vector3d push(0.0, 0.0, contact_force);
    Eigen::Vector3d measured = push;
    for (int i = 0; i < 3; ++i) measured[i] += noise(random);  // one draw per axis, in order
    for (int j = 0; j < 7; ++j) robot.measured.position[static_cast<std::size_t>(j)] = q[j];
    robot.measured.fields = kJointPosition;
    robot.measured.valid = true;
    robot.measured.stamp_ns = now_ns;
    robot.wrench.force = flange.rotation.transpose() * measured;  // flange axes, about the flange origin
    robot.wrench.torque = flange.rotation.transpose() * (tcp.origin - flange.origin).cross(push);
    robot.wrench.valid = true;
    robot.wrench.stamp_ns = now_ns;
  }
  void actuate(const control::RobotChannel<IiwaRobot>& robot) {
    if (robot.command.mode == CommandMode::kPosition)
      for (int j = 0; j < 7; ++j) q[j] = robot.command.position[static_cast<std::size_t>(j)];
  }
};

int fail(const char* what) {
  std::fprintf(stderr, "press_and_hold: FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main() {
  auto controller = std::make_unique<Controller>();
  configure(*controller);
  Simulation sim;
  NoDevices io;
  auto& robot = controller->robot<0>();
  const Press& press = controller->machine().region<0>().skill<Pressing>();
  double held_min = INFINITY, held_max = -INFINITY;  // N, the surface's force while the press counted it held
  double held_for = 0.0;                              // s, the press's time held when it ended
  bool finished = false;
  std::int64_t now_ns = 0;
  for (int k = 0; k < 5000 && !finished; ++k, now_ns += kPeriodNs) {
    sim.sense(robot, now_ns);
    const auto& report = controller->update(now_ns, io);
    sim.actuate(robot);
    if (report.status != control::CycleStatus::kOk || report.faults != 0) return fail("a cycle faulted");
    if (report.fallbacks != 0) return fail("a cycle fell back");
    const char* state = report.state_name[0];
    if (std::strcmp(state, SafeStop::kName) == 0) return fail("the safe stop was entered");
    if (std::strcmp(state, Pressing::kName) == 0) {
      if (press.time_held() > 0.0) {
        held_min = std::min(held_min, sim.contact_force);
        held_max = std::max(held_max, sim.contact_force);
      }
      held_for = press.time_held();
    }
    finished = std::strcmp(state, Finished::kName) == 0;
  }
  std::printf("press_and_hold: held %.3f s, surface force in [%.3f, %.3f] N (target %.1f N); final state '%s', "
              "%llu cycles, %llu fallbacks\n",
              held_for, held_min, held_max, kTargetForce, controller->report().state_name[0],
              static_cast<unsigned long long>(controller->report().cycles),
              static_cast<unsigned long long>(controller->report().fallbacks));
  if (!finished) return fail("the sequence did not finish");
  if (!(held_for >= kHoldTime - 2e-3)) return fail("the press did not hold for its time");
  if (!(held_max - kTargetForce < 1.0 && kTargetForce - held_min < 1.0))
    return fail("the force left 1 N around its target during the hold");
  if (!(sim.contact_force == 0.0)) return fail("the retreat did not leave the surface");
  std::printf("press_and_hold: ok\n");
  return 0;
}
