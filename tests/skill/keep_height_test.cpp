// The skill guide's worked example (include/concerto/skill/README.md) is real: the guide
// quotes keep_height.hpp verbatim, the skill satisfies the whole protocol, and in a
// controller cycle on an iiwa14 it raises the flange by its offset with the first-order
// decay its row prescribes.
#include <cmath>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "concerto/control/controller.hpp"
#include "concerto/fsm/machine.hpp"
#include "concerto/skill/hold.hpp"
#include "concerto/skill/skill_protocol.hpp"
#include "keep_height.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

namespace concerto::test {
namespace {

using Arm = expr::JointGroup<0, 7>;
using Context = expr::EvalContext<expr::VariableSpace<Arm>, 8, 8>;
struct Raise { static constexpr const char* kName = "raise"; };
struct Rest { static constexpr const char* kName = "rest"; };
using Region = fsm::Region<Raise, fsm::StateList<fsm::State<Raise, KeepHeight<Arm>>, fsm::State<Rest, skill::Hold<Arm>>>,
                           fsm::TransitionTable<>>;
using Machine = fsm::Machine<fsm::Regions<Region>>;
using Controller = control::Controller<Machine, Context, 16, 2, control::Robot<Arm>>;
struct NoDevices {};
constexpr std::int64_t kPeriodNs = 1'000'000;

static_assert(skill::Skill<KeepHeight<Arm>> && skill::SkillProtocol<KeepHeight<Arm>>::value);
static_assert(KeepHeight<Arm>::kType == skill::SkillType::kIII && KeepHeight<Arm>::kRows == 1);

std::string read_file(const std::string& path) {  // not RT
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}
// The lines between the example's begin and end markers, markers excluded.
std::string example_of(const std::string& text) {
  const std::string begin = "// guide example begin\n";
  const std::string end = "// guide example end\n";
  const auto first = text.find(begin);
  const auto last = text.find(end);
  if (first == std::string::npos || last == std::string::npos || last < first) return {};
  return text.substr(first + begin.size(), last - first - begin.size());
}

TEST(SkillGuide, QuotesTheExampleSkillVerbatim) {
  const std::string header = read_file(CONCERTO_SOURCE_DIR "/tests/skill/keep_height.hpp");
  const std::string guide = read_file(CONCERTO_SOURCE_DIR "/include/concerto/skill/README.md");
  const std::string example = example_of(header);
  ASSERT_GT(example.size(), 500u) << "keep_height.hpp lost its example markers";
  EXPECT_NE(guide.find("```cpp\n" + example + "```\n"), std::string::npos)
      << "include/concerto/skill/README.md must quote tests/skill/keep_height.hpp between its markers verbatim";
}

// An iiwa14 behind an ideal position servo (the measured position is the last command).
struct RaiseCell {
  std::unique_ptr<Controller> controller = std::make_unique<Controller>();
  NoDevices io;
  Eigen::Matrix<double, 7, 1> q;
  std::int64_t now_ns = 0;

  RaiseCell(double offset, double gain) {
    q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
    EXPECT_EQ(controller->set_chain<0>(robots::kKukaIiwa14), ChainStatus::kOk);
    auto& r = controller->robot_configuration<0>();
    for (int j = 0; j < 7; ++j) {
      const ChainSegment* s = robots::kKukaIiwa14.joint(j);
      r.limits.position_min[j] = s->lower;
      r.limits.position_max[j] = s->upper;
      r.limits.velocity_max[j] = s->velocity;
    }
    r.limits.acceleration_max.setConstant(50.0);  // rad/s^2: the start from rest takes < 1 ms of lag
    KeepHeight<Arm>& keep = controller->machine().region<0>().skill<Raise>();
    keep.offset = offset;
    keep.gain = gain;
  }
  const Controller::Report& cycle() {
    auto& r = controller->robot_inputs<0>();
    for (int j = 0; j < 7; ++j) r.measured.position[static_cast<std::size_t>(j)] = q[j];
    r.measured.fields = kJointPosition;
    r.measured.valid = true;
    r.measured.stamp_ns = now_ns;
    const auto& report = controller->update(now_ns, io);
    const auto& command = controller->robot_output<0>().command;
    if (command.mode == CommandMode::kPosition)
      for (int j = 0; j < 7; ++j) q[j] = command.position[static_cast<std::size_t>(j)];
    now_ns += kPeriodNs;
    return report;
  }
  // The flange height of this cycle's measured pose, m, base coordinates.
  [[nodiscard]] double height() const { return controller->context().kinematics<Arm>().flange().origin.z(); }
};

// Stated before the run: the row asks dz/dt = K (z_d - z), so with an ideal servo at 1 ms the
// error after k cycles is e0 (1 - K dt)^k, exp(-K t) within 1 % over 1 s at K = 4 1/s; the
// acceleration limit's start from rest adds under 1 ms of lag (< 0.4 %). So within 2 %:
// 20 mm -> 7.36 mm at 0.25 s, 2.71 mm at 0.5 s, 0.366 mm at 1 s.
TEST(SkillGuide, KeepHeightRaisesTheFlangeWithTheDecayItsRowPrescribes) {
  constexpr double kOffset = 0.02;  // m
  constexpr double kGain = 4.0;     // 1/s
  RaiseCell cell(kOffset, kGain);
  const auto& first = cell.cycle();
  ASSERT_EQ(first.status, control::CycleStatus::kOk);
  ASSERT_STREQ(first.state_name[0], "raise");
  const KeepHeight<Arm>& keep = cell.controller->machine().region<0>().skill<Raise>();
  const double start = cell.height();  // the first cycle's measured pose: where it activated
  EXPECT_NEAR(keep.target_height(), start + kOffset, 1e-12);
  EXPECT_NEAR(keep.height_error(), kOffset, 1e-12);

  int checked = 0;
  for (int k = 1; k <= 1000; ++k) {
    const auto& r = cell.cycle();  // k cycles after activation: this cycle measures the k-th command
    ASSERT_EQ(r.status, control::CycleStatus::kOk) << k;
    ASSERT_EQ(r.fallbacks, 0u);
    if (k == 250 || k == 500 || k == 1000) {
      const double predicted = kOffset * std::exp(-kGain * k * 1e-3);
      const double error = start + kOffset - cell.height();
      EXPECT_NEAR(error, predicted, 0.02 * predicted) << "after " << k << " ms";
      EXPECT_NEAR(keep.height_error(), error, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3);
  EXPECT_STREQ(cell.controller->report().state_name[0], "raise");  // Type III: no progress, no Done
}

// A Type III skill has no progress: 0, at rate 0, whatever the motion.
TEST(SkillGuide, KeepHeightReportsNoProgress) {
  RaiseCell cell(0.01, 4.0);
  for (int k = 0; k < 100; ++k) ASSERT_EQ(cell.cycle().status, control::CycleStatus::kOk);
  const KeepHeight<Arm>& keep = cell.controller->machine().region<0>().skill<Raise>();
  EXPECT_EQ(keep.progress(), 0.0);
  EXPECT_EQ(keep.progress_rate(), 0.0);
  EXPECT_EQ(keep.nominal_progress_rate(), 0.0);
}

}  // namespace
}  // namespace concerto::test
