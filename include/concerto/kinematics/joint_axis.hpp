// A joint axis as a chain table writes it (a direction of any length) turned into the unit
// vector the kinematics uses, without overflow or underflow, or refused: one rule for every reader.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace concerto {

// A moving joint's axis shorter than this is refused as zero: the axis is a direction
// (unitless; URDF writes unit vectors), and one this short is a zero written with
// rounding noise, or a denormal, not a direction anyone meant.
inline constexpr double kMinJointAxisLength = 1e-12;

enum class JointAxisStatus : std::uint8_t {
  kOk,
  kNotFinite,  // a component is NaN or infinite
  kTooShort,   // shorter than kMinJointAxisLength: zero, rounding noise or denormal
};

[[nodiscard]] constexpr const char* to_string(JointAxisStatus s) noexcept {
  switch (s) {
    case JointAxisStatus::kOk: return "ok";
    case JointAxisStatus::kNotFinite: return "the axis holds a NaN or an infinity";
    case JointAxisStatus::kTooShort: return "the axis is shorter than 1e-12 (zero)";
  }
  return "unknown";
}
static_assert(kMinJointAxisLength == 1e-12, "to_string(JointAxisStatus::kTooShort) and ChainStatus::kBadAxis quote it");

// The unit vector along `axis` into `unit` (left unchanged unless kOk). The plain
// `v / v.norm()` squares the components: above about 1.3e154 the sum overflows to inf and
// the quotient is zero; below about 1.5e-154 it underflows. Dividing first by the largest
// magnitude m puts every component in [-1, 1] with one of them exactly +-1, so the norm of
// the scaled vector lies in [1, sqrt 3] for any finite axis, and the length m * that norm
// is only compared with kMinJointAxisLength (an overflow to inf there is harmless). A
// principal axis written at any length, (c, 0, 0), gives exactly (+-1, 0, 0). Not RT
// (configuration), though it allocates nothing and cannot fail other than by its status.
[[nodiscard]] inline JointAxisStatus unit_joint_axis(const std::array<double, 3>& axis,
                                                     Eigen::Vector3d& unit) noexcept {
  double largest = 0.0;
  for (const double c : axis) {
    if (!std::isfinite(c)) return JointAxisStatus::kNotFinite;
    largest = std::fmax(largest, std::fabs(c));
  }
  if (largest == 0.0) return JointAxisStatus::kTooShort;
  const Eigen::Vector3d scaled(axis[0] / largest, axis[1] / largest, axis[2] / largest);
  const double scaled_norm = scaled.norm();
  if (largest * scaled_norm < kMinJointAxisLength) return JointAxisStatus::kTooShort;
  unit = scaled / scaled_norm;
  return JointAxisStatus::kOk;
}

}  // namespace concerto
