// Times the QP solver on the QPs the cell's controller really solves (bench/data/control_qp,
// written by scripts/control_qp_data): (a) the dumped level QPs, (b) 20 consecutive cycles in
// eTaSL's slack formulation, (c) the whole prioritized stacks through HierarchicalSolver;
// cold and warm, per file and per group. Not RT: it reads files and keeps timings in vectors.
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "concerto/io/hierarchical_qp_file.hpp"
#include "concerto/io/qp_file.hpp"
#include "concerto/qp/dual_active_set_solver.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "support/allocation_counter.hpp"
#include "support/solve_timing.hpp"

namespace {

namespace bench = concerto::bench;
namespace io = concerto::io;
namespace qp = concerto::qp;

// Capacities above the cell's sizes (levels: 20 variables, 6 rows; eTaSL: 44 variables,
// 34 rows; stacks: 16 variables, 2 hard rows, 32 task rows on 2 levels).
constexpr int kMaxVariables = 64;
constexpr int kMaxRows = 128;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;
constexpr int kStackVariables = 32;
constexpr int kStackHardRows = 16;
constexpr int kStackTaskRows = 64;
constexpr int kStackLevels = 4;
using Stack = qp::HierarchicalProblem<kStackVariables, kStackHardRows, kStackTaskRows>;
using StackSolver = qp::HierarchicalSolver<kStackVariables, kStackHardRows, kStackTaskRows, kStackLevels>;

constexpr int kUntimed = 200;
constexpr int kTimed = 5000;

// The solver's counts of its work (qp_result.hpp), summed over the timed solves.
struct Counters {
  long working_set_changes = 0;
  long factorizations = 0;
  long proximal_iterations = 0;
};
template <class S>
void add_counters(const S& solver, Counters& c) {
  c.working_set_changes += solver.working_set_changes();
  c.factorizations += solver.factorizations();
  c.proximal_iterations += solver.proximal_iterations();
}

// One line of MANIFEST.txt: file cycle phase role n m sha256 objective status iterations.
struct Entry {
  std::string file;
  long cycle = 0;
  std::string phase;
  std::string role;
};

std::vector<Entry> read_manifest(const std::string& dir, std::string& error) {
  std::ifstream in(dir + "/MANIFEST.txt");
  if (!in) {
    error = dir + "/MANIFEST.txt: cannot be read (scripts/control_qp_data writes it)";
    return {};
  }
  std::vector<Entry> entries;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Entry e;
    if (!(fields >> e.file >> e.cycle >> e.phase >> e.role)) {
      error = dir + "/MANIFEST.txt: a line is not 'file cycle phase role ...': " + line;
      return {};
    }
    entries.push_back(e);
  }
  return entries;
}

// The file a pick is warm started from: the same name with "_prev_cycle<N-1>" for "_cycle<N>".
std::string previous_name(const Entry& pick) {
  const std::string from = "_cycle" + std::to_string(pick.cycle) + "_";
  const std::string to = "_prev_cycle" + std::to_string(pick.cycle - 1) + "_";
  std::string name = pick.file;
  const std::size_t at = name.find(from);
  return at == std::string::npos ? std::string() : name.replace(at, from.size(), to);
}

std::string base_name(const std::string& path) { return path.substr(path.find_last_of('/') + 1); }

// A timed file: its name, its problem, and the one it is warm started from (null in a sequence).
template <class P>
struct Case {
  std::string name;
  std::unique_ptr<P> problem;
  std::unique_ptr<P> previous;
};

// What one group and start measured.
struct GroupResult {
  std::string group;
  std::string start;
  std::vector<std::string> files;
  std::vector<bench::SolveFigures> per_file;
  bench::SolveFigures all;
  double allocations_per_solve = 0.0;
  Counters counters;  // sums over the timed solves
};

