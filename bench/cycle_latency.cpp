// concerto-latency: compute time of the dual-arm controller's cycle in its busiest state
// (the iiwa's weight-scaled pre-pick with admittance, collision avoidance and joint damping
// throughout, the LWR4 approaching or holding), optionally paced at 1 kHz on a real-time
// thread; and the same cycles with the solve cold, with the most iterations a cold solve
// needed: the iteration cap a controller must allow and the cycle time at it, the worst
// case that does not depend on the warm start or the machine's neighbours. Prints the figures and writes JSON.
// Not RT itself (a host tool); the cycles it times are.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "apps/assembly_simulation.hpp"
#include "rt/periodic_clock.hpp"
#include "rt/realtime_setup.hpp"

namespace {

using concerto::board::AssemblyOptions;
using concerto::board::AssemblySimulation;
namespace cell = concerto::board::cell;

constexpr const char* kUsage =
    "usage: concerto-latency [options]\n"
    "Times the dual-arm controller cycle in its busiest state (the iiwa's pre-pick).\n"
    "  --cycles N      cycles to time (default 20000; the simulation restarts as often as needed)\n"
    "  --paced         pace the cycles at 1 kHz (absolute clock_nanosleep) on a real-time thread\n"
    "                  (mlockall, SCHED_FIFO, affinity; a warning where not permitted)\n"
    "  --priority P    SCHED_FIFO priority when paced (default 80)\n"
    "  --cpu C         pin to CPU C when paced (default: no pinning)\n"
    "  --budget-us B   compute budget per cycle for counting overruns (default 100)\n"
    "  --json FILE     write the figures as JSON\n"
    "  --help          this text\n";

struct Options {
  long cycles = 20000;
  bool paced = false;
  int priority = 80;
  int cpu = -1;
  double budget_us = 100.0;
  std::string json;
};

template <class T>
bool parse_integer(std::string_view text, T& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc{} && ptr == text.data() + text.size();
}

struct Stats {
  double median = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
  long over_budget = 0;
};
Stats stats_of(std::vector<double> v, double budget) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double p) {
    return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size())))];
  };
  s.median = at(0.5);
  s.p99 = at(0.99);
  s.p999 = at(0.999);
  s.max = v.back();
  s.over_budget = static_cast<long>(std::count_if(v.begin(), v.end(), [&](double x) { return x > budget; }));
  return s;
}

