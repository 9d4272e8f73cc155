// Values that change at run time without recompiling but are not QP variables: input
// signals (sensor slots such as a measured wrench) and runtime parameters (set by the
// application). Both read consecutive doubles of the context; their Jacobian is zero.
#pragma once

#include "concerto/expr/expression.hpp"

namespace concerto::expr {

// Slot width of a kind, in doubles: scalar 1, N-vector N, rotation 9 (column-major),
// frame 12 (rotation column-major, then origin).
template <class K>
inline constexpr int kSlotWidth = K::kRows;
template <>
inline constexpr int kSlotWidth<Rotation> = 9;
template <>
inline constexpr int kSlotWidth<FrameKind> = 12;

template <class K>
[[nodiscard]] typename K::Value load_slot(const double* slot) noexcept {
  if constexpr (is_scalar_kind<K>) {
    return slot[0];
  } else if constexpr (is_vector_kind<K>) {
    return Eigen::Map<const typename K::Value>(slot);
  } else if constexpr (is_rotation_kind<K>) {
    return Eigen::Map<const Eigen::Matrix3d>(slot);
  } else {
    return Frame{Eigen::Map<const Eigen::Matrix3d>(slot), Eigen::Map<const Eigen::Vector3d>(slot + 9)};
  }
}
template <class K>
void store_slot(const typename K::Value& v, double* slot) noexcept {
  if constexpr (is_scalar_kind<K>) {
    slot[0] = v;
  } else if constexpr (is_vector_kind<K>) {
    Eigen::Map<typename K::Value>{slot} = v;
  } else if constexpr (is_rotation_kind<K>) {
    Eigen::Map<Eigen::Matrix3d>{slot} = v;
  } else {
    Eigen::Map<Eigen::Matrix3d>{slot} = v.rotation;
    Eigen::Map<Eigen::Vector3d>{slot + 9} = v.origin;
  }
}

enum class SlotSource { kInput, kParameter };

// A value of kind K stored at doubles [kOffset, kOffset + kSlotWidth<K>) of the context's
// inputs or parameters; the slot is checked against the context's capacity at compile time.
template <class K, int kOffset, SlotSource kSource>
struct Slot {
  static_assert(kOffset >= 0, "slot offsets are non-negative");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = K;
  using Cols = NoColumns;
  static constexpr int kWidth = kSlotWidth<K>;

  template <class Context>
  [[nodiscard]] Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    if constexpr (kSource == SlotSource::kInput) {
      static_assert(kOffset + kWidth <= Context::kInputs, "concerto: input slot beyond the context's input capacity");
      return {load_slot<K>(ctx.inputs() + kOffset), {}};
    } else {
      static_assert(kOffset + kWidth <= Context::kParameters,
                    "concerto: parameter slot beyond the context's parameter capacity");
      return {load_slot<K>(ctx.parameters() + kOffset), {}};
    }
  }
};

template <class K, int kOffset>
using Input = Slot<K, kOffset, SlotSource::kInput>;
template <class K, int kOffset>
using Parameter = Slot<K, kOffset, SlotSource::kParameter>;

template <class K, int kOffset>
[[nodiscard]] constexpr Input<K, kOffset> input() noexcept {
  return {};
}
template <class K, int kOffset>
[[nodiscard]] constexpr Parameter<K, kOffset> parameter() noexcept {
  return {};
}

}  // namespace concerto::expr
