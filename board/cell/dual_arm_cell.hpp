// The dual-arm compressor assembly cell of Pane et al. (an LBR iiwa14 and an LWR4+ side by
// side, each inserting a rotor into its housing): its variable space, its state machine
// and controller types, and every number the paper does not give (board/README.md).
#pragma once

#include <array>
#include <numbers>

#include <Eigen/Core>

#include "concerto/control/controller.hpp"
#include "concerto/expr.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/fsm/master_slave_coupling.hpp"
#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"
#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/collision_avoidance.hpp"
#include "concerto/skill/force_insertion.hpp"
#include "concerto/skill/guarded_motion.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "cell/gripper_port.hpp"

namespace concerto::board::cell {

// ---- the variable space: both arms' joints and one path variable per arm -------------------
using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using IiwaChi = expr::FeatureGroup<2, 1>;  // shared by the iiwa's Cartesian motions (one active at a time)
using LwrChi = expr::FeatureGroup<3, 1>;
using Space = expr::VariableSpace<Iiwa, Lwr, IiwaChi, LwrChi>;
using Context = expr::EvalContext<Space, 12, 4>;
constexpr int kIiwaWrench = 0;  // context inputs [0, 6): the iiwa's flange wrench, base coordinates
constexpr int kLwrWrench = 6;   // [6, 12): the LWR4's
constexpr int kIiwaArm = 0;     // region and gripper index
constexpr int kLwrArm = 1;
using Vector7 = Eigen::Matrix<double, 7, 1>;

// ---- geometry (m, rad; world = the iiwa's base frame, z up) -------------------------------
// Each arm's base pose in the world (configuration of its kinematic model, ChainModel::set_base):
// the iiwa's is the world; the LWR4's 0.9 m along -y from it, same orientation: the
// workspaces overlap between y = -0.6 and -0.3. Every frame and Jacobian is in world coordinates.
inline constexpr double kLwrBaseY = -0.9;
inline Frame iiwa_base() noexcept { return Frame::identity(); }
inline Frame lwr_base() noexcept {
  Frame base;
  base.origin = Eigen::Vector3d(0.0, kLwrBaseY, 0.0);
  return base;
}
// Start configurations (rad): both flanges 0.5 m up, pointing down, flange x along -world x;
// iiwa flange at (0.45, 0, 0.5), LWR4 flange at (0.45, -0.9, 0.5) (found by a damped least
// squares IK outside the library; every joint at least 0.9 rad inside its limits).
inline Vector7 iiwa_home() noexcept {
  Vector7 q;
  q << 0.0, 0.1865, 0.0, -1.7598, 0.0, 1.1952, 0.0;
  return q;
}
inline Vector7 lwr_home() noexcept {
  Vector7 q;
  q << 0.0, -0.2023, 0.0, 1.6930, 0.0, -1.2463, 0.0;
  return q;
}
// The tool: gripper and rotor reach 0.12 m below the flange (flange z), 5 cm in radius.
inline constexpr double kToolLength = 0.12;
inline constexpr double kToolRadius = 0.05;
inline constexpr double kForearmRadius = 0.07;
// Both arms' TCP (ChainModel::set_tool): the tool tip, kToolLength along flange z, the
// flange's axes; the collision capsules reach it (expr::tool<G>()). The skills' targets stay
// flange poses (ArmTask): every Cartesian skill of the cell has its control point configured
// to the flange (skill::ControlPoint::kFlange, configure()), as the paper specifies them.
inline Frame tool_in_flange() noexcept {
  Frame tool;
  tool.origin = Eigen::Vector3d(0.0, 0.0, kToolLength);
  return tool;
}

// Flange positions of each arm's task (the tool keeps its start orientation throughout):
// the cell's motions, guarded approaches, insertions and admittance act on the flange
// (ControlPoint::kFlange), consistent with its wrench read about the flange origin
// (WrenchReference::kFlange), so the golden trace holds with the tool set.
struct ArmTask {
  Eigen::Vector3d approach;     // end of the approach: a staging pose near the shared area
  Eigen::Vector3d grasp;        // the flange at the rotor, fingers around it
  Eigen::Vector3d lift;         // after the pick
  Eigen::Vector3d above_housing;  // the rotor tip 5 cm above the bore's entry
  Eigen::Vector3d bore_entry;   // the housing's bore entry point (the rotor tip inserts there)
  double approach_speed;        // m/s
};
inline ArmTask iiwa_task() noexcept {
  return {{0.45, -0.30, 0.45}, {0.55, 0.30, 0.20}, {0.55, 0.30, 0.35}, {0.50, -0.25, 0.25}, {0.50, -0.25, 0.08}, 0.1};
}
inline ArmTask lwr_task() noexcept {
  // The LWR4's staging pose is too close to the iiwa's (the forearm capsules 6 cm inside
  // the margin when both are there): it gets there about 1 s after the iiwa and can only
  // take it once the iiwa has moved 10 cm along its pre-pick (the conflict the weights
  // decide: the LWR4 yields).
  return {{0.45, -0.45, 0.45}, {0.50, -1.20, 0.20}, {0.50, -1.20, 0.35}, {0.50, -0.62, 0.25}, {0.50, -0.62, 0.08}, 0.08};
}
inline constexpr double kRetreatHeight = 0.2;  // m straight up after the release

// ---- the application's devices, as the state machine sees them ---------------------------
struct CellIo {
  std::array<GripperPort, 2> grippers{};
};

// ---- states ---------------------------------------------------------------------------------
struct Approach { static constexpr const char* kName = "approach"; };
struct Wait { static constexpr const char* kName = "wait"; };
struct PrePick { static constexpr const char* kName = "pre-pick"; };
struct Grasp { static constexpr const char* kName = "grasp"; };
struct PostPick { static constexpr const char* kName = "post-pick"; };
struct PreInsert { static constexpr const char* kName = "pre-insert"; };
struct GuardedApproach { static constexpr const char* kName = "guarded approach"; };
struct Insert { static constexpr const char* kName = "insertion"; };
struct Release { static constexpr const char* kName = "release"; };
struct Retreat { static constexpr const char* kName = "retreat"; };
struct Finished { static constexpr const char* kName = "finished"; };
struct SafeStop { static constexpr const char* kName = "safe stop"; };

// Entry actions and events on the grippers.
template <int kArm>
struct CloseGripper {
  template <class Skill, class Ctx>
  static void on_entry(Skill&, Ctx&, CellIo& io) noexcept {
    io.grippers[kArm].command = GripperCommand::kClose;
    io.grippers[kArm].done = false;
  }
};
template <int kArm>
struct OpenGripper {
  template <class Skill, class Ctx>
  static void on_entry(Skill&, Ctx&, CellIo& io) noexcept {
    io.grippers[kArm].command = GripperCommand::kOpen;
    io.grippers[kArm].done = false;
  }
};
template <int kArm>
struct GripperDone {
  static constexpr const char* kName = "gripper done";
  template <class Skill, class Source>
  [[nodiscard]] static bool occurred(const Skill&, const Source& src) noexcept {
    return src.io.grippers[kArm].done;
  }
};
// The retreat goes kRetreatHeight straight up from wherever the insertion ended.
template <class G>
struct RetreatFromHere {
  template <class Skill, class Ctx, class Io>
  static void on_entry(Skill& motion, Ctx& ctx, Io&) noexcept {
    // The pose of the point the motion moves (the flange, configure()).
    motion.parameters.target = skill::control_pose(ctx.template kinematics<G>(), motion.parameters.control_point);
    motion.parameters.target.origin.z() += kRetreatHeight;
  }
};
// A guarded approach that finds no contact within 10 s is a fault of the cell.
using NoContact = fsm::After<10000>;

// ---- skills ---------------------------------------------------------------------------------
template <class G, class Chi>
using Motion = skill::CartesianMotion<G, Chi>;
using IiwaPush = skill::Admittance<Iiwa, kIiwaWrench>;
using IiwaForceNorm = decltype(expr::norm(expr::input<expr::Vector3, kIiwaWrench>()));
// The iiwa's pre-pick: its motion, faded out by a push through tanh weights into admittance.
using IiwaPrePick = skill::WeightScaling<Motion<Iiwa, IiwaChi>, IiwaPush, IiwaForceNorm>;

template <class G, class Chi, int kArm, int kWrench, class PrePickSkill>
using ArmRegion = fsm::Region<
    Approach,
    fsm::StateList<fsm::State<Approach, Motion<G, Chi>>, fsm::State<Wait, skill::Hold<G>>,
                   fsm::State<PrePick, PrePickSkill>, fsm::State<Grasp, skill::Hold<G>, CloseGripper<kArm>>,
                   fsm::State<PostPick, Motion<G, Chi>>, fsm::State<PreInsert, Motion<G, Chi>>,
                   fsm::State<GuardedApproach, skill::GuardedMotion<G, kWrench>>,
                   fsm::State<Insert, skill::ForceInsertion<G, kWrench>>,
                   fsm::State<Release, skill::Hold<G>, OpenGripper<kArm>>,
                   fsm::State<Retreat, Motion<G, Chi>, RetreatFromHere<G>>, fsm::State<Finished, skill::Hold<G>>,
                   fsm::State<SafeStop, skill::Hold<G>>>,
    fsm::TransitionTable<
        fsm::Transition<fsm::AnyState, fsm::Fault, SafeStop>,
        // The iiwa goes on to its pre-pick at once; the LWR4 waits until the iiwa's post-pick
        // is 85 % done, so its pre-pick (the master) has a head start of about 0.7 s when
        // the iiwa's pre-insert (the slave) begins and has to catch up with it.
        fsm::Transition<Approach, fsm::Done, std::conditional_t<kArm == kIiwaArm, PrePick, Wait>>,
        fsm::Transition<Wait, fsm::Reached<kIiwaArm, PostPick, 850>, PrePick>, fsm::Transition<PrePick, fsm::Done, Grasp>,
        fsm::Transition<Grasp, GripperDone<kArm>, PostPick>, fsm::Transition<PostPick, fsm::Done, PreInsert>,
        fsm::Transition<PreInsert, fsm::Done, GuardedApproach>, fsm::Transition<GuardedApproach, fsm::Contact, Insert>,
        fsm::Transition<GuardedApproach, NoContact, SafeStop>, fsm::Transition<Insert, fsm::Done, Release>,
        fsm::Transition<Release, GripperDone<kArm>, Retreat>, fsm::Transition<Retreat, fsm::Done, Finished>>>;

using IiwaRegion = ArmRegion<Iiwa, IiwaChi, kIiwaArm, kIiwaWrench, IiwaPrePick>;
using LwrRegion = ArmRegion<Lwr, LwrChi, kLwrArm, kLwrWrench, Motion<Lwr, LwrChi>>;

// Collision avoidance between the arms, throughout: the tool capsules (wrist, link 6's
// origin, to the tool tip) and the forearm capsules (elbow, link 4's origin, to the wrist),
// four pairs.
inline auto tool_tip_of_iiwa() noexcept { return expr::origin(expr::tool<Iiwa>()); }
inline auto tool_tip_of_lwr() noexcept { return expr::origin(expr::tool<Lwr>()); }
inline auto make_collision_avoidance() noexcept {
  const auto iiwa_wrist = expr::origin(expr::link_frame<Iiwa>(5));
  const auto lwr_wrist = expr::origin(expr::link_frame<Lwr>(5));
  const auto iiwa_elbow = expr::origin(expr::link_frame<Iiwa>(3));
  const auto lwr_elbow = expr::origin(expr::link_frame<Lwr>(3));
  return skill::collision_avoidance(
      geometry::capsule_distance(iiwa_wrist, tool_tip_of_iiwa(), kToolRadius, lwr_wrist, tool_tip_of_lwr(), kToolRadius),
      geometry::capsule_distance(iiwa_wrist, tool_tip_of_iiwa(), kToolRadius, lwr_elbow, lwr_wrist, kForearmRadius),
      geometry::capsule_distance(iiwa_elbow, iiwa_wrist, kForearmRadius, lwr_wrist, tool_tip_of_lwr(), kToolRadius),
      geometry::capsule_distance(iiwa_elbow, iiwa_wrist, kForearmRadius, lwr_elbow, lwr_wrist, kForearmRadius));
}
using CollisionAvoidance = decltype(make_collision_avoidance());

// The iiwa's pre-insert follows the LWR4's pre-pick (master-slave, coupling 0).
using Synchronization = fsm::MasterSlaveCoupling<kLwrArm, PrePick, kIiwaArm, PreInsert>;
// Joint damping on each arm (Hold with gain 0: qdot = 0 at a small weight), throughout: the
// arms' redundancy is not free, so a conflict is not resolved by a fast swing of the
// higher-weighted arm's elbow (with only the QP's 1e-6 regularization on it, the iiwa took
// 1.7 rad/s null-space motions, fast enough for the distance rows' linearization to err).
using JointDamping = skill::Hold<Iiwa>;
using LwrJointDamping = skill::Hold<Lwr>;
using Machine = fsm::Machine<fsm::Regions<IiwaRegion, LwrRegion>, fsm::Couplings<Synchronization>,
                             fsm::Always<CollisionAvoidance, JointDamping, LwrJointDamping>>;
inline Machine make_machine() noexcept { return Machine(make_collision_avoidance(), JointDamping{}, LwrJointDamping{}); }
// Levels: 1 the collision rows and joint recovery rows, 2 every skill's.
inline constexpr int kSkillLevel = 2;
inline constexpr int kTaskRows = 64;
using Controller = control::Controller<Machine, Context, kTaskRows, 2, control::Robot<Iiwa, kIiwaWrench>,
                                       control::Robot<Lwr, kLwrWrench>>;
static_assert(Controller::kRowsNeeded <= kTaskRows);

// ---- parameters the paper leaves open (board/README.md) ------------------------------------
inline constexpr double kRegionWeightIiwa = 10.0;  // the iiwa's skills weigh 10x the LWR4's
inline constexpr double kRegionWeightLwr = 1.0;
inline constexpr skill::SkillWeights kProgressingSkillWeights{10.0, 1.0};  // w_t = 10 w_p in every progressing skill
inline constexpr double kPushDeadband = 3.0;   // N: zeta_0 of the weight scaling (6 sigma of the sensor noise's norm)
inline constexpr double kPushAlpha = 0.2;      // 1/N: w(25 N) = tanh(4.4) = 0.9997
inline constexpr double kSyncGain = 4.0;       // 1/s, K of the master-slave coupling
inline constexpr double kSlaveAcceleration = 0.3;  // m/s^2 of the iiwa's pre-insert: room to catch up
inline constexpr double kJointDampingWeight = 0.001;  // of qdot = 0 per joint, against w_t = 10 (x region weight) of the tasks
inline constexpr double kPrePickSpeed = 0.045;  // m/s: the iiwa's pre-pick, 0.66 m in 15.1 s
inline constexpr double kMotionSpeed = 0.1;     // m/s: every other Cartesian motion
inline constexpr double kMotionAcceleration = 0.1;  // m/s^2

// Configures every state's parameters and the collision skill (not RT).
void configure(Controller& controller);

}  // namespace concerto::board::cell