bool in_busiest_state(const AssemblySimulation& sim) {
  return sim.controller().machine().region<cell::kIiwaArm>().is_active<cell::PrePick>() &&
         sim.controller().report().status == concerto::control::CycleStatus::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    const bool v = i + 1 < argc;
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--paced") {
      o.paced = true;
    } else if (a == "--cycles" && v && parse_integer(argv[i + 1], o.cycles) && o.cycles > 0) {
      ++i;
    } else if (a == "--priority" && v && parse_integer(argv[i + 1], o.priority) && o.priority >= 1 && o.priority <= 99) {
      ++i;
    } else if (a == "--cpu" && v && parse_integer(argv[i + 1], o.cpu) && o.cpu >= 0) {
      ++i;
    } else if (a == "--budget-us" && v) {
      o.budget_us = std::atof(argv[++i]);
      if (!(o.budget_us > 0.0)) {
        std::cerr << "concerto-latency: --budget-us needs a positive number\n";
        return 2;
      }
    } else if (a == "--json" && v) {
      o.json = argv[++i];
    } else {
      std::cerr << "concerto-latency: unknown, incomplete or out-of-range option '" << a << "'\n" << kUsage;
      return 2;
    }
  }

  concerto::board::RealtimeResult rt;
  if (o.paced) {
    rt = concerto::board::configure_realtime({true, o.priority, o.cpu});
    std::cerr << rt.warnings;
  }

  // 1. The busiest state, warm (as the controller runs).
  std::vector<double> compute_us, wake_late_us;
  compute_us.reserve(static_cast<std::size_t>(o.cycles));
  int most_iterations = 0;
  int most_level_iterations = 0;  // of one priority level: what QpSettings::max_iterations caps
  std::uint64_t seed = 1;
  concerto::board::PeriodicClock clock(1'000'000);
  AssemblyOptions options;
  options.compute_budget_ns = 1e12;  // the tool counts overruns itself
  while (static_cast<long>(compute_us.size()) < o.cycles) {
    options.seed = seed++;
    AssemblySimulation sim(options);
    if (o.paced) clock.start();
    bool more = true;
    while (more && static_cast<long>(compute_us.size()) < o.cycles) {
      if (o.paced) wake_late_us.push_back(1e-3 * static_cast<double>(clock.wait()));
      more = sim.step();
      if (in_busiest_state(sim)) {
        compute_us.push_back(1e-3 * sim.controller().report().compute_ns);
        most_iterations = std::max(most_iterations, sim.controller().report().qp_iterations);
        most_level_iterations = std::max(most_level_iterations, sim.controller().solver().most_level_iterations());
      }
      if (!sim.controller().machine().region<cell::kIiwaArm>().is_active<cell::PrePick>() &&
          sim.controller().machine().region<cell::kIiwaArm>().entries() > 2)
        more = false;  // past the pre-pick: restart for more samples
    }
  }

  // 2. The same cycles with the solve cold: every 5th cycle's QP solved again by a solver
  //    with no working set, its time put in place of the warm solve's in that cycle's
  //    compute time. The warm start hides this bound on the solve: the most iterations a
  //    cold solve needed, the cap a controller must allow, and the cycle time at them. The
  //    run itself is not disturbed (a failed solve would be a fault event and stop the cell).
  //    The solver's cap (QpSettings::max_iterations) applies to each priority level; the
  //    most iterations one level took, warm or cold, is the cap this cell could run with,
  //    and the slowest cycle at the most iterations the time such a cap bounds.
  std::vector<double> forced_us;
  int most_cold_iterations = 0;
  int most_cold_level_iterations = 0;
  double slowest_at_most = 0.0;  // us, the slowest cycle among those at the most cold iterations
  long failed = 0;
  {
    options.seed = 1;
    AssemblySimulation sim(options);
    auto cold = std::make_unique<cell::Controller::Solver>();
    auto problem = std::make_unique<cell::Controller::Problem>();
    const long samples = std::min<long>(o.cycles / 5, 4000);
    long k = 0;
    bool more = true;
    while (more && static_cast<long>(forced_us.size()) < samples) {
      more = sim.step();
      if (!in_busiest_state(sim) || k++ % 5 != 0) continue;
      *problem = sim.controller().problem();
      cold->reset();
      const auto t0 = concerto::board::monotonic_ns();
      const concerto::qp::QpStatus status = cold->solve(*problem, concerto::qp::QpSettings{});
      const auto t1 = concerto::board::monotonic_ns();
      const auto& report = sim.controller().report();
      const double us = 1e-3 * (report.compute_ns - report.solve_ns + static_cast<double>(t1 - t0));
      forced_us.push_back(us);
      most_cold_level_iterations = std::max(most_cold_level_iterations, cold->most_level_iterations());
      failed += status == concerto::qp::QpStatus::kOptimal ? 0 : 1;
      if (cold->iterations() > most_cold_iterations) {
        most_cold_iterations = cold->iterations();
        slowest_at_most = us;
      } else if (cold->iterations() == most_cold_iterations) {
        slowest_at_most = std::max(slowest_at_most, us);
      }
    }
  }

  const Stats warm = stats_of(compute_us, o.budget_us);
  const Stats cold = stats_of(forced_us, o.budget_us);
  const Stats wake = stats_of(wake_late_us, 1e9);
  std::printf("busiest state (iiwa pre-pick: weight scaling with admittance, collision avoidance, both arms), %zu cycles%s\n",
              compute_us.size(), o.paced ? ", paced at 1 kHz" : ", unpaced");
  std::printf("  compute us: median %.2f  p99 %.2f  p99.9 %.2f  max %.2f  over %.0f us: %ld\n", warm.median, warm.p99,
              warm.p999, warm.max, o.budget_us, warm.over_budget);
  std::printf("  most QP iterations in a cycle: %d\n", most_iterations);
  std::printf("  cold solve (no warm start), %zu cycles, %ld not optimal: median %.2f  p99 %.2f  max %.2f us\n",
              forced_us.size(), failed, cold.median, cold.p99, cold.max);
  std::printf("  most iterations of a cold solve: %d, the slowest cycle at them %.2f us\n", most_cold_iterations,
              slowest_at_most);
  std::printf("  most iterations of one priority level (what the solver's cap bounds): %d warm, %d in all cold solves\n",
              most_level_iterations, most_cold_level_iterations);
  if (o.paced)
    std::printf("  wake-up lateness us: median %.2f  p99 %.2f  max %.2f; missed periods %llu; memory locked %s, SCHED_FIFO %s, pinned %s\n",
                wake.median, wake.p99, wake.max, static_cast<unsigned long long>(clock.missed()),
                rt.memory_locked ? "yes" : "no", rt.fifo ? "yes" : "no", rt.pinned ? "yes" : "no");
  if (!o.json.empty()) {
    std::ofstream j(o.json);
    j << "{\n  \"state\": \"iiwa pre-pick\",\n  \"cycles\": " << compute_us.size() << ",\n  \"paced\": " << (o.paced ? "true" : "false")
      << ",\n  \"compute_us\": {\"median\": " << warm.median << ", \"p99\": " << warm.p99 << ", \"p99_9\": " << warm.p999
      << ", \"max\": " << warm.max << ", \"budget\": " << o.budget_us << ", \"over_budget\": " << warm.over_budget
      << "},\n  \"most_iterations\": " << most_iterations << ",\n  \"cold\": {\"cycles\": " << forced_us.size()
      << ", \"not_optimal\": " << failed << ", \"median\": " << cold.median << ", \"p99\": " << cold.p99
      << ", \"max\": " << cold.max << ", \"most_iterations\": " << most_cold_iterations
      << ", \"slowest_at_most_iterations\": " << slowest_at_most << "},\n  \"most_level_iterations\": {\"warm\": "
      << most_level_iterations << ", \"cold\": " << most_cold_level_iterations << "}";
    if (o.paced)
      j << ",\n  \"wake_late_us\": {\"median\": " << wake.median << ", \"p99\": " << wake.p99 << ", \"max\": " << wake.max
        << "}, \"missed_periods\": " << clock.missed() << ", \"memory_locked\": " << (rt.memory_locked ? "true" : "false")
        << ", \"sched_fifo\": " << (rt.fifo ? "true" : "false");
    j << "\n}\n";
    if (!j) {
      std::cerr << "concerto-latency: cannot write " << o.json << "\n";
      return 1;
    }
  }
  return 0;
}
