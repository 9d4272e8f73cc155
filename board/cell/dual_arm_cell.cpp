// Configuration of the dual-arm cell's controller: chains, limits, every state's skill
// parameters and weights (not RT; runs once before the first cycle).
#include "cell/dual_arm_cell.hpp"

namespace concerto::board::cell {
namespace {

// The tool's orientation throughout: flange z down, flange x along -world x (the start
// orientation of both arms).
Eigen::Matrix3d tool_down() {
  Eigen::Matrix3d r;
  r << -1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0;
  return r;
}
Frame flange_at(const Eigen::Vector3d& p) { return Frame{tool_down(), p}; }

template <int kSegments>
void set_limits(const SerialChain<kSegments>& chain, task::JointLimits<7>& limits) {
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = chain.joint(j);
    limits.position_min[j] = s->lower;
    limits.position_max[j] = s->upper;
    limits.velocity_max[j] = s->velocity;
  }
  limits.acceleration_max.setConstant(10.0);  // rad/s^2
}

// The cell's tasks are flange poses (ArmTask): each Cartesian skill moves the flange, not
// the TCP its tool sets, and reads the wrench about the flange (WrenchReference::kFlange).
constexpr skill::ControlPoint kArmControlPoint = skill::ControlPoint::kFlange;

template <class G, class Chi>
void configure_motion(Motion<G, Chi>& m, const Eigen::Vector3d& target, double speed) {
  m.parameters.target = flange_at(target);
  m.parameters.control_point = kArmControlPoint;
  m.parameters.limits = {speed, kMotionAcceleration, 0.5, 1.0};
  m.parameters.level = kSkillLevel;
  m.weights = kProgressingSkillWeights;
}
template <class G>
void configure_hold(skill::Hold<G>& h) {
  h.parameters.level = kSkillLevel;
  h.weights = kProgressingSkillWeights;
}

// The states every arm has; the pre-pick differs (the iiwa's is weight-scaled).
template <class Region, class G, class Chi>
void configure_arm(Region& region, const ArmTask& task) {
  configure_motion(region.template skill<Approach>(), task.approach, task.approach_speed);
  configure_motion(region.template skill<PostPick>(), task.lift, kMotionSpeed);
  configure_motion(region.template skill<PreInsert>(), task.above_housing, kMotionSpeed);
  configure_motion(region.template skill<Retreat>(), task.above_housing, kMotionSpeed);  // target set on entry
  configure_hold(region.template skill<Wait>());
  configure_hold(region.template skill<Grasp>());
  configure_hold(region.template skill<Release>());
  configure_hold(region.template skill<Finished>());
  configure_hold(region.template skill<SafeStop>());
  auto& guarded = region.template skill<GuardedApproach>();
  guarded.parameters.direction = -Eigen::Vector3d::UnitZ();
  guarded.parameters.speed = 0.02;            // m/s
  guarded.parameters.force_threshold = 5.0;   // N against the motion: the bore's chamfer
  guarded.parameters.expected_distance = 0.05;  // m: the tip starts 5 cm above the entry
  guarded.parameters.max_distance = 0.08;
  guarded.parameters.level = kSkillLevel;
  guarded.parameters.control_point = kArmControlPoint;
  guarded.weights = kProgressingSkillWeights;
  auto& insert = region.template skill<Insert>();
  insert.parameters.axis = -Eigen::Vector3d::UnitZ();
  insert.parameters.depth = 0.03;          // m: the rotor seated 0.5 mm above the bore's seat
  insert.parameters.desired_force = 10.0;  // N
  insert.parameters.nominal_speed = 0.01;  // m/s
  insert.parameters.level = kSkillLevel;
  insert.parameters.control_point = kArmControlPoint;
  insert.weights = kProgressingSkillWeights;
}

}  // namespace

void configure(Controller& controller) {
  (void)controller.set_chain<kIiwaArm>(robots::kKukaIiwa14);
  (void)controller.set_chain<kLwrArm>(robots::kKukaLwr4);
  (void)controller.set_base<kIiwaArm>(iiwa_base());
  (void)controller.set_base<kLwrArm>(lwr_base());
  (void)controller.set_tool<kIiwaArm>(tool_in_flange());
  (void)controller.set_tool<kLwrArm>(tool_in_flange());
  auto& iiwa = controller.robot<kIiwaArm>();
  auto& lwr = controller.robot<kLwrArm>();
  // The paper's admittance moves the flange with the wrench at the flange: the skills of
  // this cell read it about the flange origin. The sensors report the flange wrench with
  // the rotor's weight in it (a contact the skills react to) and no payload to remove.
  WrenchCompensationSettings wrench;
  wrench.about = WrenchReference::kFlange;
  (void)iiwa.wrench_compensation.configure(wrench);
  (void)lwr.wrench_compensation.configure(wrench);
  set_limits(robots::kKukaIiwa14, iiwa.limits);
  set_limits(robots::kKukaLwr4, lwr.limits);
  iiwa.name = "iiwa";
  lwr.name = "lwr4";
  iiwa.speed_limit_name = "iiwa flange speed";
  lwr.speed_limit_name = "lwr4 flange speed";

  Machine& m = controller.machine();
  auto& ri = m.region<kIiwaArm>();
  auto& rl = m.region<kLwrArm>();
  ri.factors = {kRegionWeightIiwa, kRegionWeightIiwa};
  rl.factors = {kRegionWeightLwr, kRegionWeightLwr};
  configure_arm<IiwaRegion, Iiwa, IiwaChi>(ri, iiwa_task());
  configure_arm<LwrRegion, Lwr, LwrChi>(rl, lwr_task());

  // The iiwa's pre-pick: slow, weight-scaled into admittance by the measured force.
  IiwaPrePick& pre_pick = ri.skill<PrePick>();
  configure_motion(pre_pick.first, iiwa_task().grasp, kPrePickSpeed);
  pre_pick.second.parameters.linear_gain = 0.0025;  // (m/s)/N: 25 N gives 6.25 cm/s
  pre_pick.second.parameters.angular_gain = 0.05;   // (rad/s)/(N m)
  pre_pick.second.parameters.level = kSkillLevel;
  pre_pick.second.parameters.control_point = kArmControlPoint;  // the flange yields to the flange wrench
  pre_pick.second.weights = kProgressingSkillWeights;
  pre_pick.activation = expr::norm(expr::input<expr::Vector3, kIiwaWrench>());
  pre_pick.alpha = kPushAlpha;
  pre_pick.zeta_0 = kPushDeadband;
  // The LWR4's pre-pick: the master of the iiwa's pre-insert.
  configure_motion(rl.skill<PrePick>(), lwr_task().grasp, kMotionSpeed);
  ri.skill<PreInsert>().parameters.limits.a_max = kSlaveAcceleration;
  m.coupling<0>().gain = kSyncGain;

  auto& avoidance = m.always<0>();
  avoidance.parameters.margin = 0.05;           // m between the capsules' surfaces
  avoidance.parameters.gain = 5.0;              // 1/s
  avoidance.parameters.max_return_speed = 0.1;  // m/s
  avoidance.parameters.level = 1;
  avoidance.weights = {1.0, 1.0};
  for (auto* damping : {&m.always<1>().parameters, &m.always<2>().parameters}) {
    damping->gain = 0.0;
    damping->level = kSkillLevel;
  }
  m.always<1>().weights = {kJointDampingWeight, kJointDampingWeight};
  m.always<2>().weights = {kJointDampingWeight, kJointDampingWeight};
}

}  // namespace concerto::board::cell
