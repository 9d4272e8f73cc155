// One arm's firmware application and its scripted scenario (arm_application.hpp). This one
// file is compiled for the Cortex-M7 image and for the host: CI compares their printouts.
#include "firmware/arm_application.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <new>

#include <Eigen/Core>

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/geometry/sphere_capsule_distance.hpp"
#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/collision_avoidance.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

namespace concerto::board::firmware {
namespace {

// ---- the variable space: one arm, one path variable, one wrench input ---------------------
using Arm = expr::JointGroup<0, 7>;
using Chi = expr::FeatureGroup<1, 1>;
using Space = expr::VariableSpace<Arm, Chi>;
constexpr int kWrenchSlot = 0;  // context inputs [0, 6): the wrench at the TCP, base coordinates
using Context = expr::EvalContext<Space, 6, 4>;
using Vector7 = Eigen::Matrix<double, 7, 1>;

// ---- numbers of the scenario (m, s, N, rad) --------------------------------------------------
constexpr double kToolLength = 0.12;      // tool tip (the TCP) along flange z
constexpr double kToolRadius = 0.05;      // tool capsule, wrist to tool tip
constexpr double kForearmRadius = 0.07;   // forearm capsule, elbow to wrist
constexpr double kObstacleRadius = 0.05;  // the static sphere
constexpr double kMargin = 0.04;          // gap kept between the surfaces
constexpr double kSpeed = 0.1;            // m/s along the path
constexpr double kAcceleration = 0.5;     // m/s^2
constexpr double kPushDeadband = 3.0;     // N: zeta_0 of the weight scaling
constexpr double kPushAlpha = 0.2;        // 1/N: w(15 N) = tanh(2.4) = 0.984
constexpr double kPushForce = 15.0;       // N, along flange x at the tool tip, at the plateau
constexpr int kPushRampStart = 800;       // cycle: ramp up over 100 ms ...
constexpr int kPushPlateauStart = 900;    // ... plateau 400 ms ...
constexpr int kPushPlateauEnd = 1300;     // ... ramp down over 100 ms
constexpr int kPushEnd = 1400;
constexpr std::int64_t kPeriodNs = 1'000'000;

Vector7 home() noexcept {
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}
// The tool (ChainModel::set_tool): the TCP at the tool tip, kToolLength along flange z,
// flange axes. The skills act on it (their default control point) and read the wrench
// about it (the compensation's default reference).
Frame tool_in_flange() noexcept {
  Frame tool;
  tool.origin = Eigen::Vector3d(0.0, 0.0, kToolLength);
  return tool;
}
// The path: the TCP from its pose at home to kMotionOffset away (base coordinates), turning
// by kTurn about base z. The obstacle above the forearm's path: kObstacleLift above the middle
// of the forearm's axis at home, moved by half the path, so that the forearm following the
// path rigidly would pass kObstacleLift - kForearmRadius - kObstacleRadius = 0.02 m < kMargin
// from it. The tool is far from it: the arm keeps its gap by moving its elbow in the null
// space of the TCP's task, without leaving the task space.
const Eigen::Vector3d kMotionOffset(0.0, -0.25, 0.0);
constexpr double kTurn = 0.3;           // rad
constexpr double kObstacleLift = 0.14;  // m, along base z

// ---- states, skills, machine, controller ---------------------------------------------------
struct Move { static constexpr const char* kName = "move"; };
struct Stay { static constexpr const char* kName = "stay"; };
struct Safe { static constexpr const char* kName = "safe"; };

using Motion = skill::CartesianMotion<Arm, Chi>;
using Push = skill::Admittance<Arm, kWrenchSlot>;
using ForceNorm = decltype(expr::norm(expr::input<expr::Vector3, kWrenchSlot>()));
using PushableMotion = skill::WeightScaling<Motion, Push, ForceNorm>;
using Region = fsm::Region<Move,
                           fsm::StateList<fsm::State<Move, PushableMotion>, fsm::State<Stay, skill::Hold<Arm>>,
                                          fsm::State<Safe, skill::Hold<Arm>>>,
                           fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, Safe>,
                                                fsm::Transition<Move, fsm::Done, Stay>>>;

inline auto tool_tip() noexcept { return expr::origin(expr::tool<Arm>()); }
inline auto make_avoidance(const Eigen::Vector3d& centre) noexcept {
  const auto wrist = expr::origin(expr::link_frame<Arm>(5));
  const auto elbow = expr::origin(expr::link_frame<Arm>(3));
  return skill::collision_avoidance(
      geometry::sphere_capsule_distance(centre, kObstacleRadius, wrist, tool_tip(), kToolRadius),
      geometry::sphere_capsule_distance(centre, kObstacleRadius, elbow, wrist, kForearmRadius));
}
using Avoidance = decltype(make_avoidance(Eigen::Vector3d::Zero()));
using Machine = fsm::Machine<fsm::Regions<Region>, fsm::Couplings<>, fsm::Always<Avoidance>>;
// Levels: 1 the collision rows (and joint recovery), 2 the skills'.
constexpr int kSkillLevel = 2;
using Controller = control::Controller<Machine, Context, 32, 2, control::Robot<Arm, kWrenchSlot>>;
static_assert(Controller::kRowsNeeded <= 32);
struct NoDevices {};

// ---- static storage ------------------------------------------------------------------------
// The controller lives in .bss, built in place at configuration: it is too large for a
// firmware stack, and its obstacle is placed relative to the arm's start pose, known only
// once a chain is set.
alignas(Controller) unsigned char controller_storage[sizeof(Controller)];
Controller* controller = nullptr;
NoDevices devices;

struct Scenario {
  int cycle = 0;
  Vector7 q = Vector7::Zero();  // the ideal servo: the measured position is the last command
  Frame target;
  double min_distance = std::numeric_limits<double>::infinity();
  double max_weight = 0.0;
  double chi_at_plateau_start = 0.0;
  double chi_at_plateau_end = 0.0;
  int done_cycle = -1;
  int bad_cycles = 0;       // any status other than kOk
  int nonfinite_cycles = 0;
  bool distance_binding = false;  // the collision rows bound the solution at some cycle
  double samples[kSamples][7] = {};
};
Scenario scenario;

Eigen::Matrix3d rotation_about_z(double angle) noexcept {
  Eigen::Matrix3d r;
  r << std::cos(angle), -std::sin(angle), 0.0, std::sin(angle), std::cos(angle), 0.0, 0.0, 0.0, 1.0;
  return r;
}

// The scripted push: force along flange x at the tool tip, a trapezoid in time (smooth
// enough for the weights not to jump: the tanh weight follows the ramp).
double push_force(int cycle) noexcept {
  if (cycle < kPushRampStart || cycle >= kPushEnd) return 0.0;
  if (cycle < kPushPlateauStart) return kPushForce * (cycle - kPushRampStart) / double(kPushPlateauStart - kPushRampStart);
  if (cycle < kPushPlateauEnd) return kPushForce;
  return kPushForce * (kPushEnd - cycle) / double(kPushEnd - kPushPlateauEnd);
}

Region& region() noexcept { return controller->machine().region<0>(); }

}  // namespace

bool configure_application() noexcept {
  // The start pose and the obstacle from the kinematics at home (a scratch context).
  Context probe;
  if (probe.set_chain<Arm>(robots::kKukaIiwa14) != ChainStatus::kOk ||
      probe.set_tool<Arm>(tool_in_flange()) != ChainStatus::kOk)
    return false;
  probe.set_values<Arm>(home());
  const Frame start = probe.kinematics<Arm>().tool();  // the TCP at home
  const Eigen::Vector3d elbow = expr::origin(expr::link_frame<Arm>(3)).eval(probe).value;
  const Eigen::Vector3d wrist = expr::origin(expr::link_frame<Arm>(5)).eval(probe).value;
  const Eigen::Vector3d centre = 0.5 * (elbow + wrist) + 0.5 * kMotionOffset + kObstacleLift * Eigen::Vector3d::UnitZ();

  controller = new (controller_storage) Controller(control::ControllerParameters{}, Machine(make_avoidance(centre)));
  Controller& c = *controller;
  if (c.set_chain<0>(robots::kKukaIiwa14) != ChainStatus::kOk || c.set_tool<0>(tool_in_flange()) != ChainStatus::kOk)
    return false;
  auto& r = c.robot<0>();
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    r.limits.position_min[j] = s->lower;
    r.limits.position_max[j] = s->upper;
    r.limits.velocity_max[j] = s->velocity;
  }
  r.limits.acceleration_max.setConstant(10.0);  // rad/s^2
  r.name = "iiwa";
  r.speed_limit_name = "iiwa flange speed";
  control::ControllerParameters p = c.parameters();
  // The scenario is stepped by cycle count, not by a clock: an overrun (timing of the host
  // or of QEMU's translation, not of the algorithm) must not change what it computes.
  p.compute_budget_ns = 1e15;
  c.parameter_handoff().publish(p);

