// QpSettings::check() names the setting outside its range, and both solvers refuse such
// settings with kInvalidSettings (both solve paths, x of the problem's size) instead of
// iterating on them: a NaN tolerance had given "optimal" with a bound violated by 1.

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "concerto/qp/hierarchical_solver.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "qp/constraint_violation.hpp"

namespace concerto::test {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct BadSetting {
  const char* what;
  void (*apply)(qp::QpSettings&);
  qp::QpSettingsCheck expected;
};

// Each setting just outside its range on either side, NaN and infinity, one at a time.
const BadSetting kBadSettings[] = {
    {"max_iterations -1", [](qp::QpSettings& s) { s.max_iterations = -1; }, qp::QpSettingsCheck::kMaxIterations},
    {"primal_tolerance NaN", [](qp::QpSettings& s) { s.primal_tolerance = kNan; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"primal_tolerance 0", [](qp::QpSettings& s) { s.primal_tolerance = 0.0; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"primal_tolerance -1e-9", [](qp::QpSettings& s) { s.primal_tolerance = -1e-9; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"primal_tolerance 1e-16", [](qp::QpSettings& s) { s.primal_tolerance = 1e-16; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"primal_tolerance 1e-2", [](qp::QpSettings& s) { s.primal_tolerance = 1e-2; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"primal_tolerance inf", [](qp::QpSettings& s) { s.primal_tolerance = kInf; }, qp::QpSettingsCheck::kPrimalTolerance},
    {"dual_tolerance NaN", [](qp::QpSettings& s) { s.dual_tolerance = kNan; }, qp::QpSettingsCheck::kDualTolerance},
    {"dual_tolerance -1e-12", [](qp::QpSettings& s) { s.dual_tolerance = -1e-12; }, qp::QpSettingsCheck::kDualTolerance},
    {"dual_tolerance 1", [](qp::QpSettings& s) { s.dual_tolerance = 1.0; }, qp::QpSettingsCheck::kDualTolerance},
    {"pivot_tolerance NaN", [](qp::QpSettings& s) { s.pivot_tolerance = kNan; }, qp::QpSettingsCheck::kPivotTolerance},
    {"pivot_tolerance 0", [](qp::QpSettings& s) { s.pivot_tolerance = 0.0; }, qp::QpSettingsCheck::kPivotTolerance},
    {"pivot_tolerance 1e-5", [](qp::QpSettings& s) { s.pivot_tolerance = 1e-5; }, qp::QpSettingsCheck::kPivotTolerance},
    {"proximal_weight NaN", [](qp::QpSettings& s) { s.proximal_weight = kNan; }, qp::QpSettingsCheck::kProximalWeight},
    {"proximal_weight 1e-11", [](qp::QpSettings& s) { s.proximal_weight = 1e-11; }, qp::QpSettingsCheck::kProximalWeight},
    {"proximal_weight 2", [](qp::QpSettings& s) { s.proximal_weight = 2.0; }, qp::QpSettingsCheck::kProximalWeight},
    {"max_proximal_iterations -1", [](qp::QpSettings& s) { s.max_proximal_iterations = -1; },
     qp::QpSettingsCheck::kMaxProximalIterations},
    {"proximal_tolerance NaN", [](qp::QpSettings& s) { s.proximal_tolerance = kNan; }, qp::QpSettingsCheck::kProximalTolerance},
    {"proximal_tolerance 0", [](qp::QpSettings& s) { s.proximal_tolerance = 0.0; }, qp::QpSettingsCheck::kProximalTolerance},
    {"proximal_tolerance 0.5", [](qp::QpSettings& s) { s.proximal_tolerance = 0.5; }, qp::QpSettingsCheck::kProximalTolerance},
};

TEST(QpSettings, DefaultsAndTheEndsOfEachRangePass) {
  EXPECT_EQ(qp::QpSettings{}.check(), qp::QpSettingsCheck::kOk);
  static_assert(qp::QpSettings{}.check() == qp::QpSettingsCheck::kOk, "check() is constexpr");
  qp::QpSettings s;
  s.max_iterations = 0;  // stop at once: kIterationLimit, a valid request
  s.max_proximal_iterations = 0;
  s.primal_tolerance = qp::QpSettings::kSmallestTolerance;
  s.dual_tolerance = 0.0;
  s.pivot_tolerance = qp::QpSettings::kLargestPivotTolerance;
  s.proximal_weight = 1.0;
  s.proximal_tolerance = qp::QpSettings::kLargestTolerance;
  EXPECT_EQ(s.check(), qp::QpSettingsCheck::kOk);
  s.primal_tolerance = qp::QpSettings::kLargestTolerance;
  s.pivot_tolerance = qp::QpSettings::kSmallestTolerance;
  s.proximal_weight = qp::QpSettings::kSmallestProximalWeight;
  s.proximal_tolerance = qp::QpSettings::kSmallestTolerance;
  EXPECT_EQ(s.check(), qp::QpSettingsCheck::kOk);
}

TEST(QpSettings, CheckNamesTheSettingOutsideItsRange) {
  for (const BadSetting& bad : kBadSettings) {
    qp::QpSettings s;
    bad.apply(s);
    EXPECT_EQ(s.check(), bad.expected) << bad.what << ": " << qp::to_string(s.check());
    // The text names the member as it is spelled in the struct.
    const std::string name = std::string(bad.what).substr(0, std::string(bad.what).find(' '));
    EXPECT_EQ(std::string(qp::to_string(s.check())).find(name), 0u) << bad.what << ": " << qp::to_string(s.check());
  }
  // The first bad member in declaration order is the one named.
  qp::QpSettings two;
  two.proximal_tolerance = kNan;
  two.dual_tolerance = -1.0;
  EXPECT_EQ(two.check(), qp::QpSettingsCheck::kDualTolerance);
  EXPECT_STREQ(qp::to_string(qp::QpSettingsCheck::kOk), "ok");
  EXPECT_STREQ(qp::to_string(qp::QpStatus::kInvalidSettings), "invalid settings");
  EXPECT_STREQ(qp::to_string(qp::QpStatus::kInaccurate), "inaccurate");
}

// min 0.5 |x|^2 subject to x0 >= 1 (and a row x0 + x1 <= 4 that never binds): x = (1, 0).
template <typename Problem>
void one_bound_problem(Problem& p) {
  ASSERT_TRUE(p.resize(2, 1));
  p.H.setIdentity();
  p.lb[0] = 1.0;
  p.A << 1.0, 1.0;
  p.uA[0] = 4.0;
}

// The case: a NaN primal tolerance made every accepted violation NaN, so no bound
// ever counted as violated and x = 0 came back "optimal", 1 below its bound x0 >= 1.
TEST(QpSettings, NanToleranceIsRefusedNotOptimal) {
  qp::QpProblem<4, 4> p;
  one_bound_problem(p);
  qp::DualActiveSetSolver<4, 4> solver;
  qp::QpSettings nan_tolerance;
  nan_tolerance.primal_tolerance = kNan;
  const qp::QpStatus status = solver.solve(p, nan_tolerance);
  EXPECT_EQ(status, qp::QpStatus::kInvalidSettings) << qp::to_string(status);
  if (status == qp::QpStatus::kOptimal) {
    EXPECT_LE(tolerance_excess(p, solver.x(), qp::QpSettings{}.primal_tolerance).worst, 1.0)
        << "x = " << solver.x().transpose();
  }
  ASSERT_EQ(solver.solve(p, qp::QpSettings{}), qp::QpStatus::kOptimal);
  EXPECT_EQ(solver.x()[0], 1.0);
  EXPECT_EQ(solver.x()[1], 0.0);
}

// Every bad setting, on both solve paths of the dual active-set solver and on the
// hierarchical solver: kInvalidSettings, x zero with the problem's size, and the next solve
// with good settings gives the solution.
TEST(QpSettings, SolversRefuseEveryBadSetting) {
  using Solver = qp::DualActiveSetSolver<4, 4>;
  using Hierarchy = qp::HierarchicalSolver<4, 2, 2, 2>;
  auto p = std::make_unique<qp::QpProblem<4, 4>>();
  one_bound_problem(*p);
  auto h = std::make_unique<Hierarchy::Problem>();
  ASSERT_TRUE(h->resize(3, 0, 1));  // x0 + x1 + x2 = 3 on level 1, |x| <= 10
  h->hard.lb.setConstant(-10.0);
  h->hard.ub.setConstant(10.0);
  h->J.row(0) << 1.0, 1.0, 1.0;
  h->lo[0] = h->hi[0] = 3.0;
  auto solver = std::make_unique<Solver>();
  auto hierarchy = std::make_unique<Hierarchy>();
  ASSERT_EQ(hierarchy->solve(*h, qp::QpSettings{}), qp::QpStatus::kOptimal);
  const Eigen::VectorXd reference = hierarchy->x();  // the equality, less the regularization's pull
  EXPECT_NEAR(reference.sum(), 3.0, 1e-5);
  for (const BadSetting& bad : kBadSettings) {
    qp::QpSettings s;
    bad.apply(s);
    solver->reset();
    EXPECT_EQ(solver->solve(*p, s), qp::QpStatus::kInvalidSettings) << bad.what;
    EXPECT_EQ(solver->status(), qp::QpStatus::kInvalidSettings) << bad.what;
    EXPECT_EQ(solver->x().size(), 2) << bad.what;
    EXPECT_TRUE(solver->x().isZero(0.0)) << bad.what;
    // solve_changed_vectors() after a good solve (its factors kept) refuses them too.
    ASSERT_EQ(solver->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
    EXPECT_EQ(solver->solve_changed_vectors(*p, s), qp::QpStatus::kInvalidSettings) << bad.what;
    EXPECT_EQ(solver->x().size(), 2) << bad.what;
    EXPECT_TRUE(solver->x().isZero(0.0)) << bad.what;
    EXPECT_EQ(solver->solve_changed_vectors(*p, qp::QpSettings{}), qp::QpStatus::kOptimal) << bad.what;
    EXPECT_EQ(solver->x()[0], 1.0) << bad.what;

    EXPECT_EQ(hierarchy->solve(*h, s), qp::QpStatus::kInvalidSettings) << bad.what;
    EXPECT_EQ(hierarchy->x().size(), 3) << bad.what;
    EXPECT_TRUE(hierarchy->x().isZero(0.0)) << bad.what;
    ASSERT_EQ(hierarchy->solve(*h, qp::QpSettings{}), qp::QpStatus::kOptimal) << bad.what;
    EXPECT_LE((hierarchy->x() - reference).cwiseAbs().maxCoeff(), 1e-12) << bad.what;
  }
}

}  // namespace
}  // namespace concerto::test
