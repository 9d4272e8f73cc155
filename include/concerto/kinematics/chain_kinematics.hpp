// Forward kinematics of one serial chain: every link frame, the joint axes and the
// geometric flange Jacobian from one pass over the joints, with no heap.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "concerto/kinematics/joint_axis.hpp"
#include "concerto/kinematics/serial_chain.hpp"
#include "concerto/core/frame.hpp"
#include "concerto/core/so3.hpp"

namespace concerto {

enum class ChainStatus : std::uint8_t {
  kOk,
  kEmpty,           // no moving joint
  kTooManyJoints,   // more moving joints than the kinematics' capacity
  kBadAxis,         // a moving joint's axis is shorter than kMinJointAxisLength (zero)
  kJointCountMismatch,  // the chain's joint count differs from the variable group's size
  kNotFinite,       // a NaN or infinity in the geometry or a moving joint's axis
};

[[nodiscard]] constexpr const char* to_string(ChainStatus s) noexcept {
  switch (s) {
    case ChainStatus::kOk: return "ok";
    case ChainStatus::kEmpty: return "the chain has no moving joint";
    case ChainStatus::kTooManyJoints: return "the chain has more moving joints than the kinematics' capacity";
    case ChainStatus::kBadAxis: return "a moving joint's axis is shorter than 1e-12 (zero)";
    case ChainStatus::kNotFinite: return "the chain geometry holds a NaN or an infinity";
    case ChainStatus::kJointCountMismatch: return "the chain's joint count differs from the joint group's size";
  }
  return "unknown";
}

// Kinematics of a chain of at most kMaxDof moving joints. configure() (not RT, once)
// folds the fixed segments into their neighbours, turns each moving joint's axis into a
// unit vector by unit_joint_axis() (any finite length at least kMinJointAxisLength, never
// overflowing: the only way an axis enters) and classifies it; on failure
// failed_segment() names the segment (its index in the chain) that was refused. update()
// (RT) computes, from joint positions q (rad or m):
//   link_frame(j)       pose of joint j's child link in the base frame,
//   joint_axis(j)       the unit axis of joint j in base coordinates,
//   joint_origin(j)     a point on that axis in base coordinates,
//   flange()            pose of the chain's last frame,
//   flange_jacobian()   6 x kMaxDof geometric Jacobian, rows [v; w]: v the velocity of the
//                       flange origin, w the angular velocity, both in base coordinates;
//                       columns past dof() are zero.
// Cost of update(): O(dof), about 80 flops per joint.
template <int kMaxDof>
class ChainKinematics {
 public:
  static_assert(kMaxDof > 0, "a chain has at least one joint");
  static constexpr int kCapacity = kMaxDof;
  using Jacobian = Eigen::Matrix<double, 6, kMaxDof>;

  template <int kMaxSegments>
  [[nodiscard]] ChainStatus configure(const SerialChain<kMaxSegments>& chain) noexcept {
    *this = ChainKinematics{};
    const auto refuse = [this](ChainStatus status, int segment) {
      *this = ChainKinematics{};
      failed_segment_ = segment;
      return status;
    };
    Frame pending;  // fixed transforms not yet attached to a joint
    int n = 0;
    for (int i = 0; i < chain.segment_count; ++i) {
      const ChainSegment& s = chain.segments[i];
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
      Joint& joint = joints_[n++];
      joint.origin = pending * origin;
      joint.origin_is_translation = joint.origin.rotation.isIdentity(0.0);
      joint.axis = axis;
      joint.prismatic = s.type == JointType::kPrismatic;
      classify_axis(axis, joint);
      pending = Frame{};
    }
    if (n == 0) return ChainStatus::kEmpty;
    dof_ = n;
    tip_ = pending;
    Eigen::Matrix<double, kMaxDof, 1> zero = Eigen::Matrix<double, kMaxDof, 1>::Zero();
    update(zero.data());
    return ChainStatus::kOk;
  }

  [[nodiscard]] int dof() const noexcept { return dof_; }
  // The index in the chain (fixed segments counted) of the segment the last configure()
  // refused, or -1 after a success or a failure that is no segment's (kEmpty).
  [[nodiscard]] int failed_segment() const noexcept { return failed_segment_; }

  // q: dof() joint positions. Real-time: no heap, no branches on data beyond the axis kind.
  void update(const double* q) noexcept {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int j = 0; j < dof_; ++j) {
      const Joint& joint = joints_[j];
      p += r * joint.origin.origin;
      if (!joint.origin_is_translation) r = r * joint.origin.rotation;
      axes_[j] = r * joint.axis;
      origins_[j] = p;
      if (joint.prismatic) {
        p += axes_[j] * q[j];
      } else {
        rotate_about_joint_axis(joint, q[j], r);
      }
      links_[j].rotation = r;
      links_[j].origin = p;
    }
    flange_.origin = p + r * tip_.origin;
    flange_.rotation = r * tip_.rotation;
    for (int j = 0; j < dof_; ++j) write_column(j, flange_.origin, jacobian_);
  }