// Runs untimed + timed solves cycling over `count` files (solve r on file r % count):
// prepare(r) before the clock, solve(r) timed, then, clock stopped, `after` (the counters)
// and iterations(). Figures per file and over all; allocations over every solve.
template <class Prepare, class Solve, class Iterations, class After>
GroupResult measure(const std::string& group, const std::string& start, const std::vector<std::string>& names,
                    int count, Prepare prepare, Solve solve, Iterations iterations, After after) {
  GroupResult g;
  g.group = group;
  g.start = start;
  g.files = names;
  std::vector<bench::SolveSample> samples;
  samples.reserve(kTimed);
  std::uint64_t allocations = 0;
  {
    const concerto::test::CountingScope scope;
    bench::sample_solves(
        kUntimed, kTimed, prepare,
        solve,
        [&] {  // after the clock stopped, timed solves only
          after(g.counters);
          return iterations();
        },
        samples);
    allocations = scope.allocations();
  }
  g.allocations_per_solve = static_cast<double>(allocations) / static_cast<double>(kUntimed + kTimed);
  g.all = bench::summarize(samples);
  for (int f = 0; f < count; ++f)
    g.per_file.push_back(bench::summarize(samples, [&](const bench::SolveSample& s) { return s.run % count == f; }));
  return g;
}

// (a) level files or (c)-like pairs: solve r is file r % count; warm: its previous cycle
// solved first (untimed), cold: reset first.
template <class S, class P>
GroupResult run_pairs(const std::string& group, const std::vector<Case<P>>& cases, bool warm) {
  auto solver = std::make_unique<S>();
  const qp::QpSettings settings;
  const int count = static_cast<int>(cases.size());
  std::vector<std::string> names;
  for (const auto& c : cases) names.push_back(c.name);
  return measure(
      group, warm ? "warm" : "cold", names, count,
      [&](int r) {
        solver->reset();
        if (warm) (void)solver->solve(*cases[static_cast<std::size_t>(r % count)].previous, settings);
      },
      [&](int r) { return solver->solve(*cases[static_cast<std::size_t>(r % count)].problem, settings); },
      [&] { return solver->iterations(); }, [&](Counters& c) { add_counters(*solver, c); });
}

// (b) the eTaSL sequence: warm, each file from the one before it (the first of each pass
// solved untimed after a reset); cold, each after a reset. Files 2..count timed.
GroupResult run_sequence(const std::vector<Case<Problem>>& cases, bool warm) {
  auto solver = std::make_unique<Solver>();
  const qp::QpSettings settings;
  const int timed_files = static_cast<int>(cases.size()) - 1;
  std::vector<std::string> names;
  for (std::size_t k = 1; k < cases.size(); ++k) names.push_back(cases[k].name);
  const auto index = [&](int r) { return 1 + r % timed_files; };
  return measure(
      "b_etasl_sequence", warm ? "warm" : "cold", names, timed_files,
      [&](int r) {
        if (!warm) {
          solver->reset();
        } else if (index(r) == 1) {
          solver->reset();
          (void)solver->solve(*cases[0].problem, settings);
        }
      },
      [&](int r) { return solver->solve(*cases[static_cast<std::size_t>(index(r))].problem, settings); },
      [&] { return solver->iterations(); }, [&](Counters& c) { add_counters(*solver, c); });
}

template <class P, class Read, class Copy>
bool load(const std::string& dir, const std::string& file, Read read, Copy copy, std::unique_ptr<P>& out,
          std::string& error) {
  const auto r = read(dir + "/" + file);
  if (!r.ok()) {
    error = r.error;
    return false;
  }
  out = std::make_unique<P>();
  if (!copy(*r.data, *out)) {
    error = dir + "/" + file + ": larger than the bench's capacity";
    return false;
  }
  return true;
}

