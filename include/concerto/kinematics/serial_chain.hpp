// A serial kinematic chain as plain data: the segments of a URDF joint table (revolute,
// prismatic, fixed) with their limits; any robot is a constexpr value of this type.
#pragma once

#include <array>
#include <cstdint>

namespace concerto {

enum class JointType : std::uint8_t { kRevolute, kPrismatic, kFixed };

// One row of a chain table. URDF convention: the child frame relative to the parent is
// T(q) = Trans(xyz) * Rz(yaw) Ry(pitch) Rx(roll) * Motion(axis, q), where Motion is a
// rotation about `axis` (revolute) or a translation along it (prismatic). Lengths in m,
// angles in rad, velocity limit in rad/s or m/s. Limits of a fixed segment are unused.
struct ChainSegment {
  JointType type = JointType::kFixed;
  std::array<double, 3> xyz{};
  std::array<double, 3> rpy{};
  std::array<double, 3> axis{1.0, 0.0, 0.0};
  double lower = 0.0;
  double upper = 0.0;
  double velocity = 0.0;
};

// A chain of at most kMaxSegments segments from the robot base to the flange (the frame
// of the last segment's child). Fixed segments anywhere are allowed; the moving ones
// define the joint order.
template <int kMaxSegments>
struct SerialChain {
  static_assert(kMaxSegments > 0, "a chain has at least one segment");
  static constexpr int kCapacity = kMaxSegments;

  std::array<ChainSegment, kMaxSegments> segments{};
  int segment_count = 0;

  [[nodiscard]] constexpr int joint_count() const noexcept {
    int n = 0;
    for (int i = 0; i < segment_count; ++i) n += segments[i].type != JointType::kFixed ? 1 : 0;
    return n;
  }
  // The moving segment that is joint j (0-based), or nullptr past the last joint.
  [[nodiscard]] constexpr const ChainSegment* joint(int j) const noexcept {
    for (int i = 0; i < segment_count; ++i) {
      if (segments[i].type == JointType::kFixed) continue;
      if (j-- == 0) return &segments[i];
    }
    return nullptr;
  }
};

}  // namespace concerto
