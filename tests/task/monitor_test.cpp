// Monitors: edge-triggered events for each condition, the hysteresis band, the first
// evaluation after activation counting as an edge, silence while inactive, NaN values.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "concerto/task/monitor.hpp"
#include "task_fixture.hpp"

namespace concerto::test {
namespace {

struct Reached {};

// Feeds the values through input slot 0 and returns the cycles (0-based) that fired.
template <class M>
std::vector<int> fired(M& m, ArmContext& ctx, const std::vector<double>& values) {
  std::vector<int> cycles;
  for (int k = 0; k < static_cast<int>(values.size()); ++k) {
    ctx.inputs()[0] = values[static_cast<std::size_t>(k)];
    if (m.update(ctx)) cycles.push_back(k);
  }
  return cycles;
}

class Monitors : public ::testing::Test {
 protected:
  ArmContext ctx_ = make_arm_context(arm_home());
  static constexpr auto kValue = expr::input<expr::Scalar, 0>();
};

TEST_F(Monitors, BelowFiresOnEachEntryOnly) {
  auto m = task::monitor<Reached>(kValue, task::MonitorCondition::kBelow, 1.0);
  static_assert(std::is_same_v<decltype(m)::EventType, Reached>);
  ASSERT_TRUE(m.valid());
  m.activate();
  EXPECT_EQ(fired(m, ctx_, {2.0, 1.5, 0.9, 0.5, 0.8, 1.2, 0.7, 0.7}), (std::vector<int>{2, 6}));
  EXPECT_TRUE(m.holding());
  EXPECT_EQ(m.value(), 0.7);
}

TEST_F(Monitors, HysteresisKeepsItHoldingInsideTheBand) {
  auto m = task::monitor<Reached>(kValue, task::MonitorCondition::kAbove, 10.0, 0.0, 2.0);
  m.activate();
  // Enters above 10, leaves only below 8: the dip to 9 does not re-arm it, the one to 7 does.
  EXPECT_EQ(fired(m, ctx_, {5.0, 10.5, 9.0, 11.0, 7.0, 10.1}), (std::vector<int>{1, 5}));
}

TEST_F(Monitors, InsideAndOutside) {
  auto inside = task::monitor<Reached>(kValue, task::MonitorCondition::kInside, -1.0, 1.0, 0.1);
  inside.activate();
  EXPECT_EQ(fired(inside, ctx_, {2.0, 0.5, 1.05, 1.2, -0.5, -1.05, -2.0, 0.0}), (std::vector<int>{1, 4, 7}));
  auto outside = task::monitor<Reached>(kValue, task::MonitorCondition::kOutside, -1.0, 1.0, 0.1);
  outside.activate();
  EXPECT_EQ(fired(outside, ctx_, {0.0, 1.5, 0.95, 0.5, -1.5, -0.95, -0.85}), (std::vector<int>{1, 4}));
}

TEST_F(Monitors, FirstEvaluationAfterActivationIsAnEdge) {
  auto m = task::monitor<Reached>(kValue, task::MonitorCondition::kBelow, 1.0);
  m.activate();
  EXPECT_EQ(fired(m, ctx_, {0.5, 0.5}), (std::vector<int>{0}));
  m.deactivate();
  m.activate();  // a skill entered again with the condition already true
  EXPECT_EQ(fired(m, ctx_, {0.5}), (std::vector<int>{0}));
}

TEST_F(Monitors, InactiveNeverFires) {
  auto m = task::monitor<Reached>(kValue, task::MonitorCondition::kBelow, 1.0);
  EXPECT_FALSE(m.active());
  EXPECT_TRUE(fired(m, ctx_, {2.0, 0.5, 0.1}).empty());
  m.activate();
  m.deactivate();
  EXPECT_TRUE(fired(m, ctx_, {0.5, 2.0, 0.5}).empty());
  EXPECT_FALSE(m.holding());
}

TEST_F(Monitors, NanNeverEntersAndNeverLeaves) {
  const double nan = std::nan("");
  auto m = task::monitor<Reached>(kValue, task::MonitorCondition::kOutside, -1.0, 1.0);
  m.activate();
  EXPECT_EQ(fired(m, ctx_, {nan, nan, 2.0, nan, 3.0}), (std::vector<int>{2}));
  EXPECT_TRUE(m.holding());
}

TEST_F(Monitors, InvalidThresholds) {
  EXPECT_FALSE(task::monitor<Reached>(kValue, task::MonitorCondition::kInside, 1.0, -1.0).valid());
  EXPECT_FALSE(task::monitor<Reached>(kValue, task::MonitorCondition::kBelow, 1.0, 0.0, -0.1).valid());
  EXPECT_FALSE(task::monitor<Reached>(kValue, task::MonitorCondition::kOutside, -1.0, 1.0, 1.0).valid());
  EXPECT_FALSE(task::monitor<Reached>(kValue, task::MonitorCondition::kAbove, std::nan("")).valid());
  EXPECT_TRUE(task::monitor<Reached>(kValue, task::MonitorCondition::kOutside, -1.0, 1.0, 0.9).valid());
}

}  // namespace
}  // namespace concerto::test
