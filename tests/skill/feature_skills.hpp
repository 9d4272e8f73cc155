// Minimal skills on one feature variable each, to test the composition patterns alone:
// a Type I ramp (s = chi, its progress row chidot = rate) and a Type III hold.
#pragma once

#include "concerto/expr.hpp"
#include "concerto/skill/skill_concept.hpp"

namespace concerto::test {

// Writes chidot_j = value on `level` with `weight` through the writer.
template <class G, class Context, class Writer>
bool write_feature_rate_row(const Context& ctx, Writer& writer, int level, double weight, double value) {
  const int row = writer.template claim<1>(level, weight);
  if (row < 0) return false;
  writer.add_jacobian(row, expr::feature<G>(0).eval(ctx), 1.0);
  writer.set_bounds(row, value, value);
  return true;
}

template <class G>
struct FeatureRamp {
  static constexpr skill::SkillType kType = skill::SkillType::kI;
  static constexpr int kRows = 1;
  using Operands = expr::Operands<>;  // rows on chi itself
  double rate = 0.1;  // nominal ds/dt, 1/s
  skill::SkillWeights weights{};
  int level = 1;
  double s = 0.0;
  double measured_rate = 0.0;

  template <class Context, class Writer>
  bool write_task_rows(const Context&, Writer&, skill::SkillWeights) {
    return true;
  }
  template <class Context, class Writer>
  bool write_progress_rows(const Context& ctx, Writer& writer, skill::SkillWeights factors) {
    return write_feature_rate_row<G>(ctx, writer, level, factors.progress * weights.progress, rate);
  }
  template <class Context, class Writer>
  bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate, double gain,
                               double weight) {
    return write_feature_rate_row<G>(ctx, writer, level, weight, target_rate + gain * (target - s));
  }
  template <class Context>
  void activate(const Context& ctx) {
    s = ctx.template values<G>()[0];
    measured_rate = 0.0;
  }
  template <class Context>
  void step(const Context& ctx, double dt) {
    const double now = ctx.template values<G>()[0];
    measured_rate = (now - s) / dt;
    s = now;
  }
  double progress() const { return s; }
  double progress_rate() const { return measured_rate; }
  double nominal_progress_rate() const { return rate; }
};

template <class G>
struct FeatureHold {
  static constexpr skill::SkillType kType = skill::SkillType::kIII;
  static constexpr int kRows = 1;
  using Operands = expr::Operands<>;  // rows on chi itself
  skill::SkillWeights weights{};
  int level = 1;

  template <class Context, class Writer>
  bool write_task_rows(const Context& ctx, Writer& writer, skill::SkillWeights factors) {
    return write_feature_rate_row<G>(ctx, writer, level, factors.task * weights.task, 0.0);
  }
  template <class Context, class Writer>
  bool write_progress_rows(const Context&, Writer&, skill::SkillWeights) {
    return true;
  }
  template <class Context>
  void activate(const Context&) {}
  template <class Context>
  void step(const Context&, double) {}
  double progress() const { return 0.0; }
  double progress_rate() const { return 0.0; }
  double nominal_progress_rate() const { return 0.0; }
};

}  // namespace concerto::test
