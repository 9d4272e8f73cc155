// A rigid transform (rotation and origin) as the value of frame expressions and link
// frames: the pose of a child frame in a parent frame, lengths in m.
#pragma once

#include <Eigen/Core>

namespace concerto {

struct Frame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns: child axes in parent coordinates
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();        // child origin in parent coordinates

  [[nodiscard]] static Frame identity() noexcept { return {}; }

  // Composition: (this * other) maps other's child coordinates to this frame's parent.
  [[nodiscard]] Frame operator*(const Frame& other) const noexcept {
    return {rotation * other.rotation, origin + rotation * other.origin};
  }
  [[nodiscard]] Frame inverse() const noexcept {
    const Eigen::Matrix3d rt = rotation.transpose();
    return {rt, -(rt * origin)};
  }
  // A point given in child coordinates, returned in parent coordinates.
  [[nodiscard]] Eigen::Vector3d apply(const Eigen::Vector3d& point) const noexcept { return origin + rotation * point; }
};

// A frame that configuration may accept as a pose: finite, its rotation orthonormal within
// 1e-9 (the largest entry of R'R - I) and proper (determinant +1, no reflection).
[[nodiscard]] inline bool is_rigid_transform(const Frame& f) noexcept {
  if (!f.rotation.allFinite() || !f.origin.allFinite()) return false;
  const double off = (f.rotation.transpose() * f.rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  return off <= 1e-9 && f.rotation.determinant() > 0.0;
}

}  // namespace concerto
