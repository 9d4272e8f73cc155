// A peers coupling between two regions: while region kA is in state TagA and region kB in
// TagB, each one's progress is pulled toward the other's (skill::Peers across regions).
#pragma once

#include <type_traits>

#include "concerto/skill/skill_concept.hpp"

namespace concerto::fsm {

// In place of each state's progress rows: J_si x = ds_i + K (s_j - s_i), ds_i its own
// nominal rate, weighted as its progress times its region's factor. The gap decays with
// time constant 1 / (2 K); both adapt when one is held back. Both states of Type I.
template <int kA, class TagA, int kB, class TagB>
struct PeersCoupling {
  static_assert(kA != kB, "concerto: a coupling joins states of two different regions");
  static constexpr int kRows = 2;  // one tracking row per peer
  static constexpr const char* kName = "peers";

  double gain = 1.0;  // K, 1/s

  template <class M>
  [[nodiscard]] static bool replaces(const M& m, int region) noexcept {
    return (region == kA || region == kB) && active(m);
  }
  template <class M>
  [[nodiscard]] static bool active(const M& m) noexcept {
    return m.template region<kA>().template is_active<TagA>() && m.template region<kB>().template is_active<TagB>();
  }
  template <class M>
  static constexpr bool names_existing_states = M::template state_exists<kA, TagA> && M::template state_exists<kB, TagB>;

  template <class M, class Context, class Writer>
  [[nodiscard]] bool write_progress(M& m, int region, const Context& ctx, Writer& writer) const noexcept {
    auto& ra = m.template region<kA>();
    auto& rb = m.template region<kB>();
    auto& a = ra.template skill<TagA>();
    auto& b = rb.template skill<TagB>();
    static_assert(skill::is_type_i<std::remove_cvref_t<decltype(a)>> && skill::is_type_i<std::remove_cvref_t<decltype(b)>>,
                  "concerto: a peers coupling joins two states of Type I");
    if (region == kA)
      return a.write_progress_tracking(ctx, writer, b.progress(), a.nominal_progress_rate(), gain,
                                       ra.factors.progress * a.weights.progress);
    return b.write_progress_tracking(ctx, writer, a.progress(), b.nominal_progress_rate(), gain,
                                     rb.factors.progress * b.weights.progress);
  }
};

}  // namespace concerto::fsm
