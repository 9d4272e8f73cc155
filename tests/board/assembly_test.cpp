// The paper's experiment end to end: the dual-arm assembly in simulation with the pushes,
// for three seeds of the sensor noise, and once without disturbance. Every number asserted
// was stated in the issue before the run (board/README.md gives the cell's choices).
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "apps/assembly_simulation.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

using board::AssemblyOptions;
using board::AssemblySimulation;
using board::AssemblySummary;
namespace cell = board::cell;

struct RunResult {
  AssemblySummary summary;
  std::uint64_t allocations = 0;
};

RunResult run_assembly(const AssemblyOptions& options) {
  AssemblySimulation sim(options);
  RunResult r;
  {
    CountingScope scope;
    while (sim.step()) {
    }
    r.allocations = scope.allocations();
  }
  r.summary = sim.summary();
  return r;
}

const board::PhaseRecord* phase(const AssemblySummary& s, int arm, int state) {
  for (int k = 0; k < s.phase_count[static_cast<std::size_t>(arm)]; ++k)
    if (s.phases[static_cast<std::size_t>(arm)][static_cast<std::size_t>(k)].state == state)
      return &s.phases[static_cast<std::size_t>(arm)][static_cast<std::size_t>(k)];
  return nullptr;
}

// Both arms through every state, both rotors at depth, the insertion force at most 30 N.
void expect_both_rotors_in(const AssemblySummary& s) {
  for (int a = 0; a < 2; ++a) {
    EXPECT_TRUE(s.finished[static_cast<std::size_t>(a)]) << "arm " << a;
    EXPECT_TRUE(s.inserted[static_cast<std::size_t>(a)]) << "arm " << a;
    EXPECT_GE(s.insertion_depth[static_cast<std::size_t>(a)], 0.03 - 1e-3) << "arm " << a;
    EXPECT_LE(s.peak_insertion_force[static_cast<std::size_t>(a)], 30.0) << "arm " << a;
  }
}

class Assembly : public ::testing::TestWithParam<std::uint64_t> {};

TEST_P(Assembly, BothRotorsGoInUnderPushesWithEveryGuarantee) {
  AssemblyOptions options;
  options.seed = GetParam();
  const RunResult r = run_assembly(options);
  const AssemblySummary& s = r.summary;
  expect_both_rotors_in(s);
  for (int a = 0; a < 2; ++a)
    EXPECT_GT(s.peak_insertion_force[static_cast<std::size_t>(a)], 5.0) << "the guarded approach met the bore";
  EXPECT_EQ(s.phase_count[cell::kIiwaArm], 10);  // approach ... finished, no safe stop
  EXPECT_EQ(s.phase_count[cell::kLwrArm], 11);   // with the wait
  // The arms keep their distance.
  EXPECT_GE(s.min_distance, 0.05 - 0.002);
  // Each push stalls the iiwa's pre-pick (less than 20 % of the nominal advance) and it
  // resumes afterwards (1.5 s after the push, at least 90 % of its cruise rate).
  for (int w = 0; w < 2; ++w) {
    const double advance = s.push_s_end[static_cast<std::size_t>(w)] - s.push_s_start[static_cast<std::size_t>(w)];
    EXPECT_GT(s.push_nominal_advance[static_cast<std::size_t>(w)], 0.05);
    EXPECT_LT(advance, 0.2 * s.push_nominal_advance[static_cast<std::size_t>(w)]) << "push " << w;
    EXPECT_GT(s.resume_rate[static_cast<std::size_t>(w)], 0.9 * s.pre_pick_cruise_rate) << "push " << w;
  }
  // Where the paths conflict (the staging poses), the LWR4 yields: its approach is
  // delayed, the iiwa's approach and the start of its pre-pick are not.
  const board::PhaseRecord* lwr_approach = phase(s, cell::kLwrArm, cell::LwrRegion::index_of<cell::Approach>);
  const board::PhaseRecord* iiwa_approach = phase(s, cell::kIiwaArm, cell::IiwaRegion::index_of<cell::Approach>);
  ASSERT_NE(lwr_approach, nullptr);
  ASSERT_NE(iiwa_approach, nullptr);
  EXPECT_GT(lwr_approach->end - lwr_approach->start, lwr_approach->nominal + 0.2);
  EXPECT_LT(iiwa_approach->end - iiwa_approach->start, iiwa_approach->nominal + 0.05);
  EXPECT_GE(s.push_s_start[0], 0.98 * s.push_s_nominal_start[0]) << "the iiwa's pre-pick on time until the first push";
  // The slave follows the master: below 0.02 within 1 s of starting, and after.
  EXPECT_GE(s.sync_start, 0.0);
  EXPECT_LE(s.sync_below_002, 1.0);
  EXPECT_LT(s.max_sync_error_after_1s, 0.02);
  // Every cycle solved, nothing allocated.
  EXPECT_EQ(s.fallbacks, 0u);
  EXPECT_EQ(s.safe_stop_cycles, 0u);
  EXPECT_EQ(r.allocations, 0u);
}

