// The run's record in memory that does not grow with the run: a simulation (in process or
// over FRI) takes the same memory for a duration of 1 s as for 1e9 s, 1e20 s or an endless
// one (the duration is "at most": no cycle count is ever derived from it); the recorder's
// quantiles come from fixed histograms, checked against sorting the sample.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <vector>

#include "apps/assembly_simulation.hpp"
#include "apps/fri_assembly.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

constexpr double kDurations[] = {1.0, 120.0, 1e9, 1e20, std::numeric_limits<double>::infinity()};

template <class Simulation, class Options>
std::uint64_t bytes_to_construct(Options options, double duration) {
  options.duration = duration;
  CountingScope scope;
  auto simulation = std::make_unique<Simulation>(options);
  escape(simulation.get());
  return scope.bytes_requested();
}

TEST(AssemblySimulationMemory, DoesNotDependOnTheDuration) {
  const std::uint64_t one_second = bytes_to_construct<board::AssemblySimulation>(board::AssemblyOptions{}, 1.0);
  EXPECT_GT(one_second, 0u) << "the counter counts";
  for (const double duration : kDurations) {
    SCOPED_TRACE(duration);
    EXPECT_EQ(bytes_to_construct<board::AssemblySimulation>(board::AssemblyOptions{}, duration), one_second);
  }
}

TEST(FriAssemblyMemory, DoesNotDependOnTheDuration) {
  const std::uint64_t one_second = bytes_to_construct<board::FriAssembly>(board::FriAssemblyOptions{}, 1.0);
  EXPECT_GT(one_second, 0u) << "the counter counts";
  for (const double duration : kDurations) {
    SCOPED_TRACE(duration);
    EXPECT_EQ(bytes_to_construct<board::FriAssembly>(board::FriAssemblyOptions{}, duration), one_second);
  }
}

// An endless run steps like any other (the duration compared in double, never converted).
TEST(AssemblySimulationMemory, AnEndlessRunSteps) {
  board::AssemblyOptions options;
  options.duration = std::numeric_limits<double>::infinity();
  board::AssemblySimulation sim(options);
  CountingScope scope;
  for (int k = 0; k < 300; ++k) ASSERT_TRUE(sim.step());
  EXPECT_EQ(scope.allocations(), 0u);
  EXPECT_EQ(sim.summary().cycles, 200u);  // the controller starts after its 100 ms tare
}

// The reference: the sorted sample read at rank floor(p n).
double sorted_quantile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const auto rank = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(p * static_cast<double>(v.size()))));
  return v[rank];
}

constexpr double kQuantiles[] = {0.0, 0.01, 0.25, 0.5, 0.9, 0.99, 0.999, 1.0};

// Compute times as the demo sees them (0.1 us bins to 1 ms): a bulk near 10 us, a tail of
// preempted cycles to 3 ms (past the resolved range, in the open bin).
TEST(BinnedDistribution, GivesTheSortedSamplesQuantileToHalfABin) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> bulk(std::log(10.0), 0.25);
  std::uniform_real_distribution<double> tail(0.0, 3000.0);
  std::uniform_real_distribution<double> which(0.0, 1.0);
  for (const double tail_share : {0.0, 0.005, 0.05}) {
    SCOPED_TRACE(tail_share);
    board::BinnedDistribution d(10.0, 10'001);
    std::vector<double> sample;
    for (int k = 0; k < 100'000; ++k) {
      const double v = which(rng) < tail_share ? tail(rng) : bulk(rng);
      sample.push_back(v);
      d.add(v);
    }
    EXPECT_EQ(d.count(), sample.size());
    EXPECT_EQ(d.max(), *std::max_element(sample.begin(), sample.end()));
    EXPECT_DOUBLE_EQ(d.resolved_below(), 999.95);
    for (const double p : kQuantiles) {
      SCOPED_TRACE(p);
      const double exact = sorted_quantile(sample, p);
      const double q = d.quantile(p);
      if (exact < d.resolved_below()) {
        EXPECT_EQ(q, std::floor(exact * 10.0 + 0.5) / 10.0);  // the value rounded to its bin
        EXPECT_LE(std::abs(q - exact), 0.05 + 1e-12);
      } else {
        EXPECT_EQ(q, std::numeric_limits<double>::infinity()) << "exact " << exact;
      }
    }
  }
}

TEST(BinnedDistribution, CountsAreExact) {
  std::mt19937_64 rng(11);
  std::geometric_distribution<int> iterations(0.3);
  board::BinnedDistribution d(1.0, 4097);
  std::vector<double> sample;
  for (int k = 0; k < 50'000; ++k) {
    const int v = iterations(rng);
    sample.push_back(v);
    d.add(v);
  }
  for (const double p : kQuantiles) EXPECT_EQ(d.quantile(p), sorted_quantile(sample, p)) << p;
}

TEST(BinnedDistribution, EdgesAndNoHeapWhileAdding) {
  board::BinnedDistribution d(10.0, 101);  // resolved below 9.95
  EXPECT_EQ(d.quantile(0.5), 0.0);
  EXPECT_EQ(d.max(), 0.0);
  EXPECT_EQ(d.count(), 0u);
  {
    CountingScope scope;
    d.add(-1.0);                                       // bin 0
    d.add(std::numeric_limits<double>::quiet_NaN());  // the open bin
    d.add(9.94);                                       // bin 99: 9.9
    for (int k = 0; k < 1'000'000; ++k) d.add(1e6);   // the open bin
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_EQ(d.count(), 1'000'003u);
  EXPECT_EQ(d.quantile(0.0), 0.0);
  EXPECT_EQ(d.quantile(1.5 / 1'000'003.0), 9.9);  // rank 1
  EXPECT_EQ(d.quantile(0.5), std::numeric_limits<double>::infinity());
  EXPECT_EQ(d.max(), 1e6);
}

// Far more cycles than any run of the demo, through one recorder: nothing allocated, every
// cycle in the statistics (the former recorder kept the timings of the cycles it had
// reserved for at construction and silently dropped the rest).
TEST(AssemblyRecorder, RecordsAnyNumberOfCyclesInFixedMemory) {
  board::AssemblyOptions options;
  options.disturbance = false;
  board::AssemblySimulation sim(options);
  for (int k = 0; k < 200; ++k) ASSERT_TRUE(sim.step());  // the controller runs from cycle 100
  const auto& report = sim.controller().report();
  ASSERT_EQ(report.status, control::CycleStatus::kOk);
  board::AssemblyRecorder recorder(board::pre_pick_pushes(), sim.dt());
  const std::array<double, 14> q{};
  constexpr std::uint64_t kCycles = 500'000;
  {
    CountingScope scope;
    for (std::uint64_t k = 0; k < kCycles; ++k)
      recorder.record(sim.controller(), 1e-3 * static_cast<double>(k), q, 0.0, -1.0);
    EXPECT_EQ(scope.allocations(), 0u);
  }
  const board::AssemblySummary s = recorder.summary(sim.controller());
  EXPECT_EQ(s.cycles, kCycles);
  const double compute_us = report.compute_ns * 1e-3;  // every cycle recorded the same report
  EXPECT_EQ(s.compute_max_us, compute_us);
  EXPECT_EQ(s.compute_median_us, compute_us < s.kComputeResolvedBelowUs ? std::floor(compute_us * 10.0 + 0.5) / 10.0
                                                                         : std::numeric_limits<double>::infinity());
  EXPECT_EQ(s.iterations_median, report.qp_iterations);
  EXPECT_EQ(s.iterations_max, report.qp_iterations);
}

}  // namespace
}  // namespace concerto::test
