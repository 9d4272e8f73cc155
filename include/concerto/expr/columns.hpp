// Compile-time column sets: which variable groups (a robot's joints, a skill's feature
// variables, time) an expression depends on, so its Jacobian holds only those columns.
#pragma once

#include <array>
#include <cstddef>
#include <utility>

namespace concerto::expr {

// A group of kSize consecutive variables with a unique id. Ids order the columns of
// every Jacobian; their place in the QP is an offset set at configuration.
template <int kId, int kSize>
struct Block {
  static_assert(kId >= 0, "block ids are non-negative");
  static_assert(kSize > 0, "a block holds at least one variable");
  static constexpr int id = kId;
  static constexpr int size = kSize;
};

// Time is a block of its own, after every variable group: the last Jacobian column of an
// expression that depends on time is its partial time derivative.
inline constexpr int kTimeBlockId = 1 << 20;
using TimeBlock = Block<kTimeBlockId, 1>;

// An ordered set of blocks (strictly increasing ids).
template <class... Blocks>
struct Columns {
  static constexpr int kBlockCount = static_cast<int>(sizeof...(Blocks));
  static constexpr int kSize = (0 + ... + Blocks::size);
  static constexpr std::array<int, sizeof...(Blocks)> kIds{Blocks::id...};
  static constexpr std::array<int, sizeof...(Blocks)> kSizes{Blocks::size...};

  static constexpr bool contains(int id) noexcept {
    for (int i : kIds)
      if (i == id) return true;
    return false;
  }
  // Column where block `id` starts; -1 when absent.
  static constexpr int offset_of(int id) noexcept {
    int offset = 0;
    for (std::size_t i = 0; i < kIds.size(); ++i) {
      if (kIds[i] == id) return offset;
      offset += kSizes[i];
    }
    return -1;
  }
  static constexpr bool has_time = contains(kTimeBlockId);
  // Columns of [q; chi_f] (without the time column).
  static constexpr int kVariableSize = kSize - (has_time ? 1 : 0);

  static constexpr bool well_formed() noexcept {
    for (std::size_t i = 1; i < kIds.size(); ++i)
      if (kIds[i - 1] >= kIds[i]) return false;
    return true;
  }
  static_assert(well_formed(), "concerto: a column set needs strictly increasing block ids (duplicate group id?)");
};

using NoColumns = Columns<>;

namespace detail {

template <class A, class B>
struct Merge;

template <class... As, class... Bs>
struct Merge<Columns<As...>, Columns<Bs...>> {
  static constexpr std::size_t kMax = sizeof...(As) + sizeof...(Bs);
  struct Table {
    std::array<int, kMax> ids{};
    std::array<int, kMax> sizes{};
    std::size_t count = 0;
    bool consistent = true;  // one id never comes with two sizes
  };
  static constexpr Table table() noexcept {
    constexpr std::array<int, sizeof...(As)> ai{As::id...}, as{As::size...};
    constexpr std::array<int, sizeof...(Bs)> bi{Bs::id...}, bs{Bs::size...};
    Table t;
    std::size_t i = 0, j = 0;
    while (i < ai.size() || j < bi.size()) {
      if (j == bi.size() || (i < ai.size() && ai[i] < bi[j])) {
        t.ids[t.count] = ai[i];
        t.sizes[t.count++] = as[i++];
      } else if (i == ai.size() || bi[j] < ai[i]) {
        t.ids[t.count] = bi[j];
        t.sizes[t.count++] = bs[j++];
      } else {
        if (as[i] != bs[j]) t.consistent = false;
        t.ids[t.count] = ai[i];
        t.sizes[t.count++] = as[i];
        ++i;
        ++j;
      }
    }
    return t;
  }
  static constexpr Table kTable = table();
  static_assert(kTable.consistent, "concerto: one variable group id is used with two different sizes");

  template <std::size_t... I>
  static auto make(std::index_sequence<I...>) -> Columns<Block<kTable.ids[I], kTable.sizes[I]>...>;
  using type = decltype(make(std::make_index_sequence<kTable.count>{}));
};

}  // namespace detail

// The union of two column sets, ordered by id.
template <class A, class B>
using Union = typename detail::Merge<A, B>::type;

template <class A, class B, class... Rest>
struct UnionOfAll {
  using type = typename UnionOfAll<Union<A, B>, Rest...>::type;
};
template <class A, class B>
struct UnionOfAll<A, B> {
  using type = Union<A, B>;
};

// Calls f(std::integral_constant<int, id>, std::integral_constant<int, size>) for every
// block of a column set, at compile time.
template <class Cols, class F>
constexpr void for_each_block(F&& f) {
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (f(std::integral_constant<int, Cols::kIds[I]>{}, std::integral_constant<int, Cols::kSizes[I]>{}), ...);
  }(std::make_index_sequence<static_cast<std::size_t>(Cols::kBlockCount)>{});
}

}  // namespace concerto::expr
