// The QP solver where the data's magnitudes run far apart (issue 15): no answer is "optimal"
// with a constraint violated beyond its tolerance or a non-finite objective, whatever the
// scale; problems whose data lie within 1e-8..1e8 are still solved to scaled KKT residuals
// below 1e-8.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "concerto/io/qp_file.hpp"
#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/constraint_violation.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 30;
constexpr int kMaxRows = 60;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

// The default settings' tolerance, which tolerance_excess() measures against.
const double kPrimalTolerance = qp::QpSettings{}.primal_tolerance;

// Bytes given as hexadecimal digits, two per byte.
std::string from_hex(const std::string& hex) {
  std::string bytes;
  for (std::size_t i = 0; i + 1 < hex.size(); i += 2) bytes += static_cast<char>(std::stoi(hex.substr(i, 2), nullptr, 16));
  return bytes;
}

// A QP in the text format of lib/qp_file.cpp, read and copied into a Problem.
std::unique_ptr<Problem> problem_from_text(const std::string& text) {
  const io::QpFileResult read = io::parse_qp_text(text, "issue-15");
  EXPECT_TRUE(read.ok()) << read.error;
  auto p = std::make_unique<Problem>();
  if (read.ok()) {
    EXPECT_TRUE(io::copy_to_problem(*read.data, *p));
  }
  return p;
}

// What every answer of the solver must satisfy, whatever the data: an optimal one meets each
// constraint within its tolerance (constraint_violation.hpp) and has a finite objective.
void expect_never_falsely_optimal(const Problem& p, const Solver& s, qp::QpStatus status, const std::string& what) {
  if (status != qp::QpStatus::kOptimal) return;
  const ToleranceExcess e = tolerance_excess(p, s.x(), kPrimalTolerance);
  EXPECT_LE(e.worst, 1.0) << what << ": optimal, but " << e;
  EXPECT_TRUE(std::isfinite(s.objective())) << what << ": optimal with objective " << s.objective();
}

// ---- the cases of the issue --------------------------------------------------------------------

// The file: two variables, H = I, f = 0, lb = ub = 1e155. The only point is
// x = (1e155, 1e155), whose objective 0.5 x'x = 1e310 is beyond double: not optimal. The
// solver had said optimal with x = (1e155, 0): its rounding floor, eps times |w| = 1.4e155,
// overflowed in the square of the norm, so no bound counted as violated after the first.
TEST(Scaling, EqualBoundsAt1e155AreNotOptimal) {
  const std::string text =
      from_hex("3220300a3120300a3020310a3020300a31653135352031653135350a31653135352031653135350a");
  ASSERT_EQ(text, "2 0\n1 0\n0 1\n0 0\n1e155 1e155\n1e155 1e155\n");
  const auto p = problem_from_text(text);
  ASSERT_EQ(p->variables(), 2);
  auto solver = std::make_unique<Solver>();
  const qp::QpStatus status = solver->solve(*p, qp::QpSettings{});
  EXPECT_EQ(status, qp::QpStatus::kInaccurate) << qp::to_string(status) << ", x " << solver->x().transpose()
                                               << ", objective " << solver->objective();
  expect_never_falsely_optimal(*p, *solver, status, "lb = ub = 1e155");
}

// The same at 1e150, where the objective 1e300 is a double: solved exactly.
TEST(Scaling, EqualBoundsAt1e150AreSolvedExactly) {
  const auto p = problem_from_text("2 0\n1 0\n0 1\n0 0\n1e150 1e150\n1e150 1e150\n");
  auto solver = std::make_unique<Solver>();
  ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_EQ(solver->x()[0], 1e150);
  EXPECT_EQ(solver->x()[1], 1e150);
  EXPECT_NEAR(solver->objective(), 1e300, 1e-15 * 1e300);
}

