// The progress side of the skill protocol for the profiled Type I motions: the progress
// row, the coupling row in its place, stepping and the progress accessors, once for all.
#pragma once

#include "concerto/skill/profiled_progress.hpp"
#include "concerto/skill/skill_type.hpp"

namespace concerto::skill {

// Derived has `parameters.level` (of its rows), calls progress_.start() on activation and
// progress_.bound_rate() with its task rows, with the cycle's dt (EvalContext::cycle_time()).
template <class Derived, class F>
class ProfiledMotion {
 public:
  static constexpr SkillType kType = SkillType::kI;

  SkillWeights weights{};

  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return progress_.write_progress_row(ctx, writer, derived().parameters.level, factors.progress * weights.progress);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double gain, double weight) noexcept {
    return progress_.write_tracking_row(ctx, writer, derived().parameters.level, weight, target, target_rate, gain);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    progress_.step(ctx, dt);
  }
  [[nodiscard]] double progress() const noexcept { return progress_.progress(); }
  [[nodiscard]] double progress_rate() const noexcept { return progress_.rate(); }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return progress_.target_rate(); }
  [[nodiscard]] bool done() const noexcept { return progress_.done(); }

 protected:
  ProfiledProgress<F> progress_{};

 private:
  [[nodiscard]] const Derived& derived() const noexcept { return static_cast<const Derived&>(*this); }
};

}  // namespace concerto::skill
