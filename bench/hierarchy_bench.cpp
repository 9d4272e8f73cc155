// Times the strict-priority solver on a controller-shaped problem: 16 variables (14 joint
// velocities, 2 feature velocities), hard velocity bounds and 10 hard rows, level 1: six
// collision-like inequality rows, level 2: twelve weighted pose rows (two 6-D tasks),
// level 3: two progress rows, regularization at the last level. The data moves along the
// closed curve of the QP protocol (../shared/bench/README.md: 64 variants, delta 0.05,
// seed 7), J and the targets every cycle, as in a controller. Prints median and p99 per
// solve, mean iterations and failures (support/solve_timing.hpp).
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "concerto/qp/hierarchical_solver.hpp"
#include "support/solve_timing.hpp"

namespace {

constexpr int kN = 16;
constexpr int kHard = 10;
constexpr int kTasks = 20;
constexpr int kLevels = 3;
using Problem = concerto::qp::HierarchicalProblem<kN, kHard, kTasks>;
using Solver = concerto::qp::HierarchicalSolver<kN, kHard, kTasks, kLevels>;

constexpr int kVariants = 64;
constexpr double kDelta = 0.05;
constexpr int kUntimed = 200;
constexpr int kTimed = 5000;

std::vector<std::unique_ptr<Problem>> make_variants() {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const auto draw = [&](int rows, int cols) {
    Eigen::MatrixXd x(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) x(i, j) = normal(rng);
    return x;
  };
  const Eigen::MatrixXd a = draw(kHard, kN), j = draw(kTasks, kN), r = draw(kTasks, 1);
  const Eigen::MatrixXd u1_j = draw(kTasks, kN), u2_j = draw(kTasks, kN);
  const Eigen::MatrixXd u1_r = draw(kTasks, 1), u2_r = draw(kTasks, 1);
  std::vector<std::unique_ptr<Problem>> out;
  for (int k = 0; k < kVariants; ++k) {
    const double theta = 2.0 * M_PI * k / kVariants;
    const double c1 = kDelta * (std::cos(theta) - 1.0);
    const double c2 = kDelta * std::sin(theta);
    auto p = std::make_unique<Problem>();
    if (!p->resize(kN, kHard, kTasks)) return {};
    p->hard.lb.setConstant(-1.5);
    p->hard.ub.setConstant(1.5);
    p->hard.A = a;
    p->hard.lA.setConstant(-2.0);
    p->hard.uA.setConstant(2.0);
    p->J = j + c1 * u1_j + c2 * u2_j;
    const Eigen::VectorXd target = 2.0 * (r + c1 * u1_r + c2 * u2_r);
    for (int i = 0; i < kTasks; ++i) {
      if (i < 6) {  // collision-like: J x >= margin, pushing against the tasks
        p->level[i] = 1;
        p->lo[i] = 0.5 * target[i];
      } else if (i < 18) {  // two 6-D pose tasks, weights 10 and 1
        p->level[i] = 2;
        p->lo[i] = p->hi[i] = target[i];
        p->weight[i] = i < 12 ? 10.0 : 1.0;
      } else {  // progress
        p->level[i] = 3;
        p->lo[i] = p->hi[i] = target[i];
        p->weight[i] = 0.1;
      }
    }
    p->regularization = 1e-3;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace

int main() {
  const auto variants = make_variants();
  if (variants.empty()) return 1;
  auto solver = std::make_unique<Solver>();
  const concerto::qp::QpSettings settings;
  const concerto::bench::SolveFigures f = concerto::bench::time_solves(
      kUntimed, kTimed, [](int) {},
      [&](int r) { return solver->solve(*variants[static_cast<std::size_t>(r % kVariants)], settings); },
      [&] { return solver->iterations(); });
  std::printf("hierarchy 16 vars, 10 hard rows, levels 6 / 12 / 2 rows: median %.2f us, p99 %.2f us, %.1f iterations, %d failures\n",
              f.median_us, f.p99_us, f.mean_iterations, f.failures);
  return f.failures == 0 ? 0 : 1;
}
