// Collision avoidance (Type III): the distance between pairs of capsules or spheres on robot
// links, of one robot or of two, kept above a margin by one soft inequality row per pair.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <tuple>
#include <type_traits>
#include <utility>

#include "concerto/expr/expression.hpp"
#include "concerto/skill/reactive_skill.hpp"

namespace concerto::skill {

enum class CollisionAvoidanceCheck : std::uint8_t { kOk, kInvalid };

struct CollisionAvoidanceParameters {
  double margin = 0.05;           // m: the smallest gap kept between the surfaces of a pair
  double gain = 5.0;              // K, 1/s: approaching, a pair may close at most at K (d - margin)
  double max_return_speed = 0.1;  // m/s: a violated pair asks to separate at most this fast
  int level = 1;                  // soft priority level (>= 1): above the motion tasks, never hard

  // Configuration time: margin finite and >= 0, gain and return speed finite and > 0,
  // level >= 1 (level 0 is hard, and a push that makes the margin impossible must give
  // minimal violation rather than an infeasible QP: DESIGN.md section 1).
  [[nodiscard]] CollisionAvoidanceCheck check() const noexcept {
    const bool ok = std::isfinite(margin) && margin >= 0.0 && std::isfinite(gain) && gain > 0.0 &&
                    std::isfinite(max_return_speed) && max_return_speed > 0.0 && level >= 1;
    return ok ? CollisionAvoidanceCheck::kOk : CollisionAvoidanceCheck::kInvalid;
  }
};

// Rows (one per pair, weight w_t, on parameters.level): for the signed distance d of a
// pair (m; geometry::capsule_distance, sphere_distance, sphere_capsule_distance or any
// scalar expression of the joints), with J_d its Jacobian over the joints of every robot
// it reads (so a pair of two robots' links moves both),
//   J_d x >= min(K (margin - d), max_return_speed) - dd/dt|partial,   unbounded above.
// Away from the margin the row is inactive (the bound is below -K (d - margin)); closing
// in, the allowed approach speed falls to zero with the gap; a violated pair asks for a
// return at K times the violation, saturated at max_return_speed. This is
// task::PositionBounds with lower = margin, upper = +inf and saturation = the return
// speed; it is written here so that the distance evaluated for the row is kept for
// monitoring (PositionBounds keeps only the violation) without a second evaluation.
// A level below 1 in the parameters is written as level 1 (never hard).
// Cost: one evaluation of each distance expression, no heap.
template <class... Distances>
class CollisionAvoidance : public ReactiveSkill {
  static_assert(sizeof...(Distances) > 0, "concerto: collision avoidance needs at least one pair");
  static_assert((expr::is_scalar_kind<expr::KindOf<Distances>> && ...),
                "concerto: each collision pair is a scalar distance expression");

 public:
  using Operands = expr::Operands<Distances...>;
  static constexpr int kRows = static_cast<int>(sizeof...(Distances));
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();

  CollisionAvoidanceParameters parameters{};

  explicit CollisionAvoidance(const Distances&... pairs) noexcept : pairs_(pairs...) {}

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const double weight = factors.task * weights.task;
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      return (write_pair<I>(ctx, writer, weight) && ...);
    }(std::index_sequence_for<Distances...>{});
  }

  // Monitoring: each pair's signed distance d at the last write (m; +inf before the first),
  // in the order of the pairs, and the smallest of them.
  [[nodiscard]] const std::array<double, kRows>& distances() const noexcept { return distances_; }
  [[nodiscard]] double distance(int pair) const noexcept { return distances_[static_cast<std::size_t>(pair)]; }
  [[nodiscard]] double minimum_distance() const noexcept {
    return *std::min_element(distances_.begin(), distances_.end());
  }
  // The distance expressions, e.g. to evaluate one outside the cycle.
  [[nodiscard]] const std::tuple<Distances...>& pairs() const noexcept { return pairs_; }

 private:
  template <std::size_t I, class Context, class Writer>
  [[nodiscard]] bool write_pair(const Context& ctx, Writer& writer, double weight) noexcept {
    const auto r = std::get<I>(pairs_).eval(ctx);
    const double d = r.value;
    distances_[I] = d;
    const int level = parameters.level < 1 ? 1 : parameters.level;
    const int row = writer.template claim<1>(level, weight);
    if (row < 0) return false;
    writer.add_jacobian(row, r, 1.0);
    const double lower =
        std::min(parameters.gain * (parameters.margin - d), parameters.max_return_speed) - r.time_derivative()[0];
    writer.set_bounds(row, lower, kInfinity);
    return true;
  }

  std::tuple<Distances...> pairs_;
  std::array<double, kRows> distances_ = filled(kInfinity);

  [[nodiscard]] static constexpr std::array<double, kRows> filled(double v) noexcept {
    std::array<double, kRows> a{};
    a.fill(v);
    return a;
  }
};

template <class... Distances>
CollisionAvoidance(const Distances&...) -> CollisionAvoidance<Distances...>;

// collision_avoidance(geometry::capsule_distance(...), geometry::sphere_distance(...), ...)
template <expr::Expression... Distances>
[[nodiscard]] CollisionAvoidance<Distances...> collision_avoidance(const Distances&... pairs) noexcept {
  return CollisionAvoidance<Distances...>(pairs...);
}

}  // namespace concerto::skill