  PushableMotion& move = region().skill<Move>();
  move.first.parameters.target = Frame{rotation_about_z(kTurn) * start.rotation, start.origin + kMotionOffset};
  move.first.parameters.limits = {kSpeed, kAcceleration, 0.5, 1.0};
  move.first.parameters.level = kSkillLevel;
  move.first.weights = {10.0, 1.0};
  move.second.parameters.linear_gain = 0.0025;  // (m/s)/N: 15 N gives 3.75 cm/s
  move.second.parameters.angular_gain = 0.05;
  move.second.parameters.level = kSkillLevel;
  move.second.weights = {10.0, 1.0};
  move.activation = expr::norm(expr::input<expr::Vector3, kWrenchSlot>());
  move.alpha = kPushAlpha;
  move.zeta_0 = kPushDeadband;
  for (auto* hold : {&region().skill<Stay>(), &region().skill<Safe>()}) {
    hold->parameters.level = kSkillLevel;
    hold->weights = {10.0, 1.0};
  }
  auto& avoidance = c.machine().always<0>();
  avoidance.parameters.margin = kMargin;
  avoidance.parameters.gain = 5.0;
  avoidance.parameters.max_return_speed = 0.1;
  avoidance.parameters.level = 1;
  if (avoidance.parameters.check() != skill::CollisionAvoidanceCheck::kOk) return false;