// f about 1e308: the solver had answered optimal in every case below, with an objective of
// NaN (inf - inf) and x = -f / h far outside its bounds (the floor overflowed with |v|).
// Where the objective overflows, or the scaled form cannot hold the data, the answer is
// kInaccurate now; where it can, the exact solution.
TEST(Scaling, ObjectiveNear1e308IsNeverOptimalWhenItOverflows) {
  struct Case {
    double h;      // H = h I
    double f;      // f = (f, f)
    double bound;  // |x_j| <= bound
    bool optimal;  // expected: x = clamp(-f / h) exactly, its objective a double
  };
  const Case cases[] = {
      {1.0, -1.7e308, 2.0, false},         // x = 2: the objective 4 - 6.8e308 overflows
      {2.0, 1e308, qp::kInfinity, false},  // x = -5e307: -2.5e615
      {1.0, 5e307, 1e300, false},          // x = -1e300: 0.5 x'x overflows
      {1e300, 1e308, 2.0, false},          // x = -2: f'x = -4e308 overflows
      // x = -0.5 and the objective 0.25 - 1e308 are doubles, but the least-distance form has
      // no room left: v = R^-T f = (1e308, 1e308), and |v| overflows. Refused.
      {1.0, 1e308, 0.5, false},
      {1e300, 1e308, 0.5, true},     // x = -0.5: 2.5e299 - 1e308
      {1e300, -1.7e308, 0.5, true},  // x = 0.5
      {2.0, 5e307, 0.5, true},       // x = -0.5: 0.5 - 5e307
  };
  auto solver = std::make_unique<Solver>();
  Problem p;
  for (const Case& c : cases) {
    for (int rows : {0, 1}) {
      ASSERT_TRUE(p.resize(2, rows));
      p.H.diagonal().setConstant(c.h);
      p.f.setConstant(c.f);
      p.lb.setConstant(-c.bound);
      p.ub.setConstant(c.bound);
      if (rows == 1) {  // a row that never binds: -1 <= x0 - x1 <= 1
        p.A << 1.0, -1.0;
        p.lA[0] = -1.0;
        p.uA[0] = 1.0;
      }
      solver->reset();
      const qp::QpStatus status = solver->solve(p, qp::QpSettings{});
      char what[96];
      std::snprintf(what, sizeof what, "h %g, f %g, bound %g, rows %d", c.h, c.f, c.bound, rows);
      expect_never_falsely_optimal(p, *solver, status, what);
      if (c.optimal) {  // solved exactly
        ASSERT_EQ(status, qp::QpStatus::kOptimal) << what << ": " << qp::to_string(status);
        const double x = std::clamp(-c.f / c.h, -c.bound, c.bound);
        EXPECT_EQ(solver->x()[0], x) << what;
        EXPECT_EQ(solver->x()[1], x) << what;
        const double objective = 2.0 * (0.5 * c.h * x * x + c.f * x);
        EXPECT_NEAR(solver->objective(), objective, 1e-15 * std::abs(objective)) << what;
      } else {
        EXPECT_EQ(status, qp::QpStatus::kInaccurate) << what << ": " << qp::to_string(status) << ", objective "
                                                     << solver->objective();
      }
    }
  }
}

// ---- seeded random problems far outside the normal range -------------------------------------

double power_of_ten(std::mt19937_64& rng, double lowest, double highest) {
  return std::pow(10.0, std::uniform_real_distribution<double>(lowest, highest)(rng));
}

// Four ways of spreading a random problem (make_random_qp, up to 20 variables and 40 rows,
// cond(H) to 1e4) over 1e-150..1e150:
enum class Spread : int {
  kBounds,     // each bound pair and each row's bound pair times its own 10^U(-150, 150): the
               // issue's drill; most become infeasible, the solution is not known
  kUnits,      // a change of units (rescale_qp): objective times 10^U(-100, 100), variables
               // 10^U(-25, 25), rows 10^U(-100, 100), every entry within 1e-150..1e150;
               // feasible, its solution known
  kSolution,   // x*, f and every bound times one 10^U(-150, 150), H as it is; feasible
  kObjective,  // H times 10^U(-150, 150) and f times another: a different convex problem
};
constexpr Spread kSpreads[] = {Spread::kBounds, Spread::kUnits, Spread::kSolution, Spread::kObjective};

