// concerto-qp: solves QP files with concerto's dual active-set solver and prints status,
// objective, iterations, constraint violation and solve time, for checking and timing. Not RT.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "concerto/io/qp_file.hpp"
#include "concerto/qp/dual_active_set_solver.hpp"

namespace {

// The largest QP the tool solves: the solver's capacity (its storage is fixed by it).
constexpr int kMaxVariables = 128;
constexpr int kMaxRows = 512;
using Solver = concerto::qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;
using Problem = Solver::Problem;

// Untimed solves before the timed ones, so caches and branch predictors are warm.
constexpr int kWarmupSolves = 20;
constexpr int kDefaultRepeat = 200;

// Exit codes: 0 every file solved (whatever the status), 1 a file could not be read or
// is too large, 2 a usage error.
constexpr int kExitFileError = 1;
constexpr int kExitUsage = 2;

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: concerto-qp [--solution] [--repeat N] FILE...\n"
               "       concerto-qp --help\n"
               "\n"
               "Solves each QP FILE (the text format of refdata/qp: `n m`, P (n x n), q, A (m x n),\n"
               "l, u, lb, ub; minimize 0.5 x'Px + q'x s.t. l <= Ax <= u, lb <= x <= ub) with\n"
               "concerto's DualActiveSetSolver<%d, %d> and default QpSettings, cold: the working\n"
               "set is reset before every solve. %d untimed solves, then N timed ones (default %d).\n"
               "At most %d variables and %d general rows.\n"
               "\n"
               "Output on stdout, one line per file, fields separated by one space:\n"
               "  FILE        the path as given\n"
               "  STATUS      optimal | infeasible | iteration_limit | numerical_failure |\n"
               "              invalid_input | invalid_settings | inaccurate (the solver's QpStatus;\n"
               "              inaccurate: x misses a constraint beyond its tolerance or the\n"
               "              objective overflows, the data beyond double precision)\n"
               "  OBJECTIVE   0.5 x'Px + q'x at the solver's x, %%.17g (no constant term)\n"
               "  ITERATIONS  the solver's working-set changes in one solve\n"
               "  VIOLATION   max(0, lb - x, x - ub, l - Ax, Ax - u) over all bounds and rows, in the\n"
               "              problem's own units, %%.3g\n"
               "  MEDIAN_US   the median wall time of one timed solve (steady_clock), microseconds, %%.3f\n"
               "--solution    after each line, a line of the n components of x, %%.17g.\n"
               "--repeat N    N timed solves per file, N >= 1.\n"
               "\n"
               "Exit status: 0 every file was solved (a solve's status is printed, not an error);\n"
               "1 a file cannot be read, is malformed (the message names line and column) or is\n"
               "larger than the capacity (the other files are still solved); 2 usage error (no\n"
               "FILE, an unknown option, a bad N). Errors go to stderr.\n",
               kMaxVariables, kMaxRows, kWarmupSolves, kDefaultRepeat, kMaxVariables, kMaxRows);
}

// QpStatus names with blanks replaced, so every output field is one word.
std::string status_word(concerto::qp::QpStatus s) {
  std::string word = concerto::qp::to_string(s);
  std::replace(word.begin(), word.end(), ' ', '_');
  return word;
}

// A positive decimal integer, the whole argument.
std::optional<int> parse_count(std::string_view arg) {
  int value = 0;
  const char* end = arg.data() + arg.size();
  const auto [ptr, ec] = std::from_chars(arg.data(), end, value);
  if (ec != std::errc{} || ptr != end || value < 1) return std::nullopt;
  return value;
}

// Largest violation of x's bounds and rows, in the problem's units.
double max_violation(const concerto::io::QpData& d, const Eigen::VectorXd& x) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < x.size(); ++j) worst = std::max({worst, d.lb[j] - x[j], x[j] - d.ub[j]});
  const Eigen::VectorXd ax = d.A * x;
  for (Eigen::Index i = 0; i < ax.size(); ++i) worst = std::max({worst, d.l[i] - ax[i], ax[i] - d.u[i]});
  return worst;
}

