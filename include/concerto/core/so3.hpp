// Rotation-group helpers used by the kinematics and the expression nodes: skew matrices,
// the exponential and logarithm maps and the left Jacobian of SO(3) with its inverse.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace concerto::so3 {

// [v]x, so that skew(a) * b == a.cross(b).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) noexcept {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

// Rotation by angle (rad) about a unit axis (Rodrigues' formula).
inline Eigen::Matrix3d rotation_about(const Eigen::Vector3d& unit_axis, double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  const double t = 1.0 - c;
  const double x = unit_axis.x(), y = unit_axis.y(), z = unit_axis.z();
  Eigen::Matrix3d r;
  r << t * x * x + c, t * x * y - s * z, t * x * z + s * y,  //
      t * x * y + s * z, t * y * y + c, t * y * z - s * x,   //
      t * x * z - s * y, t * y * z + s * x, t * z * z + c;
  return r;
}

// Coefficients a = sin(t)/t, b = (1 - cos t)/t^2, c = (t - sin t)/t^3 of the exponential
// map and its left Jacobian. Below t = 1e-2 by Taylor series (the first omitted term is
// below 1e-18 relative there); above, b from the half angle, 2 sin^2(t/2) / t^2, which
// has no cancellation, and c from its closed form (cancellation costs at most 1e-11
// relative, and c is multiplied by t^2 wherever it is used).
struct ExpCoefficients {
  double a, b, c;
};
inline ExpCoefficients exp_coefficients(double theta) noexcept {
  const double t2 = theta * theta;
  if (theta < 1e-2) {
    return {1.0 - t2 / 6.0 * (1.0 - t2 / 20.0 * (1.0 - t2 / 42.0)),
            0.5 - t2 / 24.0 * (1.0 - t2 / 30.0 * (1.0 - t2 / 56.0)),
            1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))};
  }
  const double s = std::sin(theta);
  const double h = std::sin(0.5 * theta);
  return {s / theta, 2.0 * h * h / t2, (theta - s) / (t2 * theta)};
}

// exp([phi]x): the rotation by |phi| about phi / |phi|.
inline Eigen::Matrix3d exp(const Eigen::Vector3d& phi) noexcept {
  const ExpCoefficients k = exp_coefficients(phi.norm());
  const Eigen::Matrix3d w = skew(phi);
  return Eigen::Matrix3d::Identity() + k.a * w + k.b * w * w;
}

// Left Jacobian J_l(phi): the angular velocity (base coordinates) of exp([phi]x) is
// J_l(phi) * dphi/dt.
inline Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi) noexcept {
  const ExpCoefficients k = exp_coefficients(phi.norm());
  const Eigen::Matrix3d w = skew(phi);
  return Eigen::Matrix3d::Identity() + k.b * w + k.c * w * w;
}

// log(R): the rotation vector phi with |phi| in [0, pi] and exp([phi]x) == R. Near a half
// turn the axis is taken from the symmetric part of R, where the skew part has lost it.
inline Eigen::Vector3d log(const Eigen::Matrix3d& r) noexcept {
  const Eigen::Vector3d w(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));  // 2 sin(t) axis
  const double sin2 = w.norm();                                                     // 2 sin(t)
  const double cos2 = r.trace() - 1.0;                                              // 2 cos(t)
  const double theta = std::atan2(sin2, cos2);
  if (cos2 > -1.99) {  // theta below about 174 degrees: the skew part is well conditioned
    const double scale = theta < 1e-3 ? 0.5 / (1.0 - theta * theta / 6.0 + theta * theta * theta * theta / 120.0)
                                      : theta / sin2;
    return scale * w;
  }
  // R = I + sin(t) [a]x + (1 - cos t) a a': take a from the largest diagonal of a a'.
  const Eigen::Matrix3d aat = (0.5 * (r + r.transpose()) - std::cos(theta) * Eigen::Matrix3d::Identity()) /
                              (1.0 - std::cos(theta));
  int k = 0;
  aat.diagonal().maxCoeff(&k);
  Eigen::Vector3d axis = aat.col(k) / std::sqrt(aat(k, k));
  if (axis.dot(w) < 0.0) axis = -axis;  // the skew part still holds the sign of the axis
  return theta * axis;
}

// Inverse of the left Jacobian: d log(R)/dt = J_l^-1(phi) * omega, omega in base coordinates.
// Singular at |phi| = pi, where log is not differentiable.
inline Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& phi) noexcept {
  const double theta = phi.norm();
  const Eigen::Matrix3d w = skew(phi);
  // d = (1 - (t/2) cot(t/2)) / t^2; its series below t = 1e-2 (first omitted term below
  // 1e-17 relative), the half-angle closed form above.
  double d;
  const double t2 = theta * theta;
  if (theta < 1e-2) {
    d = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;
  } else {
    const double half = 0.5 * theta;
    d = (1.0 - half * std::cos(half) / std::sin(half)) / t2;
  }
  return Eigen::Matrix3d::Identity() - 0.5 * w + d * w * w;
}

}  // namespace concerto::so3
