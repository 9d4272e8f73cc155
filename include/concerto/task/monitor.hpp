// A monitor: a condition on a scalar expression, evaluated once per cycle, that raises an
// edge-triggered event of a compile-time event type when the condition starts to hold.
#pragma once

#include <cmath>
#include <type_traits>

#include "concerto/expr/expression.hpp"

namespace concerto::task {

enum class MonitorCondition {
  kBelow,    // e < threshold
  kAbove,    // e > threshold
  kInside,   // lower < e < upper
  kOutside,  // e < lower or e > upper
};

// The condition enters when it holds strictly and, once holding, leaves only beyond the
// hysteresis band (>= 0, the unit of e): below a, it holds until e > a + h; inside
// (lo, hi), until e leaves (lo - h, hi + h); and so on. An inactive monitor never fires;
// the first evaluation after activate() counts as an edge, so a condition already true on
// entry fires at once. A NaN value never enters the condition (and never leaves it).
template <class E, class Event>
class Monitor {
  static_assert(expr::is_scalar_kind<expr::KindOf<E>>, "concerto: a monitor watches a scalar expression");

 public:
  using EventType = Event;
  using Operands = expr::Operands<E>;

  // kBelow and kAbove read `first` as the threshold; kInside and kOutside read [first, second].
  Monitor(const E& expression, MonitorCondition condition, double first, double second = 0.0,
          double hysteresis = 0.0) noexcept
      : expression_(expression),
        condition_(condition),
        lower_(first),
        upper_(condition == MonitorCondition::kBelow || condition == MonitorCondition::kAbove ? first : second),
        hysteresis_(hysteresis) {}

  // Configuration check: ordered, finite thresholds and a non-negative hysteresis (an
  // outside band must leave room: hi - lo > 2 h).
  [[nodiscard]] bool valid() const noexcept {
    const bool finite = std::isfinite(lower_) && std::isfinite(upper_) && std::isfinite(hysteresis_);
    const bool ordered = condition_ == MonitorCondition::kOutside ? upper_ - lower_ > 2.0 * hysteresis_ : lower_ <= upper_;
    return finite && ordered && hysteresis_ >= 0.0;
  }

  void activate() noexcept {
    active_ = true;
    holding_ = false;
  }
  void deactivate() noexcept {
    active_ = false;
    holding_ = false;
  }

  // Evaluates the expression; true exactly when the condition starts to hold this cycle.
  template <class Context>
  [[nodiscard]] bool update(const Context& ctx) noexcept {
    if (!active_) return false;
    value_ = expression_.eval(ctx).value;
    const bool was_holding = holding_;
    holding_ = was_holding ? !leaves(value_) : enters(value_);
    return holding_ && !was_holding;
  }

  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] bool holding() const noexcept { return holding_; }
  [[nodiscard]] double value() const noexcept { return value_; }  // at the last update

 private:
  [[nodiscard]] bool enters(double e) const noexcept {
    switch (condition_) {
      case MonitorCondition::kBelow: return e < lower_;
      case MonitorCondition::kAbove: return e > lower_;
      case MonitorCondition::kInside: return e > lower_ && e < upper_;
      case MonitorCondition::kOutside: return e < lower_ || e > upper_;
    }
    return false;
  }
  [[nodiscard]] bool leaves(double e) const noexcept {
    const double h = hysteresis_;
    switch (condition_) {
      case MonitorCondition::kBelow: return e > lower_ + h;
      case MonitorCondition::kAbove: return e < lower_ - h;
      case MonitorCondition::kInside: return e < lower_ - h || e > upper_ + h;
      case MonitorCondition::kOutside: return e > lower_ + h && e < upper_ - h;
    }
    return false;
  }

  E expression_;
  MonitorCondition condition_;
  double lower_;
  double upper_;
  double hysteresis_;
  bool active_ = false;
  bool holding_ = false;
  double value_ = 0.0;
};

template <class Event, expr::Expression E>
[[nodiscard]] Monitor<E, Event> monitor(const E& e, MonitorCondition condition, double first, double second = 0.0,
                                        double hysteresis = 0.0) noexcept {
  return Monitor<E, Event>(e, condition, first, second, hysteresis);
}

}  // namespace concerto::task