  scenario = Scenario{};
  scenario.q = home();
  scenario.target = move.first.parameters.target;
  return true;
}

int report_application() noexcept {
  Scenario& s = scenario;
  for (int k = 0; k < kSamples; ++k) {
    std::printf("q_cmd %d", (k + 1) * kPrintEvery);
    for (int j = 0; j < 7; ++j) std::printf(" %.17g", s.samples[k][j]);
    std::printf("\n");
  }
  const Frame& tcp = controller->context().kinematics<Arm>().tool();
  const double final_error = (tcp.origin - s.target.origin).norm();
  const double chi_plateau = s.chi_at_plateau_end - s.chi_at_plateau_start;
  std::printf("min_distance %.17g\n", s.min_distance);
  std::printf("max_weight %.17g\n", s.max_weight);
  std::printf("chi_during_push %.17g\n", chi_plateau);
  std::printf("final_error %.17g\n", final_error);
  std::printf("done_cycle %d\n", s.done_cycle);
  std::printf("state %s\n", region().active_name());

  // What the scenario must show, stated before it ran.
  int failures = 0;
  auto check = [&](bool ok, const char* what) {
    if (!ok) {
      std::printf("FAILED: %s\n", what);
      ++failures;
    }
  };
  check(s.bad_cycles == 0, "every cycle's status is kOk");
  check(s.nonfinite_cycles == 0, "every command is finite");
  // The rigidly moved forearm would come 0.02 m from the sphere; the collision rows keep the
  // 0.04 m gap within their linearization (2 mm) and do bind on the way.
  check(s.min_distance >= kMargin - 0.002, "the gap to the obstacle stays at the margin");
  check(s.distance_binding, "the collision rows bound the motion");
  check(s.min_distance <= kMargin + 0.005, "the motion was pushed against the margin");
  // The push (15 N, w = 0.98) fades the motion: over the 0.4 s plateau chi advances less
  // than half of the 0.16 it would at 0.1 m/s over the 0.25 m path.
  check(s.max_weight > 0.95, "the weight scaling took over under the push");
  check(chi_plateau < 0.08, "progress stalls under the push");
  // 0.25 m at 0.1 m/s, 0.5 m/s^2: 2.7 s of profile, plus the stall of about 0.5 s.
  check(s.done_cycle > 2700 && s.done_cycle < 3900, "the motion ends after its profile and the stall");
  check(final_error < 1e-3, "the TCP reaches its target");
  std::printf("%s (%d failed)\n", failures == 0 ? "scenario PASSED" : "scenario FAILED", failures);
  return failures;
}

}  // namespace concerto::board::firmware