bool load_qp(const std::string& dir, const std::string& file, std::unique_ptr<Problem>& out, std::string& error) {
  return load(
      dir, file, [](const std::string& p) { return io::read_qp_file(p); },
      [](const io::QpData& d, Problem& p) { return io::copy_to_problem(d, p); }, out, error);
}
bool load_stack(const std::string& dir, const std::string& file, std::unique_ptr<Stack>& out, std::string& error) {
  return load(
      dir, file, [](const std::string& p) { return io::read_hierarchical_qp_file(p); },
      [](const io::HierarchicalQpData& d, Stack& p) { return io::copy_to_problem(d, p); }, out, error);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

void print_text(const std::vector<GroupResult>& results) {
  std::printf("%-44s %-5s %10s %10s %10s %8s %8s %8s", "group / file", "start", "median_us", "p99_us", "max_us", "iters",
              "failures", "allocs");
  std::printf(" %8s %8s %8s", "ws_chg", "factor", "prox");
  std::printf("\n");
  for (const GroupResult& g : results) {
    const auto row = [&](const std::string& name, const bench::SolveFigures& f, bool group_row) {
      std::printf("%-44s %-5s %10.3f %10.2f %10.2f %8.2f %8d", name.c_str(), g.start.c_str(), f.median_us, f.p99_us,
                  f.max_us, f.mean_iterations, f.failures);
      if (group_row) {
        std::printf(" %8.3f", g.allocations_per_solve);
        std::printf(" %8.2f %8.2f %8.2f", double(g.counters.working_set_changes) / f.solves,
                    double(g.counters.factorizations) / f.solves, double(g.counters.proximal_iterations) / f.solves);
      }
      std::printf("\n");
    };
    row(g.group + " (all files)", g.all, true);
    for (std::size_t k = 0; k < g.files.size(); ++k) row("  " + g.files[k], g.per_file[k], false);
  }
}

void print_figures_json(const bench::SolveFigures& f) {
  std::printf("\"solves\": %d, \"median_us\": %.3f, \"p99_us\": %.3f, \"max_us\": %.3f, \"mean_iterations\": %.3f, "
              "\"failures\": %d",
              f.solves, f.median_us, f.p99_us, f.max_us, f.mean_iterations, f.failures);
}

void print_json(const std::vector<GroupResult>& results, const std::string& cpu) {
  std::printf("{\"cpu\": \"%s\", \"untimed\": %d, \"timed\": %d, \"groups\": [\n", cpu.c_str(), kUntimed, kTimed);
  for (std::size_t i = 0; i < results.size(); ++i) {
    const GroupResult& g = results[i];
    std::printf("  {\"group\": \"%s\", \"start\": \"%s\", ", g.group.c_str(), g.start.c_str());
    print_figures_json(g.all);
    std::printf(", \"allocations_per_solve\": %.3f", g.allocations_per_solve);
    std::printf(", \"working_set_changes\": %ld, \"factorizations\": %ld, \"proximal_iterations\": %ld",
                g.counters.working_set_changes, g.counters.factorizations, g.counters.proximal_iterations);
    std::printf(", \"files\": [\n");
    for (std::size_t k = 0; k < g.files.size(); ++k) {
      std::printf("    {\"file\": \"%s\", ", g.files[k].c_str());
      print_figures_json(g.per_file[k]);
      std::printf("}%s\n", k + 1 < g.files.size() ? "," : "");
    }
    std::printf("  ]}%s\n", i + 1 < results.size() ? "," : "");
  }
  std::printf("]}\n");
}

constexpr const char* kUsage =
    "usage: control_qp_bench [--json] [--cpu NAME] [DIR]\n"
    "Times concerto's QP solver on the control QPs of DIR (default: the source tree's\n"
    "bench/data/control_qp, from scripts/control_qp_data; its MANIFEST.txt lists the files):\n"
    "  a_level1, a_level2   each picked cycle's level QP (levels/, DualActiveSetSolver<64, 128>);\n"
    "                       warm: the previous cycle's same level solved first (untimed)\n"
    "  b_etasl_sequence     the 20 consecutive synchronized cycles in eTaSL's slack form (etasl/);\n"
    "                       warm: each from the one before, in order (cycles 2..20 timed)\n"
    "  c_stack              each picked cycle's whole stack (stack/) through HierarchicalSolver;\n"
    "                       warm: the previous cycle's stack solved first (untimed)\n"
    "cold: reset() before each timed solve. Per group and start: 200 untimed, then 5000 timed\n"
    "solves cycling over the group's files, each clocked alone (steady_clock); median, p99,\n"
    "max (us), mean iterations, failures (not kOptimal), heap allocations per solve, per\n"
    "group and per file; the solver's working-set changes, factorizations and proximal\n"
    "iterations per solve where it counts them. --json: the same as one JSON object.\n"
    "--cpu NAME: the CPU named in the output (default: /proc/cpuinfo's model name).\n";

}  // namespace

