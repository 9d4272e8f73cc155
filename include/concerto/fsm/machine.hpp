// A compile-time state machine of parallel regions (one per robot), couplings between
// states of different regions, and skills active throughout (collision avoidance between
// the robots): the rows of one cycle, its step and its transitions, with no heap.
#pragma once

#include <cstddef>
#include <cstdint>
#include <tuple>
#include <utility>

#include "concerto/fsm/region.hpp"
#include "concerto/skill/skill_protocol.hpp"
#include "concerto/skill/skill_type.hpp"

namespace concerto::fsm {

template <class... R>
struct Regions {};
template <class... C>
struct Couplings {};
// Skills active in every state of every region (Type III: collision avoidance, joint
// limits of their own); written before the regions', with their own weights.
template <class... A>
struct Always {};

template <class RegionList, class CouplingList = Couplings<>, class AlwaysList = Always<>>
class Machine;

namespace detail {

template <class Region>
struct RegionSkills;
template <class Initial, class... Tag, class... Skill, class... Entry, class Table>
struct RegionSkills<Region<Initial, StateList<State<Tag, Skill, Entry>...>, Table>> {
  using type = skill::SkillList<Skill...>;
};

}  // namespace detail

// Every skill of machine M (the always-active ones, then each region's states'), each after
// the skills it is composed of, read from M's template arguments without instantiating M, a
// region, a state or a composition: the list skill::ProtocolOfEach checks first, so that a
// skill missing a member of the protocol is reported before anything that uses it.
template <class M>
struct MachineSkills {
  using type = skill::SkillList<>;  // not an fsm::Machine: its own instantiation checks it
};
template <class... R, class... C, class... A>
struct MachineSkills<Machine<Regions<R...>, Couplings<C...>, Always<A...>>> {
  using type = skill::ComponentsFirst<skill::SkillList<A...>, typename detail::RegionSkills<R>::type...>;
};

// kRows, the QP capacity it needs, is computed at compile time: each region's largest
// state, plus every coupling's rows, plus the always-active skills' (DESIGN.md section 3);
// the controller checks it against its QP by static_assert.
// Rows of one cycle, in order: the always-active skills', then per region its active
// state's task rows and its progress rows (or, while a coupling replaces them, the
// coupling's row). Each region's rows form an identity block whose id changes exactly when
// the region's state does (TaskRowWriter::begin_identity_block), so a state change resets
// only the changed region's share of the solver's working set.
template <class... R, class... C, class... A>
class Machine<Regions<R...>, Couplings<C...>, Always<A...>> {
  // First, before a region, a state or a composition is instantiated.
  static_assert(skill::ProtocolOfEach<typename MachineSkills<Machine>::type>::value);
  static_assert(sizeof...(R) > 0, "concerto: a state machine has at least one region");
  static_assert(sizeof...(R) < 64, "concerto: at most 63 regions");

 public:
  using Self = Machine<Regions<R...>, Couplings<C...>, Always<A...>>;
  static constexpr int kRegions = static_cast<int>(sizeof...(R));
  static constexpr int kRows = (0 + ... + R::kMaxRows) + (0 + ... + C::kRows) + (0 + ... + A::kRows);
  // Every skill the machine can run: the always-active ones, then each region's states'.
  using SkillTypes = decltype(std::tuple_cat(std::declval<std::tuple<A...>>(), std::declval<typename R::SkillTypes>()...));

  template <int kRegion, class Tag>
  static constexpr bool state_exists = [] {
    if constexpr (kRegion >= 0 && kRegion < kRegions)
      return std::tuple_element_t<static_cast<std::size_t>(kRegion), std::tuple<R...>>::template index_of<Tag> >= 0;
    else
      return false;
  }();

 private:
  static_assert((C::template names_existing_states<Self> && ...),
                "concerto: a coupling names a region or a state that does not exist");

 public:
  Machine() = default;
  explicit Machine(const A&... always) noexcept
    requires(sizeof...(A) > 0)
      : always_(always...) {}

  template <int kRegion>
  [[nodiscard]] auto& region() noexcept {
    return std::get<static_cast<std::size_t>(kRegion)>(regions_);
  }
  template <int kRegion>
  [[nodiscard]] const auto& region() const noexcept {
    return std::get<static_cast<std::size_t>(kRegion)>(regions_);
  }
  template <int kCoupling>
  [[nodiscard]] auto& coupling() noexcept {
    return std::get<static_cast<std::size_t>(kCoupling)>(couplings_);
  }
  template <int kIndex>
  [[nodiscard]] auto& always() noexcept {
    return std::get<static_cast<std::size_t>(kIndex)>(always_);
  }
  template <int kIndex>
  [[nodiscard]] const auto& always() const noexcept {
    return std::get<static_cast<std::size_t>(kIndex)>(always_);
  }

