// The per-cycle kinematics of one robot: every link frame, the joint axes, the flange and
// tool (TCP) frames and their geometric Jacobians from one pass over a ChainModel's joints.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/core/frame.hpp"
#include "concerto/core/so3.hpp"
#include "concerto/kinematics/chain_model.hpp"

namespace concerto {

// update(model, q) (RT: no heap, O(dof), about 80 flops per joint plus 18 per joint for
// the tool Jacobian when the model has a tool) computes, from joint positions q (rad or m),
// all in the cell frame (the model's base applied):
//   link_frame(j)       pose of joint j's child link,
//   joint_axis(j)       the unit axis of joint j,
//   joint_origin(j)     a point on that axis,
//   flange()            pose of the chain's last frame,
//   tool()              pose of the TCP, flange() * model.tool(),
//   flange_jacobian()   6 x kMaxDof geometric Jacobian, rows [v; w]: v the velocity of the
//                       flange origin, w the angular velocity, both in cell coordinates;
//                       columns past dof() are zero;
//   tool_jacobian()     the same for the TCP's origin.
// The model passed to update() must be the one (or equal to the one) of the last update.
template <int kMaxDof>
class ChainFrames {
 public:
  static_assert(kMaxDof > 0, "a chain has at least one joint");
  static constexpr int kCapacity = kMaxDof;
  using Jacobian = Eigen::Matrix<double, 6, kMaxDof>;

  // q: a vector of at least model.dof() joint positions (any Eigen vector expression).
  template <class Derived>
  void update(const ChainModel<kMaxDof>& model, const Eigen::MatrixBase<Derived>& q) noexcept {
    static_assert(Derived::ColsAtCompileTime == 1 || Derived::RowsAtCompileTime == 1, "concerto: joint positions are a vector");
    dof_ = model.dof();
    prismatic_mask_ = model.prismatic_mask();
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (int j = 0; j < dof_; ++j) {
      const FoldedJoint& joint = model.joint(j);
      const auto k = static_cast<std::size_t>(j);
      p += r * joint.origin.origin;
      if (!joint.origin_is_translation) r = r * joint.origin.rotation;
      axes_[k] = r * joint.axis;
      origins_[k] = p;
      if (joint.prismatic) {
        p += axes_[k] * q[j];
      } else {
        rotate_about_joint_axis(joint, q[j], r);
      }
      links_[k].rotation = r;
      links_[k].origin = p;
    }
    const Frame& tip = model.tip();
    flange_.origin = p + r * tip.origin;
    flange_.rotation = r * tip.rotation;
    for (int j = 0; j < dof_; ++j) write_column(j, flange_.origin, jacobian_);
    has_tool_ = model.has_tool();
    if (has_tool_) {
      // The TCP as a point of the flange: v_tcp = v_flange - (R t) x w, written as the
      // expression apply(flange, t) computes it (the same operations, the same bits).
      const Frame& tool = model.tool();
      const Eigen::Vector3d arm = flange_.rotation * tool.origin;
      tool_.origin = flange_.origin + arm;
      tool_.rotation = flange_.rotation * tool.rotation;
      tool_jacobian_.template topRows<3>() = jacobian_.template topRows<3>();
      tool_jacobian_.template topRows<3>().noalias() += (-so3::skew(arm)).eval() * jacobian_.template bottomRows<3>();
      tool_jacobian_.template bottomRows<3>() = jacobian_.template bottomRows<3>();
    }
  }

  [[nodiscard]] int dof() const noexcept { return dof_; }
  [[nodiscard]] const Frame& link_frame(int j) const noexcept { return links_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] const Frame& flange() const noexcept { return flange_; }
  [[nodiscard]] const Frame& tool() const noexcept { return has_tool_ ? tool_ : flange_; }
  [[nodiscard]] const Jacobian& flange_jacobian() const noexcept { return jacobian_; }
  [[nodiscard]] const Jacobian& tool_jacobian() const noexcept { return has_tool_ ? tool_jacobian_ : jacobian_; }
  [[nodiscard]] const Eigen::Vector3d& joint_axis(int j) const noexcept { return axes_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] const Eigen::Vector3d& joint_origin(int j) const noexcept { return origins_[static_cast<std::size_t>(j)]; }
  [[nodiscard]] bool prismatic(int j) const noexcept { return ((prismatic_mask_ >> j) & 1u) != 0; }

  // Geometric Jacobian of a point rigidly attached to link `link` (given in cell
  // coordinates), rows [v; w]; columns past `link` are zero.
  void point_jacobian(int link, const Eigen::Vector3d& point, Jacobian& out) const noexcept {
    out.setZero();
    for (int j = 0; j <= link; ++j) write_column(j, point, out);
  }

 private:
  // Column j of the geometric Jacobian of `point`: [z x (point - o); z] for a revolute
  // joint, [z; 0] for a prismatic one. Written entry by entry: a cross-product temporary
  // costs a store-forwarding stall per column.
  void write_column(int j, const Eigen::Vector3d& point, Jacobian& out) const noexcept {
    const auto k = static_cast<std::size_t>(j);
    const Eigen::Vector3d& z = axes_[k];
    if (prismatic(j)) {
      out(0, j) = z.x();
      out(1, j) = z.y();
      out(2, j) = z.z();
      out(3, j) = out(4, j) = out(5, j) = 0.0;
      return;
    }
    const double dx = point.x() - origins_[k].x();
    const double dy = point.y() - origins_[k].y();
    const double dz = point.z() - origins_[k].z();
    out(0, j) = z.y() * dz - z.z() * dy;
    out(1, j) = z.z() * dx - z.x() * dz;
    out(2, j) = z.x() * dy - z.y() * dx;
    out(3, j) = z.x();
    out(4, j) = z.y();
    out(5, j) = z.z();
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

  static void rotate_about_joint_axis(const FoldedJoint& joint, double q, Eigen::Matrix3d& r) noexcept {
    const double c = std::cos(q);
    const double s = joint.sign * std::sin(q);
    switch (joint.kind) {
      case JointAxisKind::kX: turn_columns<1, 2>(c, s, r); return;
      case JointAxisKind::kY: turn_columns<2, 0>(c, s, r); return;
      case JointAxisKind::kZ: turn_columns<0, 1>(c, s, r); return;
      case JointAxisKind::kGeneral: r = r * so3::rotation_about(joint.axis, q); return;
    }
  }

  int dof_ = 0;
  bool has_tool_ = false;
  std::array<Frame, kMaxDof> links_{};
  std::array<Eigen::Vector3d, kMaxDof> axes_{};
  std::array<Eigen::Vector3d, kMaxDof> origins_{};
  std::uint32_t prismatic_mask_ = 0;  // bit j: joint j is prismatic (the model's)
  Frame flange_;
  Frame tool_;
  Jacobian jacobian_ = Jacobian::Zero();
  Jacobian tool_jacobian_ = Jacobian::Zero();
};

}  // namespace concerto