const char* name(Spread s) {
  switch (s) {
    case Spread::kBounds: return "bounds";
    case Spread::kUnits: return "units";
    case Spread::kSolution: return "solution";
    case Spread::kObjective: return "objective";
  }
  return "?";
}

// Spreads `p` by `s` in place; true when every factor applied lies within 1e-8..1e8 (the
// problem is then of the normal range).
bool spread(Spread s, std::mt19937_64& rng, Problem& p, KnownSolution& known) {
  const int n = p.variables();
  const int m = p.rows();
  const auto within_normal_range = [](double factor) { return factor >= 1e-8 && factor <= 1e8; };
  bool normal = true;
  switch (s) {
    case Spread::kBounds:
      for (int c = 0; c < n + m; ++c) {
        const double factor = power_of_ten(rng, -150.0, 150.0);
        normal = normal && within_normal_range(factor);
        if (c < n) {
          p.lb[c] *= factor;
          p.ub[c] *= factor;
        } else {
          p.lA[c - n] *= factor;
          p.uA[c - n] *= factor;
        }
      }
      return normal;
    case Spread::kUnits: {
      QpScaling scaling;
      scaling.objective = power_of_ten(rng, -100.0, 100.0);
      scaling.variable.resize(n);
      scaling.row.resize(m);
      for (int j = 0; j < n; ++j) scaling.variable[j] = power_of_ten(rng, -25.0, 25.0);
      for (int i = 0; i < m; ++i) scaling.row[i] = power_of_ten(rng, -100.0, 100.0);
      rescale_qp(scaling, p, known);
      // The factors of H (sigma d_j d_k), f (sigma d_j), A (r_i d_j) and the bounds (1 / d_j, r_i).
      const double d_min = n > 0 ? scaling.variable.minCoeff() : 1.0;
      const double d_max = n > 0 ? scaling.variable.maxCoeff() : 1.0;
      const double r_min = m > 0 ? scaling.row.minCoeff() : 1.0;
      const double r_max = m > 0 ? scaling.row.maxCoeff() : 1.0;
      for (const double factor : {scaling.objective * d_min * d_min, scaling.objective * d_max * d_max,
                                  scaling.objective * d_min, scaling.objective * d_max, r_min * d_min, r_max * d_max,
                                  1.0 / d_min, 1.0 / d_max, r_min, r_max})
        normal = normal && within_normal_range(factor);
      return normal;
    }
    case Spread::kSolution: {
      const double factor = power_of_ten(rng, -150.0, 150.0);
      p.f *= factor;
      p.lb *= factor;
      p.ub *= factor;
      p.lA *= factor;
      p.uA *= factor;
      return within_normal_range(factor);
    }
    case Spread::kObjective: {
      const double h = power_of_ten(rng, -150.0, 150.0);
      const double f = power_of_ten(rng, -150.0, 150.0);
      p.H *= h;
      p.f *= f;
      return within_normal_range(h) && within_normal_range(f);
    }
  }
  return false;
}

