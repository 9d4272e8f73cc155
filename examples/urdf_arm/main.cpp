// A single six-axis arm loaded from its URDF at start, with a tool and a payload, finding a
// surface and pressing on it: weight-scaled approach, guarded motion, force insertion, hold.
//
// The program is its own check: it exits 0 only if the contact was found at the surface,
// the pressing force settled where the insertion's row balance predicts (within 1 N), and
// no cycle fell back, faulted or ended in the safe stop. Run it from anywhere: the URDF and
// the limits are read from the folder given as its argument (default: this source folder).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <string>

#include <Eigen/Core>

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/io/urdf_import.hpp"
#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/force_insertion.hpp"
#include "concerto/skill/guarded_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/weight_scaling.hpp"

#ifndef URDF_ARM_DATA_DIR
#define URDF_ARM_DATA_DIR "."
#endif

namespace {

using namespace concerto;

// ---- the variable space: the arm's six joints and the approach's path variable ----------
using Arm = expr::JointGroup<0, 6>;
using Chi = expr::FeatureGroup<1, 1>;
using Space = expr::VariableSpace<Arm, Chi>;
constexpr int kWrench = 0;  // context inputs [0, 6): the arm's wrench at the TCP, base coordinates
using Context = expr::EvalContext<Space, 6, 4>;

// ---- the sequence ------------------------------------------------------------------------------
struct Approach { static constexpr const char* kName = "approach"; };
struct Guarded { static constexpr const char* kName = "guarded motion"; };
struct Press { static constexpr const char* kName = "press"; };
struct Rest { static constexpr const char* kName = "rest"; };
struct SafeStop { static constexpr const char* kName = "safe stop"; };

// The approach: a Cartesian motion that a push (the measured force's norm, N) fades into
// admittance, as the paper's iiwa pre-pick does. With the payload's weight compensated the
// force is zero in free space, so the motion runs unscaled.
using Push = skill::Admittance<Arm, kWrench>;
using ForceNorm = decltype(expr::norm(expr::input<expr::Vector3, kWrench>()));
using WeightScaledApproach = skill::WeightScaling<skill::CartesianMotion<Arm, Chi>, Push, ForceNorm>;
using NoContact = fsm::After<3000>;  // the guarded motion finds the surface within 3 s, or stops
using PressTime = fsm::After<1500>;  // ms of pressing before the hold

using Region = fsm::Region<
    Approach,
    fsm::StateList<fsm::State<Approach, WeightScaledApproach>, fsm::State<Guarded, skill::GuardedMotion<Arm, kWrench>>,
                   fsm::State<Press, skill::ForceInsertion<Arm, kWrench>>, fsm::State<Rest, skill::Hold<Arm>>,
                   fsm::State<SafeStop, skill::Hold<Arm>>>,
    fsm::TransitionTable<fsm::Transition<fsm::AnyState, fsm::Fault, SafeStop>,
                         fsm::Transition<Approach, fsm::Done, Guarded>, fsm::Transition<Guarded, fsm::Contact, Press>,
                         fsm::Transition<Guarded, NoContact, SafeStop>, fsm::Transition<Press, fsm::Done, Rest>,
                         fsm::Transition<Press, PressTime, Rest>>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using ArmRobot = control::Robot<Arm, kWrench>;  // the wrench the skills read goes to slot kWrench
using Controller = control::Controller<Machine, Context, 32, 2, ArmRobot>;
using Channel = control::RobotChannel<ArmRobot>;
static_assert(Controller::kRowsNeeded <= 32);
struct NoDevices {};

using Vector6 = Eigen::Matrix<double, 6, 1>;
constexpr std::int64_t kPeriodNs = 1'000'000;  // 1 kHz

// ---- the cell (m, rad, N; cell frame = the arm's base frame, z up) ---------------------------
// The tool pointing straight down, the flange at about (0.54, 0, 0.53): the shoulder 0.5 rad
// and the elbow 1.2 rad forward, the wrist pitched back to vertical.
Vector6 tool_down_configuration() {
  Vector6 q;
  q << 0.0, 0.5, 1.2, 0.0, std::numbers::pi - 1.7, 0.0;
  return q;
}
// Start: the same with the wrist 0.3 rad short of vertical; the approach turns the tool
// down, so the payload's weight turns in the sensor's axes (a tare alone cannot remove it).
constexpr double kStartTilt = 0.3;  // rad
Vector6 start_configuration() {
  Vector6 q = tool_down_configuration();
  q[4] -= kStartTilt;
  return q;
}
// The tool: a probe 0.1 m along flange z (the TCP at its tip), flange axes.
Frame tool_in_flange() {
  Frame tool;
  tool.origin = Eigen::Vector3d(0.0, 0.0, 0.1);
  return tool;
}
// The payload past the wrench sensor: the probe and its holder.
constexpr double kPayloadMass = 1.5;                                       // kg
const Eigen::Vector3d kPayloadCenterOfMass(0.0, 0.01, 0.05);             // m, flange coordinates
constexpr double kSurfaceHeight = 0.25;                                    // m, z of the surface
constexpr double kSurfaceStiffness = 20'000.0;                             // N/m
const Eigen::Vector3d kGravity(0.0, 0.0, -9.81);                           // m/s^2
// A strain-gauge offset the sensor reads on top of everything (sensor axes): the tare at
// start records it.
const Eigen::Vector3d kSensorBiasForce(1.2, -0.8, 0.5);   // N
const Eigen::Vector3d kSensorBiasTorque(0.03, 0.02, -0.01);  // N m
constexpr double kApproachDrop = 0.15;  // m the approach lowers the TCP: 2.6 cm above the surface

// The pressing (ForceInsertion along -z): it presses into a surface that does not give, so
// the force row n'v = k_f (F_d - F) and the progress row n'v = v_nom (weights w_f = w_t
// force_weight and w_p) balance at v = 0: F = F_d + w_p v_nom / (w_f k_f).
constexpr double kDesiredForce = 15.0;  // N
constexpr double kForceGain = 0.004;    // (m/s)/N
constexpr double kNominalSpeed = 0.01;  // m/s
constexpr skill::SkillWeights kPressWeights{1.0, 1.0};
constexpr double kForceWeight = 1.0;
constexpr double kPredictedForce =
    kDesiredForce + kPressWeights.progress * kNominalSpeed / (kPressWeights.task * kForceWeight * kForceGain);  // 17.5 N

// not RT: the arm from its URDF, the accelerations from its joint_limits.yaml.
io::UrdfChainResult load_arm(const std::string& data_dir) {
  io::UrdfChainRequest request;
  request.base_link = "base_link";
  request.tip_link = "flange";
  request.joint_limits_file = data_dir + "/joint_limits.yaml";
  request.max_joints = Arm::size;
  return io::read_urdf_chain(data_dir + "/six_axis_arm.urdf", request);
}

// not RT: configures the controller for the imported arm.
bool configure(Controller& controller, const io::UrdfChainResult& arm) {
  if (controller.set_chain<0>(*arm.chain) != ChainStatus::kOk ||
      controller.set_tool<0>(tool_in_flange()) != ChainStatus::kOk) {
    std::fprintf(stderr, "urdf_arm: the chain or the tool was refused\n");
    return false;
  }
  auto& robot = controller.robot<0>();
  for (int j = 0; j < Arm::size; ++j) {  // the URDF's limits, the yaml's accelerations
    const ChainSegment* s = arm.chain->joint(j);
    robot.limits.position_min[j] = s->lower;
    robot.limits.position_max[j] = s->upper;
    robot.limits.velocity_max[j] = s->velocity;
    robot.limits.acceleration_max[j] = arm.acceleration_max[static_cast<std::size_t>(j)];
  }
  WrenchCompensationSettings wrench;  // sensor at the flange; wrench about the TCP
  wrench.payload = {kPayloadMass, kPayloadCenterOfMass};
  if (robot.wrench_compensation.configure(wrench) != WrenchCompensationConfigStatus::kOk) return false;
  robot.wrench_compensation.request_tare();  // the first cycle's sample: the arm is still and free

  // Each state's parameters. The skills act on the TCP (their default control point, as the
  // wrench is about it), so targets are TCP poses, here from the model: the approach ends
  // kApproachDrop below the tool-down pose.
  Context probe;
  (void)probe.set_chain<Arm>(*arm.chain);
  (void)probe.set_tool<Arm>(tool_in_flange());
  probe.set_values<Arm>(tool_down_configuration());
  auto& region = controller.machine().region<0>();
  WeightScaledApproach& approach = region.skill<Approach>();
  approach.first.parameters.target = probe.kinematics<Arm>().tool();
  approach.first.parameters.target.origin.z() -= kApproachDrop;
  approach.first.parameters.limits = {0.1, 0.5, 0.5, 1.0};  // m/s, m/s^2, rad/s, rad/s^2
  approach.first.weights = {10.0, 1.0};
  approach.second.weights = {10.0, 1.0};
  approach.activation = expr::norm(expr::input<expr::Vector3, kWrench>());
  approach.alpha = 0.2;   // 1/N
  approach.zeta_0 = 3.0;  // N of deadband
  auto& guarded = region.skill<Guarded>();
  guarded.parameters.direction = -Eigen::Vector3d::UnitZ();
  guarded.parameters.speed = 0.02;             // m/s
  guarded.parameters.force_threshold = 5.0;    // N against the motion
  guarded.parameters.expected_distance = 0.03;  // m
  guarded.parameters.max_distance = 0.06;
  guarded.weights = {10.0, 1.0};
  auto& press = region.skill<Press>();
  press.parameters.axis = -Eigen::Vector3d::UnitZ();
  press.parameters.depth = 0.02;  // m: deeper than the surface lets it (it holds a force)
  press.parameters.desired_force = kDesiredForce;
  press.parameters.force_gain = kForceGain;
  press.parameters.nominal_speed = kNominalSpeed;
  press.parameters.force_weight = kForceWeight;
  press.weights = kPressWeights;
  return true;
}

// The arm behind an ideal position servo (the measured position is the last command), its
// flange wrench sensor (noise-free, with a bias) and the surface: a spring under the TCP.
struct Simulation {
  Vector6 q = start_configuration();
  Context model;  // the simulation's own kinematics of the arm (the same URDF chain)
  double contact_force = 0.0;  // N, the surface's push on the TCP along +z
  double tcp_height = 0.0;     // m