INSTANTIATE_TEST_SUITE_P(Seeds, Assembly, ::testing::Values(1u, 2u, 3u));

TEST(AssemblyWithoutDisturbance, TheIiwaKeepsToItsNominalTime) {
  AssemblyOptions options;
  options.disturbance = false;
  const RunResult r = run_assembly(options);
  const AssemblySummary& s = r.summary;
  ASSERT_TRUE(s.finished[cell::kIiwaArm] && s.finished[cell::kLwrArm]);
  // Within 10 % of its motions' profile durations, the gripper times and the guarded and
  // insertion distances at their nominal speeds (the pre-insert is held to its master's
  // pace: the slack the 10 % leaves).
  EXPECT_NEAR(s.finish_time[cell::kIiwaArm], s.iiwa_nominal_total, 0.1 * s.iiwa_nominal_total);
  EXPECT_GE(s.min_distance, 0.05 - 0.002);
  EXPECT_EQ(r.allocations, 0u);
}

// The cell at another period (the simulation's step, the controller's dt): both rotors go
// in under the pushes, nothing fails, the Cartesian motions nobody holds back (the iiwa's
// approach, post-pick and retreat; not the pushed pre-pick, nor the pre-insert paced by its
// master) take their planned duration within 1 %, and each arm finishes within 1 % of when
// it does at 1 kHz.
class AssemblyAtPeriod : public ::testing::TestWithParam<std::int64_t> {};

TEST_P(AssemblyAtPeriod, BothRotorsGoInAndTheMotionsKeepTheirPlannedTime) {
  AssemblyOptions options;
  options.period_ns = GetParam();
  const RunResult r = run_assembly(options);
  const AssemblySummary& s = r.summary;
  expect_both_rotors_in(s);
  EXPECT_EQ(s.phase_count[cell::kIiwaArm], 10);  // no safe stop
  EXPECT_EQ(s.phase_count[cell::kLwrArm], 11);
  EXPECT_GE(s.min_distance, 0.05 - 0.002);
  EXPECT_EQ(s.fallbacks, 0u);
  EXPECT_EQ(s.safe_stop_cycles, 0u);
  EXPECT_EQ(r.allocations, 0u);
  int timed = 0;
  for (int k = 0; k < s.phase_count[cell::kIiwaArm]; ++k) {
    const board::PhaseRecord& p = s.phases[cell::kIiwaArm][static_cast<std::size_t>(k)];
    if (p.nominal <= 0.0 || p.state == cell::IiwaRegion::index_of<cell::PrePick> ||
        p.state == cell::IiwaRegion::index_of<cell::PreInsert>)
      continue;
    EXPECT_NEAR(p.end - p.start, p.nominal, 0.01 * p.nominal) << "iiwa state " << p.state;
    ++timed;
  }
  EXPECT_GE(timed, 3);
  static const AssemblySummary at_1khz = run_assembly(AssemblyOptions{}).summary;
  for (std::size_t a = 0; a < 2; ++a)
    EXPECT_NEAR(s.finish_time[a], at_1khz.finish_time[a], 0.01 * at_1khz.finish_time[a]) << "arm " << a;
}

INSTANTIATE_TEST_SUITE_P(Periods, AssemblyAtPeriod, ::testing::Values(2'000'000, 4'000'000),
                         [](const ::testing::TestParamInfo<std::int64_t>& period) {
                           return std::to_string(period.param / 1'000'000) + "ms";
                         });

}  // namespace
}  // namespace concerto::test
