// A robot's kinematics as configuration: its serial chain folded into moving joints, the
// pose of its base in the cell frame and its tool (TCP) frame on the flange. Built once.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/core/frame.hpp"
#include "concerto/core/so3.hpp"
#include "concerto/kinematics/joint_axis.hpp"
#include "concerto/kinematics/serial_chain.hpp"

namespace concerto {

enum class ChainStatus : std::uint8_t {
  kOk,
  kEmpty,           // no moving joint
  kTooManyJoints,   // more moving joints than the kinematics' capacity
  kBadAxis,         // a moving joint's axis is shorter than kMinJointAxisLength (zero)
  kJointCountMismatch,  // the chain's joint count differs from the variable group's size
  kNotFinite,       // a NaN or infinity in the geometry or a moving joint's axis
  kBadFrame,        // a base or tool frame that is not finite or whose rotation is not orthonormal
};

[[nodiscard]] constexpr const char* to_string(ChainStatus s) noexcept {
  switch (s) {
    case ChainStatus::kOk: return "ok";
    case ChainStatus::kEmpty: return "the chain has no moving joint";
    case ChainStatus::kTooManyJoints: return "the chain has more moving joints than the kinematics' capacity";
    case ChainStatus::kBadAxis: return "a moving joint's axis is shorter than 1e-12 (zero)";
    case ChainStatus::kNotFinite: return "the chain geometry holds a NaN or an infinity";
    case ChainStatus::kJointCountMismatch: return "the chain's joint count differs from the joint group's size";
    case ChainStatus::kBadFrame: return "the base or tool frame is not finite or its rotation is not orthonormal (1e-9)";
  }
  return "unknown";
}

// How ChainFrames right-multiplies a rotation by Rot(axis, q): about a principal axis only
// two columns change, which is most of the speed of an update.
enum class JointAxisKind : std::uint8_t { kX, kY, kZ, kGeneral };

// One moving joint after folding: everything fixed between it and the previous moving
// joint is in `origin`.
struct FoldedJoint {
  Frame origin;                       // fixed transform from the previous joint's link frame
                                      // (for joint 0: from the cell frame, the base included)
  bool origin_is_translation = true;  // origin.rotation is exactly the identity
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
  bool prismatic = false;
  JointAxisKind kind = JointAxisKind::kGeneral;
  double sign = 1.0;  // +1 or -1 for a principal axis pointing the negative way
};

// A chain of at most kMaxDof moving joints. configure() (not RT, once) folds the fixed
// segments into their neighbours, turns each moving joint's axis into a unit vector by
// unit_joint_axis() (any finite length at least kMinJointAxisLength, never overflowing:
// the only way an axis enters) and classifies it; on failure failed_segment() names the
// segment (its index in the chain) that was refused. set_base() and set_tool() (not RT)
// place the chain in the cell and the TCP on the flange; both default to the identity,
// keep across configure() and are validated (orthonormal within 1e-9, finite).
// The base is folded into joint 0's fixed transform, so an update costs the same with or
// without one (ChainFrames, chain_frames.hpp, computes the per-cycle data).
template <int kMaxDof>
class ChainModel {
 public:
  static_assert(kMaxDof > 0, "a chain has at least one joint");
  static_assert(kMaxDof <= 32, "concerto: at most 32 moving joints (the prismatic mask)");
  static constexpr int kCapacity = kMaxDof;

  template <int kMaxSegments>
  [[nodiscard]] ChainStatus configure(const SerialChain<kMaxSegments>& chain) noexcept {
    const Frame base = base_;
    const Frame tool = tool_;
    *this = ChainModel{};
    base_ = base;
    tool_ = tool;
    const auto refuse = [this](ChainStatus status, int segment) {
      dof_ = 0;
      failed_segment_ = segment;
      return status;
    };
    Frame pending;  // fixed transforms not yet attached to a joint
    int n = 0;
    for (int i = 0; i < chain.segment_count; ++i) {
      const ChainSegment& s = chain.segments[static_cast<std::size_t>(i)];
      for (double v : {s.xyz[0], s.xyz[1], s.xyz[2], s.rpy[0], s.rpy[1], s.rpy[2]})
        if (!std::isfinite(v)) return refuse(ChainStatus::kNotFinite, i);
      const Frame origin = segment_origin(s);
      if (s.type == JointType::kFixed) {
        pending = pending * origin;
        continue;
      }
      if (n == kMaxDof) return refuse(ChainStatus::kTooManyJoints, i);
      Eigen::Vector3d axis;
      switch (unit_joint_axis(s.axis, axis)) {
        case JointAxisStatus::kOk: break;
        case JointAxisStatus::kNotFinite: return refuse(ChainStatus::kNotFinite, i);
        case JointAxisStatus::kTooShort: return refuse(ChainStatus::kBadAxis, i);
      }
      FoldedJoint& joint = joints_[static_cast<std::size_t>(n++)];
      joint.origin = pending * origin;
      joint.axis = axis;
      joint.prismatic = s.type == JointType::kPrismatic;
      if (joint.prismatic) prismatic_mask_ |= 1u << (n - 1);
      classify_axis(axis, joint);
      pending = Frame{};
    }
    if (n == 0) return ChainStatus::kEmpty;
    dof_ = n;
    tip_ = pending;
    first_origin_ = joints_[0].origin;
    fold_base();
    return ChainStatus::kOk;
  }

