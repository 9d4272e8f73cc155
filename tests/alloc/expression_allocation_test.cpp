// Allocation-freedom of the expression and kinematics cycle: zero allocations over many
// cycles of both robots, and Eigen's runtime malloc guard (the counter's own positive
// controls are in allocation_counter_test.cpp).

// Before every include: Eigen checks its own heap use only with EIGEN_RUNTIME_NO_MALLOC,
// and reports through eigen_assert, which NDEBUG (Release, RelWithDebInfo) would compile
// out. Asserts do not allocate, so the counted loop below measures what Release runs. This
// TU is the binary's only user of Eigen, so the changed definitions cannot clash with
// another TU's copies of the same inline functions.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

// ---------------------------------------------------------------------------------------
// The cycle: both robots' kinematics and a mixed expression over every kind of node.

using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using Features = expr::FeatureGroup<2, 2>;
using Space = expr::VariableSpace<Iiwa, Lwr, Features>;
using Context = expr::EvalContext<Space>;

constexpr int kCycles = 10'000;

// Frames, points, rotations, scalar functions of features and time, input and parameter
// slots, composition and inverse: one tree, so one eval walks every node kind once.
auto mixed_expression() {
  using namespace concerto::expr;
  const auto iiwa_flange = flange<Iiwa>();
  const auto lwr_flange = flange<Lwr>();
  const auto chi0 = feature<Features>(0);
  const auto chi1 = feature<Features>(1);
  // 6: position and orientation error between the flanges, base coordinates.
  const auto pose_error = pose_difference(iiwa_flange, lwr_flange);
  // 3: a tool point fixed to iiwa link 4, in base coordinates.
  const auto tool_point = link_frame<Iiwa>(4) * Eigen::Vector3d(0.05, -0.02, 0.1);
  // 1: a scalar of features, a robot coordinate and time.
  const auto shaped = sin(chi0) * atan2(z_of(origin(lwr_flange)), 1.0 + time()) + tanh(chi1 - 0.5 * time());
  // 3: rotation error of the iiwa flange, turned by a feature, against LWR link 5.
  const auto rotation_error =
      orientation_difference(rotation(iiwa_flange) * rot_z(chi0), rotation(link_frame<Lwr>(5)));
  // 1: distance to a runtime parameter point along the LWR tool axis, scaled by an input.
  const auto slot_term =
      dot(origin(iiwa_flange) - parameter<Vector3, 0>(), unit_z(lwr_flange)) * input<Scalar, 0>();
  // 1: the LWR flange seen from the iiwa flange.
  const auto relative = norm(origin(inverse(iiwa_flange) * lwr_flange)) / (2.0 + cos(chi1));
  return stack(stack(pose_error, tool_point), stack(stack(shaped, rotation_error), stack(slot_term, relative)));
}

// A deliberately broken node: allocates on the heap in every eval, the way a careless
// std::vector scratch buffer would. It shows the harness below would catch one.
struct HeapTouchingScalar {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = expr::Scalar;
  using Cols = expr::NoColumns;

  template <class Ctx>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Ctx&) const {
    std::vector<double> scratch(4, 0.25);
    escape(scratch.data());
    return {scratch[0], {}};
  }
};

// The same mistake made with an Eigen dynamic-size vector, which Eigen's guard sees.
struct EigenHeapScalar {
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<>;
  using Kind = expr::Scalar;
  using Cols = expr::NoColumns;
  int size = 4;

  template <class Ctx>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Ctx&) const {
    const Eigen::VectorXd scratch = Eigen::VectorXd::Constant(size, 0.25);
    return {scratch.sum(), {}};
  }
};

// Forbids Eigen's heap for its lifetime (EIGEN_RUNTIME_NO_MALLOC): any dynamic Eigen
// allocation then fails eigen_assert and aborts.
class EigenHeapForbidden {
 public:
  EigenHeapForbidden() noexcept { Eigen::internal::set_is_malloc_allowed(false); }
  ~EigenHeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
  EigenHeapForbidden(const EigenHeapForbidden&) = delete;
  EigenHeapForbidden& operator=(const EigenHeapForbidden&) = delete;
};

// kCycles control cycles as the controller will run them: new joint positions of both
// robots (their kinematics recomputed), features, time and an input; one eval; the
// Jacobian written into QP rows. Everything that reaches the result goes into the
// checksum, so the optimizer cannot drop any of the work.
template <class E>
double run_cycles(Context& ctx, const expr::ColumnLayout<Space>& layout, const E& expression, int cycles) {
  constexpr int kRows = expr::KindOf<E>::kRows;
  Eigen::Matrix<double, 7, 1> q;
  Eigen::Matrix<double, 7, 1> q2;
  std::array<double, 2> chi{};
  Eigen::Matrix<double, kRows, Space::kSize> qp_rows;
  double checksum = 0.0;
  for (int k = 0; k < cycles; ++k) {
    const double t = 1e-3 * k;  // s, a 1 kHz cycle
    for (int i = 0; i < 7; ++i) {
      // Within the joint limits; the LWR stays near the iiwa so the relative rotations
      // stay well below a half turn, where log and its Jacobian are singular.
      q[i] = 0.6 * std::sin(0.9 * i + 2.0 * t * (1.0 + 0.1 * i));
      q2[i] = q[i] + 0.2 * std::cos(0.7 * i + 1.5 * t);
    }
    chi = {0.3 + 0.2 * std::sin(t), 0.5 * std::cos(3.0 * t)};
    ctx.set_values<Iiwa>(q);
    ctx.set_values<Lwr>(q2);
    ctx.set_values<Features>(chi);
    ctx.set_time(t);
    ctx.inputs()[0] = 1.0 + 0.25 * std::sin(5.0 * t);
    const auto r = expression.eval(ctx);
    qp_rows.setZero();
    layout.add_jacobian(r, qp_rows);
    checksum += r.value.sum() + 1e-3 * r.jacobian.sum() + qp_rows.sum() + r.template jacobian_of<Iiwa>().sum() +
                r.time_derivative().sum();
  }
  return checksum;
}

class ExpressionAllocationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Configuration, outside any counting scope: the design lets it allocate (it does not).
    ASSERT_EQ(ctx_.set_chain<Iiwa>(robots::kKukaIiwa14), ChainStatus::kOk);
    ASSERT_EQ(ctx_.set_chain<Lwr>(robots::kKukaLwr4), ChainStatus::kOk);
    ctx_.parameters()[0] = 0.4;  // m, a point in base coordinates
    ctx_.parameters()[1] = -0.1;
    ctx_.parameters()[2] = 0.6;
    layout_.place<Iiwa>(0);
    layout_.place<Lwr>(7);
    layout_.place<Features>(14);
  }

  Context ctx_;
  expr::ColumnLayout<Space> layout_;
};

constexpr const char* kHowToFindIt =
    "; to see where, run this test under gdb with CONCERTO_ALLOCATION_ABORT=1 and read the backtrace";

TEST_F(ExpressionAllocationTest, TenThousandCyclesOfBothRobotsAllocateNothing) {
  const auto expression = mixed_expression();
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    checksum = run_cycles(ctx_, layout_, expression, kCycles);
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, 0u) << "heap allocations in " << kCycles << " cycles" << kHowToFindIt;
  EXPECT_EQ(deallocations, 0u) << "heap frees in " << kCycles << " cycles" << kHowToFindIt;
  EXPECT_TRUE(std::isfinite(checksum)) << checksum;
  EXPECT_NE(checksum, 0.0);
}

TEST_F(ExpressionAllocationTest, TenThousandCyclesRunUnderEigensMallocGuard) {
  const auto expression = mixed_expression();
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  {
    CountingScope scope;
    EigenHeapForbidden guard;  // a dynamic Eigen allocation in here aborts the binary
    checksum = run_cycles(ctx_, layout_, expression, kCycles);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u) << kHowToFindIt;
  EXPECT_TRUE(std::isfinite(checksum)) << checksum;
  EXPECT_NE(checksum, 0.0);
}

// The harness can fail: the same cycles with one allocating node added count one
// allocation and one free per cycle, exactly.
TEST_F(ExpressionAllocationTest, HarnessCountsAnAllocatingNodeOncePerCycle) {
  const auto expression = expr::stack(mixed_expression(), HeapTouchingScalar{});
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  {
    CountingScope scope;
    const double checksum = run_cycles(ctx_, layout_, expression, kCycles);
    escape(&checksum);
    allocations = scope.allocations();
    deallocations = scope.deallocations();
  }
  EXPECT_EQ(allocations, static_cast<std::uint64_t>(kCycles));
  EXPECT_EQ(deallocations, static_cast<std::uint64_t>(kCycles));
}

// Without the guard, the Eigen-allocating node runs and the counter sees it: the twin of
// the death test below, so that one dies because of the guard and not of the node itself.
TEST_F(ExpressionAllocationTest, EigenHeapNodeRunsAndCountsWithoutTheGuard) {
  const auto expression = expr::stack(mixed_expression(), EigenHeapScalar{});
  std::uint64_t allocations = 0;
  double checksum = 0.0;
  {
    CountingScope scope;
    checksum = run_cycles(ctx_, layout_, expression, 10);
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 10u);
  EXPECT_TRUE(std::isfinite(checksum));
}

using ExpressionAllocationDeathTest = ExpressionAllocationTest;

TEST_F(ExpressionAllocationDeathTest, EigensMallocGuardFiresOnADynamicMatrixInTheCycle) {
  const auto expression = expr::stack(mixed_expression(), EigenHeapScalar{});
  EXPECT_DEATH(
      {
        EigenHeapForbidden guard;
        const double checksum = run_cycles(ctx_, layout_, expression, 10);
        escape(&checksum);
      },
      "heap allocation is forbidden");
}

TEST(EigenMallocGuardDeathTest, FiresOnAPlainDynamicMatrix) {
  volatile int n = 8;  // run-time size: a MatrixXd of it must take Eigen's heap path
  EXPECT_DEATH(
      {
        EigenHeapForbidden guard;
        Eigen::MatrixXd m = Eigen::MatrixXd::Identity(n, n);
        escape(m.data());
      },
      "heap allocation is forbidden");
}

}  // namespace
}  // namespace concerto::test
