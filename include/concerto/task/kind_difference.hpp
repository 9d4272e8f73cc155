// The error a constraint drives to zero, from an expression's value to its target, in the
// kind's derivative coordinates (so a gain times it is a velocity the Jacobian rows match).
#pragma once

#include <Eigen/Core>

#include "concerto/expr/kinds.hpp"
#include "concerto/core/so3.hpp"

namespace concerto::task {

template <class K>
using KindRows = Eigen::Matrix<double, K::kRows, 1>;

// target - value for scalars and vectors; log(R_target R_value') for rotations (the
// rotation vector that takes the value to the target, base coordinates, rad); for frames
// [p_target - p_value (m); log(R_target R_value') (rad)], the twist coordinates of kinds.hpp.
template <class K>
[[nodiscard]] KindRows<K> kind_difference(const typename K::Value& target, const typename K::Value& value) noexcept {
  KindRows<K> d;
  if constexpr (expr::is_scalar_kind<K>) {
    d(0) = target - value;
  } else if constexpr (expr::is_vector_kind<K>) {
    d = target - value;
  } else if constexpr (expr::is_rotation_kind<K>) {
    d = so3::log(target * value.transpose());
  } else {
    d << target.origin - value.origin, so3::log(target.rotation * value.rotation.transpose());
  }
  return d;
}

// Entry i of a value of a scalar or vector kind.
template <class K>
[[nodiscard]] double kind_entry(const typename K::Value& value, int i) noexcept {
  if constexpr (expr::is_scalar_kind<K>) {
    return value;
  } else {
    return value[i];
  }
}

}  // namespace concerto::task
