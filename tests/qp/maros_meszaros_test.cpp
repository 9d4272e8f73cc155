// The QP solver on the Maros-Meszaros problems of ../shared/refdata/qp (published optima in
// OPTIMA.txt) and the two benchmark problems of ../shared/bench: status, objective and KKT.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"
#include "support/shared_data.hpp"

namespace concerto::test {
namespace {

// DUALC5 has the most rows (278), the benchmark problem b the most variables (30).
constexpr int kMaxVariables = 32;
constexpr int kMaxRows = 280;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

// The KKT residuals (kkt_residuals.hpp) a reference problem must meet. These problems are
// badly scaled (DUALC: entries up to 1e4, bounds at 1e2) and several have only positive
// semidefinite P, solved by proximal iterations that stop at a step of 1e-7 |x|.
constexpr double kKktTolerance = 1e-8;

struct Outcome {
  qp::QpStatus status = qp::QpStatus::kInvalidInput;
  double objective = 0.0;
  KktResiduals kkt;
  int iterations = 0;
};

// Reads and solves one file; the objective is recomputed here from the data, not taken
// from the solver.
Outcome solve_file(const std::filesystem::path& path) {
  auto problem = std::make_unique<Problem>();
  std::string error;
  Outcome out;
  EXPECT_TRUE(read_qp_text(path, *problem, error)) << error;
  auto solver = std::make_unique<Solver>();
  out.status = solver->solve(*problem, qp::QpSettings{});
  const auto& x = solver->x();
  if (x.size() == problem->variables()) {
    out.objective = 0.5 * x.dot(problem->H * x) + problem->f.dot(x);
    EXPECT_NEAR(solver->objective(), out.objective, 1e-9 * std::max(1.0, std::abs(out.objective)))
        << "objective() disagrees with 0.5x'Hx + f'x";
  }
  out.kkt = kkt_residuals(*problem, x, solver->row_multipliers(), solver->bound_multipliers());
  out.iterations = solver->iterations();
  return out;
}

TEST(MarosMeszaros, EveryProblemReachesThePublishedOptimum) {
  CONCERTO_REQUIRE_SHARED_FILE(optima_path, "refdata/qp/OPTIMA.txt");
  std::map<std::string, double> optima;
  std::string error;
  ASSERT_TRUE(read_optima(optima_path, optima, error)) << error;
  ASSERT_FALSE(optima.empty());

  // Every problem file has a published optimum and every optimum a file, so a problem
  // added to the folder cannot go untested.
  std::set<std::string> files;
  for (const auto& entry : std::filesystem::directory_iterator(optima_path.parent_path())) {
    const std::filesystem::path& p = entry.path();
    if (p.extension() == ".txt" && p.stem() != "OPTIMA") files.insert(p.stem().string());
  }
  for (const std::string& name : files) EXPECT_TRUE(optima.count(name) == 1) << name << " has no entry in OPTIMA.txt";

  for (const auto& [name, f_opt_minus_r] : optima) {
    SCOPED_TRACE(name);
    const std::filesystem::path path = optima_path.parent_path() / (name + ".txt");
    ASSERT_TRUE(std::filesystem::exists(path)) << "OPTIMA.txt lists " << name << " but there is no file";
    const Outcome out = solve_file(path);
    std::printf("%-8s %-10s objective %.10e (published %.10e), KKT %.1e, %d iterations\n", name.c_str(),
                qp::to_string(out.status), out.objective, f_opt_minus_r, out.kkt.worst(), out.iterations);
    EXPECT_EQ(out.status, qp::QpStatus::kOptimal) << qp::to_string(out.status);
    EXPECT_NEAR(out.objective, f_opt_minus_r, 1e-6 * std::max(1.0, std::abs(f_opt_minus_r)));
    EXPECT_LE(out.kkt.worst(), kKktTolerance) << out.kkt;
  }
}

// Optima stated in ../shared/bench/README.md (10 significant digits).
TEST(MarosMeszaros, BenchmarkProblemsReachTheirStatedOptimum) {
  const std::pair<const char*, double> problems[] = {{"bench/a_task16.txt", -0.6220359731},
                                                     {"bench/b_rand30x60.txt", -4.6862935442}};
  for (const auto& [relative, optimum] : problems) {
    SCOPED_TRACE(relative);
    CONCERTO_REQUIRE_SHARED_FILE(path, relative);
    const Outcome out = solve_file(path);
    std::printf("%-22s %-10s objective %.10e (stated %.10e), KKT %.1e, %d iterations\n", relative,
                qp::to_string(out.status), out.objective, optimum, out.kkt.worst(), out.iterations);
    EXPECT_EQ(out.status, qp::QpStatus::kOptimal) << qp::to_string(out.status);
    EXPECT_NEAR(out.objective, optimum, 1e-9 * std::max(1.0, std::abs(optimum)));
    EXPECT_LE(out.kkt.worst(), kKktTolerance) << out.kkt;
  }
}

// The reader itself: a file with a bad token or too few numbers is rejected, so a
// damaged reference file cannot pass as a problem of zeros.
TEST(MarosMeszaros, ReaderRejectsMalformedFiles) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::filesystem::path good = dir / "concerto_qp_reader_good.txt";
  const std::filesystem::path bad = dir / "concerto_qp_reader_bad.txt";
  const std::filesystem::path short_file = dir / "concerto_qp_reader_short.txt";
  {
    std::ofstream(good) << "2 1\n2 0\n0 4\n1 -1\n1 1\n-inf\n3\n0 -inf\ninf 5\n";
    std::ofstream(bad) << "2 1\n2 0\n0 4\n1 -1\n1 1\n-inf\n3\n0 -inf\ninf 5x\n";
    std::ofstream(short_file) << "2 1\n2 0\n0 4\n1 -1\n1 1\n-inf\n3\n0 -inf\ninf\n";
  }
  auto problem = std::make_unique<Problem>();
  std::string error;
  ASSERT_TRUE(read_qp_text(good, *problem, error)) << error;
  EXPECT_EQ(problem->variables(), 2);
  EXPECT_EQ(problem->rows(), 1);
  EXPECT_EQ(problem->H(1, 1), 4.0);
  EXPECT_EQ(problem->f[1], -1.0);
  EXPECT_EQ(problem->lA[0], -qp::kInfinity);
  EXPECT_EQ(problem->uA[0], 3.0);
  EXPECT_EQ(problem->lb[1], -qp::kInfinity);
  EXPECT_EQ(problem->ub[0], qp::kInfinity);
  EXPECT_EQ(problem->ub[1], 5.0);
  EXPECT_FALSE(read_qp_text(bad, *problem, error));
  EXPECT_FALSE(read_qp_text(short_file, *problem, error));
  auto small = std::make_unique<qp::QpProblem<1, 1>>();
  EXPECT_FALSE(read_qp_text(good, *small, error)) << "2 variables fit a capacity of 1";
  std::filesystem::remove(good);
  std::filesystem::remove(bad);
  std::filesystem::remove(short_file);
}

}  // namespace
}  // namespace concerto::test
