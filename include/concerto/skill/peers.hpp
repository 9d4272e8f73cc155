// The peers composition: two Type I skills synchronize their progress as a consensus of two
// agents, each keeping its own feed-forward and pulled toward the other.
#pragma once

#include "concerto/skill/skill_concept.hpp"

namespace concerto::skill {

// On each skill i: e = s_i, e_d = s_j with its own feed-forward ds_i (its nominal rate):
// J_si x = ds_i + K (s_j - s_i). These rows replace both skills' progress rows; the gap
// s_1 - s_2 decays with time constant 1 / (2 K), and both adapt when one is held back.
// The composite is Type I, its progress the mean.
template <Skill First, Skill Second>
struct Peers {
  static_assert(is_type_i<First> && is_type_i<Second>, "concerto: peers couples two skills of Type I");
  static constexpr SkillType kType = SkillType::kI;
  static constexpr int kRows = First::kRows + Second::kRows + 2;

  First first;
  Second second;
  double gain = 1.0;  // K, 1/s
  SkillWeights weights{};

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    return first.write_task_rows(ctx, writer, f) && second.write_task_rows(ctx, writer, f);
  }
  // The coupling rows are this composite's progress rows (an enclosing composition may
  // replace them by its own tracking of the mean).
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const SkillWeights f = combine(weights, factors);
    const double s1 = first.progress();
    const double s2 = second.progress();
    return first.write_progress_tracking(ctx, writer, s2, first.nominal_progress_rate(), gain,
                                         f.progress * first.weights.progress) &&
           second.write_progress_tracking(ctx, writer, s1, second.nominal_progress_rate(), gain,
                                          f.progress * second.weights.progress);
  }
  // Both skills track the target (the mean then follows it).
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double k, double weight) noexcept {
    return first.write_progress_tracking(ctx, writer, target, target_rate, k, weight) &&
           second.write_progress_tracking(ctx, writer, target, target_rate, k, weight);
  }
  template <class Context>
  void activate(const Context& ctx) noexcept {
    first.activate(ctx);
    second.activate(ctx);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    first.step(ctx, dt);
    second.step(ctx, dt);
  }
  [[nodiscard]] double progress() const noexcept { return 0.5 * (first.progress() + second.progress()); }
  [[nodiscard]] double progress_rate() const noexcept { return 0.5 * (first.progress_rate() + second.progress_rate()); }
  [[nodiscard]] double nominal_progress_rate() const noexcept {
    return 0.5 * (first.nominal_progress_rate() + second.nominal_progress_rate());
  }
};

template <Skill First, Skill Second>
[[nodiscard]] Peers<First, Second> peers(const First& first, const Second& second, double gain) noexcept {
  return {first, second, gain};
}

}  // namespace concerto::skill