int main(int argc, char** argv) {
  bool json = false;
  std::string cpu;
  std::string dir = CONCERTO_CONTROL_QP_DATA;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--help") {
      std::printf("%s", kUsage);
      return 0;
    } else if (arg == "--json") {
      json = true;
    } else if (arg == "--cpu" && a + 1 < argc) {
      cpu = argv[++a];
    } else if (!arg.empty() && arg[0] != '-') {
      dir = arg;
    } else {
      std::fprintf(stderr, "control_qp_bench: unknown or incomplete option '%s'\n%s", arg.c_str(), kUsage);
      return 2;
    }
  }
  if (cpu.empty()) cpu = cpu_model();
  // Positive control of the allocation count: one allocation in a scope counts as one.
  {
    const concerto::test::CountingScope scope;
    const auto probe = std::make_unique<int>(1);
    concerto::test::escape(probe.get());
    if (scope.allocations() != 1) {
      std::fprintf(stderr, "control_qp_bench: the allocation counter is not counting (%llu for one allocation)\n",
                   static_cast<unsigned long long>(scope.allocations()));
      return 1;
    }
  }
  std::string error;
  const std::vector<Entry> entries = read_manifest(dir, error);
  if (!error.empty()) {
    std::fprintf(stderr, "control_qp_bench: %s\n", error.c_str());
    return 1;
  }
  std::vector<Case<Problem>> level_cases[2];
  std::vector<Case<Problem>> etasl_cases;
  std::vector<Case<Stack>> stack_cases;
  std::vector<std::pair<long, std::string>> window;
  for (const Entry& e : entries) {
    if (e.role == "window") {
      window.emplace_back(e.cycle, e.file);
      continue;
    }
    if (e.role != "pick") continue;
    const std::string previous = previous_name(e);
    bool ok = false;
    if (e.file.rfind("stack/", 0) == 0) {
      Case<Stack> c{base_name(e.file), nullptr, nullptr};
      ok = load_stack(dir, e.file, c.problem, error) && load_stack(dir, previous, c.previous, error);
      if (ok) stack_cases.push_back(std::move(c));
    } else {
      const bool level1 = e.file.find("_level1.txt") != std::string::npos;
      Case<Problem> c{base_name(e.file), nullptr, nullptr};
      ok = load_qp(dir, e.file, c.problem, error) && load_qp(dir, previous, c.previous, error);
      if (ok) level_cases[level1 ? 0 : 1].push_back(std::move(c));
    }
    if (!ok) {
      std::fprintf(stderr, "control_qp_bench: %s\n", error.c_str());
      return 1;
    }
  }
  std::sort(window.begin(), window.end());
  for (const auto& [cycle, file] : window) {
    Case<Problem> c{base_name(file), nullptr, nullptr};
    if (!load_qp(dir, file, c.problem, error)) {
      std::fprintf(stderr, "control_qp_bench: %s\n", error.c_str());
      return 1;
    }
    etasl_cases.push_back(std::move(c));
  }
  if (level_cases[0].empty() || level_cases[1].empty() || etasl_cases.size() < 2 || stack_cases.empty()) {
    std::fprintf(stderr, "control_qp_bench: %s/MANIFEST.txt lists no files of some group\n", dir.c_str());
    return 1;
  }

  std::vector<GroupResult> results;
  for (const bool warm : {false, true}) {
    results.push_back(run_pairs<Solver>("a_level1", level_cases[0], warm));
    results.push_back(run_pairs<Solver>("a_level2", level_cases[1], warm));
    results.push_back(run_sequence(etasl_cases, warm));
    results.push_back(run_pairs<StackSolver>("c_stack", stack_cases, warm));
  }
  if (json) {
    print_json(results, cpu);
  } else {
    std::printf("control QPs of %s on %s; %d untimed + %d timed solves per group and start\n", dir.c_str(), cpu.c_str(),
                kUntimed, kTimed);
    print_text(results);
  }
  int failures = 0;
  for (const GroupResult& g : results) failures += g.all.failures;
  return failures == 0 ? 0 : 1;
}