  [[nodiscard]] const Frame& link_frame(int j) const noexcept { return links_[j]; }
  [[nodiscard]] const Frame& flange() const noexcept { return flange_; }
  [[nodiscard]] const Jacobian& flange_jacobian() const noexcept { return jacobian_; }
  [[nodiscard]] const Eigen::Vector3d& joint_axis(int j) const noexcept { return axes_[j]; }
  [[nodiscard]] const Eigen::Vector3d& joint_origin(int j) const noexcept { return origins_[j]; }
  [[nodiscard]] bool prismatic(int j) const noexcept { return joints_[j].prismatic; }

  // Geometric Jacobian of a point rigidly attached to link `link` (given in base
  // coordinates), rows [v; w]; columns past `link` are zero.
  void point_jacobian(int link, const Eigen::Vector3d& point, Jacobian& out) const noexcept {
    out.setZero();
    for (int j = 0; j <= link; ++j) write_column(j, point, out);
  }

 private:
  // How to right-multiply the rotation by Rot(axis, q): about a principal axis only two
  // columns change, which is most of the speed of update().
  enum class AxisKind : std::uint8_t { kX, kY, kZ, kGeneral };

  struct Joint {
    Frame origin;                       // fixed transform from the previous joint's link frame
    bool origin_is_translation = true;  // origin.rotation is exactly the identity
    Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit, in the joint frame
    bool prismatic = false;
    AxisKind kind = AxisKind::kGeneral;
    double sign = 1.0;  // +1 or -1 for a principal axis pointing the negative way
  };

  // Column j of the geometric Jacobian of `point`: [z x (point - o); z] for a revolute
  // joint, [z; 0] for a prismatic one. Written entry by entry: a cross-product temporary
  // costs a store-forwarding stall per column.
  void write_column(int j, const Eigen::Vector3d& point, Jacobian& out) const noexcept {
    const Eigen::Vector3d& z = axes_[j];
    if (joints_[j].prismatic) {
      out(0, j) = z.x();
      out(1, j) = z.y();
      out(2, j) = z.z();
      out(3, j) = out(4, j) = out(5, j) = 0.0;
      return;
    }
    const double dx = point.x() - origins_[j].x();
    const double dy = point.y() - origins_[j].y();
    const double dz = point.z() - origins_[j].z();
    out(0, j) = z.y() * dz - z.z() * dy;
    out(1, j) = z.z() * dx - z.x() * dz;
    out(2, j) = z.x() * dy - z.y() * dx;
    out(3, j) = z.x();
    out(4, j) = z.y();
    out(5, j) = z.z();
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
  static void classify_axis(const Eigen::Vector3d& axis, Joint& joint) noexcept {
    for (int k = 0; k < 3; ++k) {
      if (axis[(k + 1) % 3] == 0.0 && axis[(k + 2) % 3] == 0.0) {
        joint.kind = static_cast<AxisKind>(k);
        joint.sign = axis[k] > 0.0 ? 1.0 : -1.0;
        return;
      }
    }
    joint.kind = AxisKind::kGeneral;
  }

  // r * Rot(e_k, q) with k = (kA + 2) % 3: columns kA and kB (the other two, in cyclic
  // order) turn in their plane. Compile-time column indices keep r in registers.
  template <int kA, int kB>
  static void turn_columns(double c, double s, Eigen::Matrix3d& r) noexcept {
    for (int i = 0; i < 3; ++i) {
      const double ra = r(i, kA);
      const double rb = r(i, kB);
      r(i, kA) = c * ra + s * rb;
      r(i, kB) = c * rb - s * ra;
    }
  }

  static void rotate_about_joint_axis(const Joint& joint, double q, Eigen::Matrix3d& r) noexcept {
    const double c = std::cos(q);
    const double s = joint.sign * std::sin(q);
    switch (joint.kind) {
      case AxisKind::kX: turn_columns<1, 2>(c, s, r); return;
      case AxisKind::kY: turn_columns<2, 0>(c, s, r); return;
      case AxisKind::kZ: turn_columns<0, 1>(c, s, r); return;
      case AxisKind::kGeneral: r = r * so3::rotation_about(joint.axis, q); return;
    }
  }

  std::array<Joint, kMaxDof> joints_{};
  Frame tip_;
  int dof_ = 0;
  int failed_segment_ = -1;
  std::array<Frame, kMaxDof> links_{};
  std::array<Eigen::Vector3d, kMaxDof> axes_{};
  std::array<Eigen::Vector3d, kMaxDof> origins_{};
  Frame flange_;
  Jacobian jacobian_ = Jacobian::Zero();
};

}  // namespace concerto