struct Options {
  bool solution = false;
  int repeat = kDefaultRepeat;
  std::vector<const char*> files;
};

// Solves one file and prints its line; false when the file cannot be used.
bool solve_file(const char* file, const Options& options, Solver& solver, Problem& problem) {
  const concerto::io::QpFileResult read = concerto::io::read_qp_file(file);
  if (!read.ok()) {
    std::fprintf(stderr, "concerto-qp: %s\n", read.error.c_str());
    return false;
  }
  const concerto::io::QpData& data = *read.data;
  if (!concerto::io::copy_to_problem(data, problem)) {
    std::fprintf(stderr, "concerto-qp: %s: %d variables and %d rows exceed the capacity of %d variables and %d rows\n",
                 file, data.variables(), data.rows(), kMaxVariables, kMaxRows);
    return false;
  }
  const concerto::qp::QpSettings settings;
  std::vector<double> times_us(static_cast<std::size_t>(options.repeat));
  concerto::qp::QpStatus status = concerto::qp::QpStatus::kInvalidInput;
  for (int k = 0; k < kWarmupSolves + options.repeat; ++k) {
    solver.reset();
    const auto start = std::chrono::steady_clock::now();
    status = solver.solve(problem, settings);
    const auto stop = std::chrono::steady_clock::now();
    if (k >= kWarmupSolves) {
      times_us[static_cast<std::size_t>(k - kWarmupSolves)] =
          std::chrono::duration<double, std::micro>(stop - start).count();
    }
  }
  // Every solve was cold on the same data, so the last one stands for all.
  const auto middle = times_us.begin() + static_cast<std::ptrdiff_t>(times_us.size() / 2);
  std::nth_element(times_us.begin(), middle, times_us.end());
  double median = *middle;
  if (times_us.size() % 2 == 0) median = 0.5 * (median + *std::max_element(times_us.begin(), middle));
  const Eigen::VectorXd x = solver.x().head(data.variables());
  std::printf("%s %s %.17g %d %.3g %.3f\n", file, status_word(status).c_str(), solver.objective(), solver.iterations(),
              max_violation(data, x), median);
  if (options.solution) {
    for (Eigen::Index j = 0; j < x.size(); ++j) std::printf(j == 0 ? "%.17g" : " %.17g", x[j]);
    std::printf("\n");
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    }
  }
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    if (a == "--solution") {
      options.solution = true;
    } else if (a == "--repeat") {
      if (i + 1 == argc) {
        std::fprintf(stderr, "concerto-qp: --repeat needs a count N >= 1\n");
        return kExitUsage;
      }
      const std::optional<int> n = parse_count(argv[i + 1]);
      if (!n) {
        std::fprintf(stderr, "concerto-qp: --repeat needs a count N >= 1, found '%s'\n", argv[i + 1]);
        return kExitUsage;
      }
      options.repeat = *n;
      ++i;
    } else if (a.starts_with("-") && a.size() > 1) {
      std::fprintf(stderr, "concerto-qp: unknown option '%s' (try --help)\n", argv[i]);
      return kExitUsage;
    } else {
      options.files.push_back(argv[i]);
    }
  }
  if (options.files.empty()) {
    std::fprintf(stderr, "concerto-qp: missing FILE\n");
    print_usage(stderr);
    return kExitUsage;
  }
  // About 1.1 MB and 0.7 MB of fixed storage: on the heap, not the stack.
  const auto solver = std::make_unique<Solver>();
  const auto problem = std::make_unique<Problem>();
  bool all_read = true;
  for (const char* file : options.files) {
    all_read = solve_file(file, options, *solver, *problem) && all_read;
    std::fflush(stdout);
  }
  if (std::fflush(stdout) != 0) return kExitFileError;
  return all_read ? 0 : kExitFileError;
}
