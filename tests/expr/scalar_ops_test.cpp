// Scalar arithmetic and scalar functions: value against <cmath>, Jacobian and time
// derivative against central differences, on 1000 seeded random cases each.
#include <cmath>
#include <numbers>
#include <optional>

#include <gtest/gtest.h>

#include "finite_difference.hpp"
#include "random_operands.hpp"

namespace concerto::test {
namespace {

constexpr int kCases = 1000;
constexpr double kPi = std::numbers::pi;

// Cases of op(a) for a random left operand a, with the expected value ref(a(x)); accept(a(x))
// rejects points too close to a singularity or kink.
template <class Op, class Ref, class Accept>
auto unary(Op op, Ref ref, Accept accept) {
  return [=](Rng& rng) {
    const LeftScalar a = LeftScalar::random(rng);
    const Point x = random_point(rng);
    using E = decltype(op(a.expression()));
    const double va = a.value<double>(x);
    if (!accept(va)) return std::optional<Case<E, Point>>{};
    return std::optional<Case<E, Point>>{Case<E, Point>{op(a.expression()), x, ref(va)}};
  };
}
template <class Op, class Ref, class Accept>
auto binary(Op op, Ref ref, Accept accept) {
  return [=](Rng& rng) {
    const LeftScalar a = LeftScalar::random(rng);
    const RightScalar b = RightScalar::random(rng);
    const Point x = random_point(rng);
    using E = decltype(op(a.expression(), b.expression()));
    const double va = a.value<double>(x);
    const double vb = b.value<double>(x);
    if (!accept(va, vb)) return std::optional<Case<E, Point>>{};
    return std::optional<Case<E, Point>>{Case<E, Point>{op(a.expression(), b.expression()), x, ref(va, vb)}};
  };
}

class ScalarOps : public ::testing::Test {
 protected:
  TestContext ctx_ = make_context();
};

TEST_F(ScalarOps, Sum) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 1, kCases, binary([](auto a, auto b) { return a + b; },
                                                            [](double a, double b) { return a + b; }, kAnywhere)));
}
TEST_F(ScalarOps, Difference) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 2, kCases, binary([](auto a, auto b) { return a - b; },
                                                            [](double a, double b) { return a - b; }, kAnywhere)));
}
TEST_F(ScalarOps, Negation) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 3, kCases,
                                     unary([](auto a) { return -a; }, [](double a) { return -a; }, kAnywhere)));
}
TEST_F(ScalarOps, Product) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 4, kCases, binary([](auto a, auto b) { return a * b; },
                                                            [](double a, double b) { return a * b; }, kAnywhere)));
}
TEST_F(ScalarOps, Quotient) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 5, kCases,
                                     binary([](auto a, auto b) { return a / b; }, [](double a, double b) { return a / b; },
                                            [](double, double b) { return std::abs(b) > 0.2; })));
}
// A constant numerator and constant terms on either side: the Jacobian then comes from
// one operand only.
TEST_F(ScalarOps, ConstantOperands) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 6, kCases,
                                     unary([](auto a) { return 0.75 / a - (2.0 - a) * 3.0; },
                                           [](double a) { return 0.75 / a - (2.0 - a) * 3.0; },
                                           [](double a) { return std::abs(a) > 0.2; })));
}

TEST_F(ScalarOps, Sin) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 7, kCases, unary([](auto a) { return expr::sin(a); }, [](double a) { return std::sin(a); }, kAnywhere)));
}
TEST_F(ScalarOps, Cos) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 8, kCases, unary([](auto a) { return expr::cos(a); }, [](double a) { return std::cos(a); }, kAnywhere)));
}
TEST_F(ScalarOps, TanAwayFromItsPoles) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 9, kCases,
                                     unary([](auto a) { return expr::tan(a); }, [](double a) { return std::tan(a); },
                                           [](double a) { return std::abs(a) < kPi / 2 - 0.2; })));
}
TEST_F(ScalarOps, Tanh) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 10, kCases, unary([](auto a) { return expr::tanh(a); }, [](double a) { return std::tanh(a); }, kAnywhere)));
}
TEST_F(ScalarOps, Exp) {
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 11, kCases, unary([](auto a) { return expr::exp(a); }, [](double a) { return std::exp(a); }, kAnywhere)));
}
TEST_F(ScalarOps, LogAwayFromZero) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 12, kCases,
                                     unary([](auto a) { return expr::log(a); }, [](double a) { return std::log(a); },
                                           [](double a) { return a > 0.05; })));
}
TEST_F(ScalarOps, SqrtAwayFromZero) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 13, kCases,
                                     unary([](auto a) { return expr::sqrt(a); }, [](double a) { return std::sqrt(a); },
                                           [](double a) { return a > 0.05; })));
}
TEST_F(ScalarOps, AbsAwayFromItsKinkOnBothSides) {
  int negative = 0;
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 14, kCases,
                                     unary([](auto a) { return expr::abs(a); }, [](double a) { return std::abs(a); },
                                           [&](double a) {
                                             negative += a < 0.0;
                                             return std::abs(a) > 1e-3;
                                           })));
  EXPECT_GT(negative, kCases / 4);
  EXPECT_LT(negative, 3 * kCases / 4);  // both signs drawn
}
// atan2 away from the origin (radius > 0.1) and from its branch cut on the negative x
// axis, where the value jumps by 2 pi; every quadrant is drawn.
TEST_F(ScalarOps, Atan2AwayFromTheOriginAndTheBranchCut) {
  int quadrants[4] = {0, 0, 0, 0};
  EXPECT_TRUE(check_cases<TestSpace>(
      ctx_, 15, kCases,
      binary([](auto y, auto x) { return expr::atan2(y, x); }, [](double y, double x) { return std::atan2(y, x); },
             [&](double y, double x) {
               ++quadrants[(y < 0.0 ? 2 : 0) + (x < 0.0 ? 1 : 0)];
               return std::hypot(x, y) > 0.1 && std::abs(std::atan2(y, x)) < kPi - 1e-3;
             })));
  for (int q : quadrants) EXPECT_GT(q, kCases / 10);
}