  // The active state's name of region r (0 <= r < kRegions), and its entry count.
  [[nodiscard]] const char* active_name(int r) const noexcept {
    const char* name = "";
    for_each_region([&]<int I>(const auto& region) {
      if (I == r) name = region.active_name();
    });
    return name;
  }
  [[nodiscard]] int active_state(int r) const noexcept {
    int state = -1;
    for_each_region([&]<int I>(const auto& region) {
      if (I == r) state = region.active();
    });
    return state;
  }
  // The name of the event that changed region r's state in the last dispatch ("" if none).
  [[nodiscard]] const char* fired_event(int r) const noexcept {
    const char* name = "";
    for_each_region([&]<int I>(const auto& region) {
      if (I == r) name = region.fired_event();
    });
    return name;
  }
  // Coupling c is active (both of its states are).
  [[nodiscard]] bool coupling_active(int c) const noexcept {
    bool result = false;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((static_cast<int>(I) == c ? (result = C::active(*this), 0) : 0), ...);
    }(std::index_sequence_for<C...>{});
    return result;
  }

  // Calls f(skill) on every skill the machine can run (SkillTypes' order: the always-active
  // ones, then each region's states'), active or not: for configuration checks.
  template <class F>
  void for_each_skill(F&& f) const noexcept {
    std::apply([&](const auto&... a) { (f(a), ...); }, always_);
    std::apply([&](const auto&... r) { (r.for_each_skill(f), ...); }, regions_);
  }

  // Activates the always-active skills and enters every region's initial state.
  template <class Context, class Io>
  void start(Context& ctx, Io& io) noexcept {
    std::apply([&](auto&... a) { (a.activate(ctx), ...); }, always_);
    std::apply([&](auto&... r) { (r.start(ctx, io), ...); }, regions_);
  }

  // This cycle's rows. on_block(name, first_row, end_row) is told each block written: the
  // always-active skills (named "always"), each region's active state (named after it),
  // and each active coupling's rows inside its slave's block are reported with it.
  template <class Context, class Writer, class OnBlock>
  [[nodiscard]] bool write_rows(const Context& ctx, Writer& writer, OnBlock&& on_block) noexcept {
    bool ok = true;
    writer.begin_identity_block(kAlwaysIdBase);
    const int always_first = writer.rows_written();
    std::apply([&](auto&... a) { ok = ((ok && a.write_task_rows(ctx, writer, skill::SkillWeights{})) && ...); }, always_);
    if (sizeof...(A) > 0) on_block("always", always_first, writer.rows_written());
    for_each_region_mutable([&]<int I>(auto& region) {
      if (!ok) return;
      writer.begin_identity_block(identity_base(I, region.entries()));
      const int first = writer.rows_written();
      const skill::SkillWeights factors = region.factors;
      ok = region.visit_active([&](auto& s) { return s.write_task_rows(ctx, writer, factors); });
      if (!ok) return;
      int coupled = -1;
      [&]<std::size_t... K>(std::index_sequence<K...>) {
        ((coupled < 0 && C::replaces(*this, I) ? (coupled = static_cast<int>(K)) : 0), ...);
      }(std::index_sequence_for<C...>{});
      if (coupled >= 0) {
        [&]<std::size_t... K>(std::index_sequence<K...>) {
          ((static_cast<int>(K) == coupled ? (ok = std::get<K>(couplings_).write_progress(*this, I, ctx, writer), 0) : 0),
           ...);
        }(std::index_sequence_for<C...>{});
      } else {
        ok = region.visit_active([&](auto& s) { return s.write_progress_rows(ctx, writer, factors); });
      }
      on_block(region.active_name(), first, writer.rows_written());
    });
    return ok && !writer.overflowed();
  }

  // After the solve (feature variables integrated): every active skill's step.
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    std::apply([&](auto&... a) { (a.step(ctx, dt), ...); }, always_);
    std::apply([&](auto&... r) { (r.step(ctx, dt), ...); }, regions_);
  }

  // Evaluates every region's table; bit r of the result is set when region r changed state.
  // Regions are dispatched in order, each seeing the others' states as they are when its
  // turn comes.
  template <class Context, class Io>
  std::uint64_t dispatch(Context& ctx, Io& io, std::uint32_t faults) noexcept {
    std::uint64_t changed = 0;
    for_each_region_mutable([&]<int I>(auto& region) {
      if (region.dispatch(*this, ctx, io, faults)) changed |= std::uint64_t{1} << I;
    });
    return changed;
  }

 private:
  // Ids below 2^20 are left to rows written outside the machine (their index); region r's
  // block is (r + 1) 2^20 + (entries mod 256) 2^12: up to 4096 rows per state.
  static constexpr std::uint32_t kAlwaysIdBase = std::uint32_t{64} << 20;
  [[nodiscard]] static constexpr std::uint32_t identity_base(int region, std::uint32_t entries) noexcept {
    return (static_cast<std::uint32_t>(region + 1) << 20) | ((entries & 0xFFu) << 12);
  }

  template <class F>
  void for_each_region(F&& f) const noexcept {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f.template operator()<static_cast<int>(I)>(std::get<I>(regions_)), ...);
    }(std::index_sequence_for<R...>{});
  }
  template <class F>
  void for_each_region_mutable(F&& f) noexcept {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      (f.template operator()<static_cast<int>(I)>(std::get<I>(regions_)), ...);
    }(std::index_sequence_for<R...>{});
  }

  std::tuple<R...> regions_{};
  std::tuple<C...> couplings_{};
  std::tuple<A...> always_;
};

}  // namespace concerto::fsm