// 6,000 problems (1,500 per spread). Every answer: never optimal beyond a tolerance, never
// invalid input (the data are valid), never infeasible where the problem is feasible by
// construction and of the normal range, and optimal wherever the spread left the problem
// in the normal range with a known solution (so a solver that refused everything fails).
// The counts of each status are printed per spread.
TEST(Scaling, NoOptimalAnswerMissesAConstraintAt1e150) {
  auto p = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  RandomQpOptions o;
  o.max_variables = 20;
  o.max_rows = 40;
  o.max_log10_cond = 4.0;
  KnownSolution known;
  int optimal_total = 0;
  for (const Spread s : kSpreads) {
    std::map<std::string, int> counts;
    int normal_range = 0;
    double worst_excess = 0.0;
    int false_optimal = 0;  // optimal beyond a tolerance or with a non-finite objective
    int failures = 0;
    for (int k = 0; k < 1500 && failures < 10; ++k) {
      const std::uint64_t seed = 15000000 + 100000 * static_cast<std::uint64_t>(s) + static_cast<std::uint64_t>(k);
      std::mt19937_64 rng(seed);
      ASSERT_TRUE(make_random_qp(rng, o, *p, known));
      const bool normal = spread(s, rng, *p, known);
      normal_range += normal ? 1 : 0;
      solver->reset();
      const qp::QpStatus status = solver->solve(*p, qp::QpSettings{});
      ++counts[qp::to_string(status)];
      const std::string what = std::string(name(s)) + " seed " + std::to_string(seed);
      const bool optimal = status == qp::QpStatus::kOptimal;
      const double excess = optimal ? tolerance_excess(*p, solver->x(), kPrimalTolerance).worst : 0.0;
      const bool known_feasible = s == Spread::kUnits || s == Spread::kSolution;
      const bool falsely_optimal = optimal && (!(excess <= 1.0) || !std::isfinite(solver->objective()));
      false_optimal += falsely_optimal ? 1 : 0;
      const bool bad = falsely_optimal ||
                       status == qp::QpStatus::kInvalidInput || status == qp::QpStatus::kInvalidSettings ||
                       (normal && known_feasible && !optimal);
      if (bad) {
        ++failures;
        ADD_FAILURE() << what << " (n " << p->variables() << ", m " << p->rows() << ", every factor within 1e-8..1e8: "
                      << normal << "): " << qp::to_string(status) << ", violation / tolerance " << excess
                      << ", objective " << solver->objective();
      }
      if (optimal) {
        worst_excess = std::max(worst_excess, excess);
        ++optimal_total;
      }
    }
    std::printf("%-9s 1500 problems (%d with every factor within 1e-8..1e8):", name(s), normal_range);
    for (const auto& [status, count] : counts) std::printf(" %s %d,", status.c_str(), count);
    std::printf(" optimal beyond a tolerance %d, worst violation / tolerance of an optimal answer %.3g\n",
                false_optimal, worst_excess);
  }
  EXPECT_GT(optimal_total, 3000) << "most answers must still be solutions";
}

// ---- the normal range: data within 1e-8..1e8 ---------------------------------------------------

// The largest magnitude of the finite entries of v (0 when there are none).
template <typename Vector>
double largest_finite(const Vector& v) {
  double largest = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) largest = std::max(largest, std::abs(v[i]));
  return largest;
}

// Whether the data's scales lie within 1e-8..1e8: the largest |entry| of H, of f, of A and of
// the finite bounds each in [1e-8, 1e8] (or zero: f = 0, no rows, no finite bound).
bool data_within_normal_range(const Problem& p) {
  const double largest[] = {p.H.cwiseAbs().maxCoeff(), p.f.cwiseAbs().maxCoeff(),
                            p.rows() > 0 ? p.A.cwiseAbs().maxCoeff() : 0.0,
                            std::max({largest_finite(p.lb), largest_finite(p.ub), largest_finite(p.lA), largest_finite(p.uA)})};
  for (const double v : largest)
    if (v != 0.0 && !(v >= 1e-8 && v <= 1e8)) return false;
  return true;
}

