// The timing loop the QP latency tools share: untimed solves first, then timed ones, each
// a single call clocked with steady_clock; the distribution, the mean iterations and the
// failures. Not RT: it keeps the timings in a vector.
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
};

// solve(r) runs solve number r (0-based, untimed ones included) and returns its status;
// prepare(r) runs before the clock starts (a reset for a cold start); iterations() reads
// the last solve's iteration count.
template <typename Prepare, typename Solve, typename Iterations>
SolveFigures time_solves(int untimed, int timed, Prepare prepare, Solve solve, Iterations iterations) {
  std::vector<double> times;  // not RT
  times.reserve(static_cast<std::size_t>(timed));
  long total_iterations = 0;
  SolveFigures f;
  for (int r = 0; r < untimed + timed; ++r) {
    prepare(r);
    const auto t0 = std::chrono::steady_clock::now();
    const qp::QpStatus status = solve(r);
    const auto t1 = std::chrono::steady_clock::now();
    if (r < untimed) continue;
    times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    total_iterations += iterations();
    f.failures += status == qp::QpStatus::kOptimal ? 0 : 1;
  }
  std::sort(times.begin(), times.end());
  f.median_us = times[times.size() / 2];
  f.p99_us = times[times.size() * 99 / 100];
  f.max_us = times.back();
  f.mean_iterations = static_cast<double>(total_iterations) / timed;
  return f;
}

}  // namespace concerto::bench
