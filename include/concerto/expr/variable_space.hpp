// The variable space of an application: its robots (joint groups) and feature-variable
// groups, fixed at compile time, and where each group's columns sit in the QP.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <type_traits>

#include "concerto/expr/columns.hpp"
#include "concerto/expr/result.hpp"

namespace concerto::expr {

// The joints of one robot: kDof joint positions (rad or m), with a kinematic chain.
template <int kId, int kDof>
struct JointGroup {
  static_assert(kId >= 0 && kId < kTimeBlockId, "group ids are in [0, kTimeBlockId)");
  static constexpr int id = kId;
  static constexpr int size = kDof;
  static constexpr bool kIsRobot = true;
  using BlockType = Block<kId, kDof>;
};

// kCount feature variables (auxiliary degrees of freedom of skills, e.g. a path
// coordinate), in the unit the skill declares.
template <int kId, int kCount>
struct FeatureGroup {
  static_assert(kId >= 0 && kId < kTimeBlockId, "group ids are in [0, kTimeBlockId)");
  static constexpr int id = kId;
  static constexpr int size = kCount;
  static constexpr bool kIsRobot = false;
  using BlockType = Block<kId, kCount>;
};

template <class G>
concept VariableGroup = requires {
  { G::id } -> std::convertible_to<int>;
  { G::size } -> std::convertible_to<int>;
  { G::kIsRobot } -> std::convertible_to<bool>;
  typename G::BlockType;
};

template <VariableGroup... Groups>
struct VariableSpace {
  static constexpr int kGroupCount = static_cast<int>(sizeof...(Groups));
  static constexpr int kSize = (0 + ... + Groups::size);
  static constexpr std::array<int, sizeof...(Groups)> kIds{Groups::id...};
  static constexpr std::array<int, sizeof...(Groups)> kSizes{Groups::size...};

  static constexpr bool unique_ids() noexcept {
    for (std::size_t i = 0; i < kIds.size(); ++i)
      for (std::size_t j = i + 1; j < kIds.size(); ++j)
        if (kIds[i] == kIds[j]) return false;
    return true;
  }
  static_assert(unique_ids(), "concerto: two variable groups of one space share an id");

  template <class G>
  static constexpr int index_of() noexcept {
    int index = 0, found = -1;
    ((std::is_same_v<G, Groups> ? (found = index, ++index) : ++index), ...);
    return found;
  }
  template <class G>
  static constexpr bool contains = index_of<G>() >= 0;

  // Where a group's values sit in the context's variable vector [all groups in order].
  template <class G>
  static constexpr int storage_offset() noexcept {
    constexpr int index = index_of<G>();
    int offset = 0;
    for (int i = 0; i < index; ++i) offset += kSizes[static_cast<std::size_t>(i)];
    return offset;
  }
};

// Where each group's columns sit in one QP: compile-time sizes, offsets set at
// configuration (a state change may move feature variables), so one expression type
// serves every layout. A group without a place (offset -1) has no QP column.
template <class Space>
class ColumnLayout {
 public:
  ColumnLayout() noexcept { offsets_.fill(-1); }

  template <class G>
  void place(int offset) noexcept {
    static_assert(Space::template contains<G>, "concerto: the group is not in this variable space");
    offsets_[static_cast<std::size_t>(Space::template index_of<G>())] = offset;
  }
  template <class G>
  [[nodiscard]] int offset() const noexcept {
    static_assert(Space::template contains<G>, "concerto: the group is not in this variable space");
    return offsets_[static_cast<std::size_t>(Space::template index_of<G>())];
  }
  [[nodiscard]] int offset_by_id(int id) const noexcept {
    for (std::size_t i = 0; i < Space::kIds.size(); ++i)
      if (Space::kIds[i] == id) return offsets_[i];
    return -1;
  }

  // Writes a result's Jacobian (time column excluded) into rows of a QP matrix `dst`
  // (kRows x n), adding into the columns of the groups the expression reads. Columns of
  // groups without a place are dropped. Real-time.
  template <class Kind, class Cols, class Dst>
  void add_jacobian(const Result<Kind, Cols>& r, Dst&& dst) const noexcept {
    for_each_block<Cols>([&](auto id, auto size) {
      constexpr int kId = decltype(id)::value;
      if constexpr (kId != kTimeBlockId) {
        const int column = offset_by_id(kId);
        if (column >= 0)
          dst.template middleCols<decltype(size)::value>(column) +=
              r.jacobian.template middleCols<decltype(size)::value>(Cols::offset_of(kId));
      }
    });
  }

 private:
  std::array<int, static_cast<std::size_t>(Space::kGroupCount)> offsets_{};
};

}  // namespace concerto::expr