// min and max away from a tie (|a - b| > 1e-3, where the derivative switches); both
// operands get selected often.
TEST_F(ScalarOps, MinAwayFromATie) {
  int first = 0;
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 16, kCases,
                                     binary([](auto a, auto b) { return expr::min(a, b); },
                                            [](double a, double b) { return std::min(a, b); },
                                            [&](double a, double b) {
                                              first += a < b;
                                              return std::abs(a - b) > 1e-3;
                                            })));
  EXPECT_GT(first, kCases / 4);
  EXPECT_LT(first, kCases);
}
TEST_F(ScalarOps, MaxAwayFromATie) {
  int first = 0;
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 17, kCases,
                                     binary([](auto a, auto b) { return expr::max(a, b); },
                                            [](double a, double b) { return std::max(a, b); },
                                            [&](double a, double b) {
                                              first += a > b;
                                              return std::abs(a - b) > 1e-3;
                                            })));
  EXPECT_GT(first, kCases / 4);
  EXPECT_LT(first, kCases);
}
// clamp(a, b - 0.4, b + 0.4): below, inside and above the band all occur, away from its edges.
TEST_F(ScalarOps, ClampInAllThreeRegions) {
  int regions[3] = {0, 0, 0};
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 18, kCases,
                                     binary([](auto a, auto b) { return expr::clamp(a, b - 0.4, b + 0.4); },
                                            [](double a, double b) { return std::clamp(a, b - 0.4, b + 0.4); },
                                            [&](double a, double b) {
                                              ++regions[a < b - 0.4 ? 0 : (a > b + 0.4 ? 2 : 1)];
                                              return std::abs(a - (b - 0.4)) > 1e-3 && std::abs(a - (b + 0.4)) > 1e-3;
                                            })));
  for (int r : regions) EXPECT_GT(r, kCases / 10);
}
// A constant bound: clamp(a, -0.5, 0.5) has the columns of a alone.
TEST_F(ScalarOps, ClampToConstantBounds) {
  EXPECT_TRUE(check_cases<TestSpace>(ctx_, 19, kCases,
                                     unary([](auto a) { return expr::clamp(a, -0.5, 0.5); },
                                           [](double a) { return std::clamp(a, -0.5, 0.5); },
                                           [](double a) { return std::abs(std::abs(a) - 0.5) > 1e-3; })));
}

// The checker itself: sin with a derivative 1e-4 too large must be rejected, so a wrong
// formula cannot pass the suites above.
namespace op {
struct SinWithAWrongDerivative {
  static double value(double a) noexcept { return std::sin(a); }
  static double derivative(double a, double) noexcept { return 1.0001 * std::cos(a); }
};
}  // namespace op
TEST_F(ScalarOps, TheCheckerRejectsAWrongDerivative) {
  const auto draw = unary([](auto a) { return expr::ScalarFunction<op::SinWithAWrongDerivative, decltype(a)>{a}; },
                          [](double a) { return std::sin(a); }, [](double a) { return std::abs(std::cos(a)) > 0.5; });
  EXPECT_FALSE(check_cases<TestSpace>(ctx_, 20, 10, draw));
}
TEST_F(ScalarOps, TheCheckerRejectsAWrongValue) {
  const auto draw = unary([](auto a) { return expr::sin(a); }, [](double a) { return std::sin(a) + 1e-9; }, kAnywhere);
  EXPECT_FALSE(check_cases<TestSpace>(ctx_, 21, 10, draw));
}

}  // namespace
}  // namespace concerto::test