// 2,000 problems of make_random_qp (1-30 variables, 0-60 rows, cond(H) 1 to 1e8 before the
// change of units; degenerate, duplicate, dependent and equality rows, infinite bounds)
// after a change of units (rescale_qp) with the objective times 10^U(-4, 4), each variable's
// unit 10^U(-2, 2), each row times 10^U(-6, 6), drawn again until the data's scales lie
// within 1e-8..1e8 (data_within_normal_range()). Every one must be optimal with every scaled
// KKT residual below 1e-8. The change of units spreads H's spectrum (cond(D H D) reaches
// about 1e14; the range is measured on every 20th problem and printed); the least-distance
// form does not see it, its normals and scaled bounds being the same in any units.
TEST(Scaling, NormalRangeIsSolvedToKktTolerance) {
  auto base = std::make_unique<Problem>();
  auto p = std::make_unique<Problem>();
  auto solver = std::make_unique<Solver>();
  RandomQpOptions o;
  o.max_variables = kMaxVariables;
  o.max_rows = kMaxRows;
  KnownSolution base_known;
  KnownSolution known;
  double worst_kkt = 0.0;
  double min_cond = qp::kInfinity;
  double max_cond = 0.0;
  double min_factor = qp::kInfinity;  // of the factors applied to the entries (sigma d_j d_k, ...)
  double max_factor = 0.0;
  int redraws = 0;
  int failures = 0;
  for (int k = 0; k < 2000 && failures < 10; ++k) {
    const std::uint64_t seed = 16000000 + static_cast<std::uint64_t>(k);
    std::mt19937_64 rng(seed);
    ASSERT_TRUE(make_random_qp(rng, o, *base, base_known));
    const int n = base->variables();
    const int m = base->rows();
    QpScaling scaling;
    scaling.variable.resize(n);
    scaling.row.resize(m);
    bool drawn = false;
    for (int attempt = 0; attempt < 1000 && !drawn; ++attempt) {
      scaling.objective = power_of_ten(rng, -4.0, 4.0);
      for (int j = 0; j < n; ++j) scaling.variable[j] = power_of_ten(rng, -2.0, 2.0);
      for (int i = 0; i < m; ++i) scaling.row[i] = power_of_ten(rng, -6.0, 6.0);
      *p = *base;
      known = base_known;
      rescale_qp(scaling, *p, known);
      drawn = data_within_normal_range(*p);
      redraws += drawn ? 0 : 1;
    }
    ASSERT_TRUE(drawn) << "seed " << seed << ": no change of units within 1e-8..1e8 in 1000 draws";
    const double d_min = scaling.variable.minCoeff();
    const double d_max = scaling.variable.maxCoeff();
    min_factor = std::min({min_factor, scaling.objective * d_min * d_min, 1.0 / d_max});
    max_factor = std::max({max_factor, scaling.objective * d_max * d_max, 1.0 / d_min});
    if (m > 0) {
      min_factor = std::min({min_factor, scaling.row.minCoeff() * d_min});
      max_factor = std::max({max_factor, scaling.row.maxCoeff() * d_max});
    }
    if (k % 20 == 0 && n > 1) {  // the spectrum of every 20th (an eigensolve each)
      const Eigen::VectorXd eig =
          Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Eigen::MatrixXd(p->H), Eigen::EigenvaluesOnly).eigenvalues();
      min_cond = std::min(min_cond, eig.maxCoeff() / eig.minCoeff());
      max_cond = std::max(max_cond, eig.maxCoeff() / eig.minCoeff());
    }
    solver->reset();
    const qp::QpStatus status = solver->solve(*p, qp::QpSettings{});
    const KktResiduals kkt = kkt_residuals(*p, solver->x(), solver->row_multipliers(), solver->bound_multipliers());
    worst_kkt = std::max(worst_kkt, kkt.worst());
    if (status != qp::QpStatus::kOptimal || !(kkt.worst() <= 1e-8)) {
      ++failures;
      ADD_FAILURE() << "seed " << seed << " (n " << n << ", m " << m << ", cond before the units " << known.cond
                    << "): " << qp::to_string(status) << ", " << kkt;
    }
  }
  std::printf("normal range: 2000 problems (%d redraws), factors on the entries %.1e to %.1e, cond(H) %.1e to %.1e "
              "(every 20th), worst KKT %.2e\n",
              redraws, min_factor, max_factor, min_cond, max_cond, worst_kkt);
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace concerto::test