  void sense(Channel& robot, std::int64_t now_ns) {
    model.set_values<Arm>(q);
    const Frame& flange = model.kinematics<Arm>().flange();
    const Frame& tcp = model.kinematics<Arm>().tool();
    tcp_height = tcp.origin.z();
    contact_force = kSurfaceStiffness * std::max(0.0, kSurfaceHeight - tcp_height);
    const Eigen::Vector3d push(0.0, 0.0, contact_force);  // at the TCP (a frictionless surface)
    const Eigen::Vector3d weight = kPayloadMass * kGravity;  // at the centre of mass
    const Eigen::Vector3d com = flange.apply(kPayloadCenterOfMass);
    const Eigen::Vector3d moment = (tcp.origin - flange.origin).cross(push) + (com - flange.origin).cross(weight);
    for (int j = 0; j < Arm::size; ++j) robot.measured.position[static_cast<std::size_t>(j)] = q[j];
    robot.measured.fields = kJointPosition;
    robot.measured.valid = true;
    robot.measured.stamp_ns = now_ns;
    robot.wrench.force = flange.rotation.transpose() * (push + weight) + kSensorBiasForce;  // flange axes
    robot.wrench.torque = flange.rotation.transpose() * moment + kSensorBiasTorque;
    robot.wrench.valid = true;
    robot.wrench.stamp_ns = now_ns;
  }
  void actuate(const Channel& robot) {
    if (robot.command.mode == CommandMode::kPosition)
      for (int j = 0; j < Arm::size; ++j) q[j] = robot.command.position[static_cast<std::size_t>(j)];
  }
};

int fail(const char* what) {
  std::fprintf(stderr, "urdf_arm: FAILED: %s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data_dir = argc > 1 ? argv[1] : URDF_ARM_DATA_DIR;
  const io::UrdfChainResult arm = load_arm(data_dir);
  if (!arm.ok()) {
    std::fprintf(stderr, "urdf_arm: %s (%s)\n", arm.error.c_str(), io::to_string(arm.status));
    return 1;
  }
  auto controller = std::make_unique<Controller>();  // large: on the heap, once
  if (!configure(*controller, arm)) return fail("configuration");
  Simulation sim;
  (void)sim.model.set_chain<Arm>(*arm.chain);
  (void)sim.model.set_tool<Arm>(tool_in_flange());

  NoDevices io;
  auto& robot = controller->robot<0>();
  const auto& region = controller->machine().region<0>();
  double max_push_weight = 0.0;      // the approach's scaling weight w, largest
  double contact_height = NAN;       // m, the TCP when the contact event fired
  double press_time = 0.0;           // s in the press
  double held_min = INFINITY, held_max = -INFINITY;  // N, read by the skills over the settled press and the hold
  double spring_error = 0.0;         // N, |read - the surface's|, largest
  int settled = 0;
  int rest_cycles = 0;
  std::int64_t now_ns = 0;
  // 5.5 s: the approach 1.7 s (0.15 m at 0.1 m/s), the guarded motion 1.3 s, the press
  // 1.5 s, the rest of it the hold.
  for (int k = 0; k < 5500; ++k, now_ns += kPeriodNs) {
    sim.sense(robot, now_ns);
    const auto& report = controller->update(now_ns, io);
    sim.actuate(robot);
    if (report.status != control::CycleStatus::kOk || report.faults != 0) return fail("a cycle faulted");
    if (report.fallbacks != 0) return fail("a cycle fell back");
    const char* state = report.state_name[0];
    if (std::strcmp(state, SafeStop::kName) == 0) return fail("the safe stop was entered");
    if (std::strcmp(state, Approach::kName) == 0)
      max_push_weight = std::max(max_push_weight, region.skill<Approach>().w);
    if (std::strcmp(report.event[0], fsm::Contact::kName) == 0) contact_height = sim.tcp_height;
    const double read = controller->context().inputs()[kWrench + 2];  // F_z at the TCP, N
    if (std::strcmp(state, Press::kName) == 0) press_time += 1e-3;
    // Settled: the force converges at (w_f + w_p) / (k w_f k_f) = 25 ms; from 0.5 s into the
    // press through the hold.
    if ((std::strcmp(state, Press::kName) == 0 && press_time > 0.5) || std::strcmp(state, Rest::kName) == 0) {
      held_min = std::min(held_min, read);
      held_max = std::max(held_max, read);
      spring_error = std::max(spring_error, std::abs(read - sim.contact_force));
      ++settled;
    }
    if (std::strcmp(state, Rest::kName) == 0) ++rest_cycles;
  }
  std::printf("urdf_arm: approach push weight at most %.3g; contact at TCP height %.4f m (surface %.3f m)\n",
              max_push_weight, contact_height, kSurfaceHeight);
  std::printf("urdf_arm: force held in [%.3f, %.3f] N over %d cycles, predicted %.3f N; read vs surface %.3g N\n",
              held_min, held_max, settled, kPredictedForce, spring_error);
  std::printf("urdf_arm: final state '%s', %llu cycles, %llu fallbacks\n", controller->report().state_name[0],
              static_cast<unsigned long long>(controller->report().cycles),
              static_cast<unsigned long long>(controller->report().fallbacks));

  // The outcome. The payload's weight (14.7 N) is compensated at every orientation: in free
  // space the push stays in the deadband, w = 0. (With the payload left out of the settings
  // the tare takes the weight at the start tilt for the bias, and once the tool is down the
  // misread weight, 2 sin(0.15) 14.7 N = 4.4 N, is above the 3 N deadband.)
  if (!(max_push_weight < 1e-9)) return fail("the approach was scaled into admittance in free space");
  // Contact fires 5 N into the 20 kN/m surface: 0.25 mm below it, plus one cycle of travel.
  if (!(std::abs(contact_height - (kSurfaceHeight - 5.0 / kSurfaceStiffness)) < 0.5e-3))
    return fail("no contact at the surface's height (within 0.5 mm)");
  if (settled < 1000 || rest_cycles < 300) return fail("the press and the hold did not last");
  if (!(held_max - kPredictedForce < 1.0 && kPredictedForce - held_min < 1.0))
    return fail("the force was not held within 1 N of the predicted one");
  if (!(spring_error < 1e-6)) return fail("the wrench the skills read is not the surface's force");
  if (std::strcmp(controller->report().state_name[0], Rest::kName) != 0) return fail("the sequence did not end in rest");
  std::printf("urdf_arm: ok\n");
  return 0;
}