extern "C" bool concerto_firmware_cycle() noexcept {
  using namespace concerto;
  using namespace concerto::board::firmware;
  Scenario& s = scenario;
  if (controller == nullptr || s.cycle >= kScenarioCycles) return false;
  Controller& c = *controller;
  const std::int64_t now_ns = s.cycle * kPeriodNs;
  auto& r = c.robot<0>();
  for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = s.q[j];
  r.measured.fields = kJointPosition;
  r.measured.valid = true;
  r.measured.stamp_ns = now_ns;
  r.wrench = Wrench{};
  r.wrench.force.x() = push_force(s.cycle);  // flange axes, about the flange origin: the sensor's
  r.wrench.torque.y() = kToolLength * push_force(s.cycle);  // (0, 0, L) x (F, 0, 0): the push at the tip
  r.wrench.valid = true;
  r.wrench.stamp_ns = now_ns;

  const bool moving = region().is_active<Move>();
  const auto& report = c.update(now_ns, devices);

  if (report.status != control::CycleStatus::kOk) ++s.bad_cycles;
  bool finite = true;
  for (int j = 0; j < 7; ++j) {
    const double q = r.command.position[static_cast<std::size_t>(j)];
    finite = finite && std::isfinite(q);
    if (r.command.mode == CommandMode::kPosition) s.q[j] = q;  // the ideal servo
  }
  if (!finite) ++s.nonfinite_cycles;
  const auto& avoidance = c.machine().always<0>();
  s.min_distance = std::min(s.min_distance, avoidance.minimum_distance());
  // The machine names the block of its always-active skills "always" (fsm/machine.hpp).
  for (int b = 0; b < report.constraint_count; ++b) {
    const auto& block = report.constraints[static_cast<std::size_t>(b)];
    if (block.rows > 0 && block.binding && std::strcmp(block.name, "always") == 0) s.distance_binding = true;
  }
  const PushableMotion& move = region().skill<Move>();
  s.max_weight = std::max(s.max_weight, move.w);
  if (s.cycle == kPushPlateauStart) s.chi_at_plateau_start = move.first.progress();
  if (s.cycle == kPushPlateauEnd) s.chi_at_plateau_end = move.first.progress();
  if (moving && s.done_cycle < 0 && region().is_active<Stay>()) s.done_cycle = s.cycle;

  ++s.cycle;
  if (s.cycle % kPrintEvery == 0)
    for (int j = 0; j < 7; ++j) s.samples[s.cycle / kPrintEvery - 1][j] = s.q[j];
  return true;
}
