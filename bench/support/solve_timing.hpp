// The timing loop the QP latency tools share: untimed solves first, then timed ones, each
// a single call clocked with steady_clock; the distribution, the mean iterations and the
// failures, over all solves or over any subset of them. Not RT: it keeps the timings in a vector.
#pragma once

#include <algorithm>
#include <chrono>
#include <vector>

#include "concerto/qp/qp_status.hpp"

namespace concerto::bench {

struct SolveFigures {
  double median_us = 0.0;
  double p99_us = 0.0;
  double max_us = 0.0;
  double mean_iterations = 0.0;
  int failures = 0;  // solves not ending kOptimal
  int solves = 0;
};

// One timed solve.
struct SolveSample {
  int run = 0;  // its number r (0-based, untimed ones included)
  double us = 0.0;
  int iterations = 0;
  bool optimal = false;
};

// solve(r) runs solve number r (0-based, untimed ones included) and returns its status;
// prepare(r) runs before the clock starts (a reset for a cold start, the previous cycle's
// solve for a warm one); iterations() reads the last solve's iteration count. The timed
// solves are appended to `samples`: reserve it beforehand and nothing is allocated here.
template <typename Prepare, typename Solve, typename Iterations>
void sample_solves(int untimed, int timed, Prepare prepare, Solve solve, Iterations iterations,
                   std::vector<SolveSample>& samples) {
  for (int r = 0; r < untimed + timed; ++r) {
    prepare(r);
    const auto t0 = std::chrono::steady_clock::now();
    const qp::QpStatus status = solve(r);
    const auto t1 = std::chrono::steady_clock::now();
    if (r < untimed) continue;
    samples.push_back({r, std::chrono::duration<double, std::micro>(t1 - t0).count(), iterations(),
                       status == qp::QpStatus::kOptimal});
  }
}

// The figures of the samples `keep(sample)` selects (all by default); zeros for none.
template <typename Keep>
SolveFigures summarize(const std::vector<SolveSample>& samples, Keep keep) {
  std::vector<double> times;  // not RT
  long total_iterations = 0;
  SolveFigures f;
  for (const SolveSample& s : samples) {
    if (!keep(s)) continue;
    times.push_back(s.us);
    total_iterations += s.iterations;
    f.failures += s.optimal ? 0 : 1;
  }
  if (times.empty()) return f;
  std::sort(times.begin(), times.end());
  f.solves = static_cast<int>(times.size());
  f.median_us = times[times.size() / 2];
  f.p99_us = times[times.size() * 99 / 100];
  f.max_us = times.back();
  f.mean_iterations = static_cast<double>(total_iterations) / static_cast<double>(times.size());
  return f;
}
inline SolveFigures summarize(const std::vector<SolveSample>& samples) {
  return summarize(samples, [](const SolveSample&) { return true; });
}

template <typename Prepare, typename Solve, typename Iterations>
SolveFigures time_solves(int untimed, int timed, Prepare prepare, Solve solve, Iterations iterations) {
  std::vector<SolveSample> samples;  // not RT
  samples.reserve(static_cast<std::size_t>(timed));
  sample_solves(untimed, timed, prepare, solve, iterations, samples);
  return summarize(samples);
}

}  // namespace concerto::bench
