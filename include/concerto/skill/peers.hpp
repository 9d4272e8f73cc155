// The peers composition: two Type I skills synchronize their progress as a consensus of two
// agents, each keeping its own feed-forward and pulled toward the other.
#pragma once

#include "concerto/skill/skill_pair.hpp"

namespace concerto::skill {

// On each skill i: e = s_i, e_d = s_j with its own feed-forward ds_i (its nominal rate):
// J_si x = ds_i + K (s_j - s_i). These rows replace both skills' progress rows; the gap
// s_1 - s_2 decays with time constant 1 / (2 K), and both adapt when one is held back.
// The composite is Type I, its progress the mean.
template <class First, class Second>
struct Peers : SkillPair<First, Second> {
  static_assert(is_type_i<First> && is_type_i<Second>, "concerto: peers couples two skills of Type I");
  static constexpr SkillType kType = SkillType::kI;
  static constexpr int kRows = First::kRows + Second::kRows + 2;

  double gain = 1.0;  // K, 1/s

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return this->write_both_task_rows(ctx, writer, factors);
  }
  // The coupling rows are this composite's progress rows (an enclosing composition may
  // replace them by its own tracking of the mean).
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(this->weights, factors);
    auto& a = this->first;
    auto& b = this->second;
    const double s1 = a.progress();
    const double s2 = b.progress();
    return a.write_progress_tracking(ctx, writer, s2, a.nominal_progress_rate(), gain, f.progress * a.weights.progress) &&
           b.write_progress_tracking(ctx, writer, s1, b.nominal_progress_rate(), gain, f.progress * b.weights.progress);
  }
  // Both skills track the target (the mean then follows it).
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept {
    return this->first.write_progress_tracking(ctx, writer, target, target_rate, k, weight) &&
           this->second.write_progress_tracking(ctx, writer, target, target_rate, k, weight);
  }
  [[nodiscard]] double progress() const noexcept { return 0.5 * (this->first.progress() + this->second.progress()); }
  [[nodiscard]] double progress_rate() const noexcept {
    return 0.5 * (this->first.progress_rate() + this->second.progress_rate());
  }
  [[nodiscard]] double nominal_progress_rate() const noexcept {
    return 0.5 * (this->first.nominal_progress_rate() + this->second.nominal_progress_rate());
  }
};

// Its skills are checked against the protocol before it is instantiated (skill_protocol.hpp).
template <class First, class Second>
struct ComposedOf<Peers<First, Second>> {
  using type = SkillList<First, Second>;
};

template <class First, class Second>
[[nodiscard]] Peers<First, Second> peers(const First& first, const Second& second, double gain) noexcept {
  return {{first, second}, gain};
}

}  // namespace concerto::skill