  // The pose of the chain's root (the frame its first segment is given in) in the cell
  // frame. Every frame, axis and Jacobian of ChainFrames is then in cell coordinates.
  [[nodiscard]] ChainStatus set_base(const Frame& base_in_cell) noexcept {
    if (!is_rigid_transform(base_in_cell)) return ChainStatus::kBadFrame;
    base_ = base_in_cell;
    if (dof_ > 0) fold_base();
    return ChainStatus::kOk;
  }
  // The pose of the tool centre point (TCP) in the flange frame (the chain's last frame).
  [[nodiscard]] ChainStatus set_tool(const Frame& tool_in_flange) noexcept {
    if (!is_rigid_transform(tool_in_flange)) return ChainStatus::kBadFrame;
    tool_ = tool_in_flange;
    has_tool_ = !(tool_.origin.isZero(0.0) && tool_.rotation.isIdentity(0.0));
    return ChainStatus::kOk;
  }

  [[nodiscard]] int dof() const noexcept { return dof_; }
  // The index in the chain (fixed segments counted) of the segment the last configure()
  // refused, or -1 after a success or a failure that is no segment's (kEmpty).
  [[nodiscard]] int failed_segment() const noexcept { return failed_segment_; }
  [[nodiscard]] const FoldedJoint& joint(int j) const noexcept { return joints_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] bool prismatic(int j) const noexcept { return joint(j).prismatic; }
  // Bit j set: joint j is prismatic.
  [[nodiscard]] std::uint32_t prismatic_mask() const noexcept { return prismatic_mask_; }
  // The fixed transform from the last joint's link frame to the flange.
  [[nodiscard]] const Frame& tip() const noexcept { return tip_; }
  [[nodiscard]] const Frame& base() const noexcept { return base_; }
  [[nodiscard]] const Frame& tool() const noexcept { return tool_; }
  // False while the tool is exactly the identity (the TCP is the flange).
  [[nodiscard]] bool has_tool() const noexcept { return has_tool_; }

 private:
  void fold_base() noexcept {
    FoldedJoint& first = joints_[0];
    first.origin = base_ * first_origin_;
    first.origin_is_translation = first.origin.rotation.isIdentity(0.0);
    for (int j = 1; j < dof_; ++j) {
      FoldedJoint& joint = joints_[static_cast<std::size_t>(j)];
      joint.origin_is_translation = joint.origin.rotation.isIdentity(0.0);
    }
  }

  static Frame segment_origin(const ChainSegment& s) noexcept {
    Frame f;
    f.origin = Eigen::Vector3d(s.xyz[0], s.xyz[1], s.xyz[2]);
    if (s.rpy[0] != 0.0 || s.rpy[1] != 0.0 || s.rpy[2] != 0.0) {
      f.rotation = so3::rotation_about(Eigen::Vector3d::UnitZ(), s.rpy[2]) *
                   so3::rotation_about(Eigen::Vector3d::UnitY(), s.rpy[1]) *
                   so3::rotation_about(Eigen::Vector3d::UnitX(), s.rpy[0]);
    }
    return f;
  }

  // Principal only when the other two components are exactly zero: a nearly principal
  // axis such as (1, 1e-8, 0) normalizes to x = 1.0 but must keep its small components.
  // `axis` is unit (unit_joint_axis), so the principal component is exactly +-1, never 0.
  static void classify_axis(const Eigen::Vector3d& axis, FoldedJoint& joint) noexcept {
    for (int k = 0; k < 3; ++k) {
      if (axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) {
        joint.kind = static_cast<JointAxisKind>(k);
        joint.sign = axis[k] > 0.0 ? 1.0 : -1.0;
        return;
      }
    }
    joint.kind = JointAxisKind::kGeneral;
  }

  std::array<FoldedJoint, kMaxDof> joints_{};
  Frame first_origin_;  // joint 0's fixed transform from the chain's root, before the base
  Frame tip_;
  Frame base_;
  Frame tool_;
  bool has_tool_ = false;
  std::uint32_t prismatic_mask_ = 0;
  int dof_ = 0;
  int failed_segment_ = -1;
};

}  // namespace concerto
