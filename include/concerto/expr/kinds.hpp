// The kinds of value an expression can have (scalar, N-vector, rotation, frame): their
// value type and how many derivative rows one of them contributes to a Jacobian.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "concerto/core/frame.hpp"

namespace concerto::expr {

// Derivative rows per kind: a scalar 1, an N-vector N, a rotation 3 (its angular
// velocity, base coordinates), a frame 6 (the twist [v; w] of its origin, base coordinates).
struct Scalar {
  using Value = double;
  static constexpr int kRows = 1;
  static constexpr const char* kName = "scalar";
};
template <int kN>
struct Vector {
  static_assert(kN > 0, "a vector has at least one entry");
  using Value = Eigen::Matrix<double, kN, 1>;
  static constexpr int kRows = kN;
  static constexpr int size = kN;
  static constexpr const char* kName = "vector";
};
using Vector3 = Vector<3>;
using Vector6 = Vector<6>;
struct Rotation {
  using Value = Eigen::Matrix3d;
  static constexpr int kRows = 3;
  static constexpr const char* kName = "rotation";
};
struct FrameKind {
  using Value = Frame;
  static constexpr int kRows = 6;
  static constexpr const char* kName = "frame";
};

template <class K>
inline constexpr bool is_vector_kind = false;
template <int kN>
inline constexpr bool is_vector_kind<Vector<kN>> = true;

template <class K>
inline constexpr bool is_scalar_kind = std::is_same_v<K, Scalar>;
template <class K>
inline constexpr bool is_rotation_kind = std::is_same_v<K, Rotation>;
template <class K>
inline constexpr bool is_frame_kind = std::is_same_v<K, FrameKind>;

}  // namespace concerto::expr
