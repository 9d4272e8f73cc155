// Central finite differences of expressions over every variable of a space and over time,
// a mixed-tolerance comparison, and a driver that runs one operation on many seeded cases.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <random>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"

namespace concerto::test {

// The rotation vector of a rotation matrix, by Eigen's quaternion-based AngleAxis: kept
// independent of so3::log, which is under test. Exact for the small rotations of a
// finite difference.
template <class T>
[[nodiscard]] Eigen::Matrix<T, 3, 1> rotation_vector(const Eigen::Matrix<T, 3, 3>& r) {
  const Eigen::AngleAxis<T> aa(Eigen::Quaternion<T>(r).normalized());
  return aa.angle() * aa.axis();
}

// Derivative rows (see kinds.hpp) of the change from `minus` to `plus`: the difference
// of scalars and vectors, log(R+ R-') for rotations (angular displacement, base
// coordinates), [p+ - p-; log(R+ R-')] for frames.
template <class K>
[[nodiscard]] Eigen::Matrix<double, K::kRows, 1> derivative_delta(const typename K::Value& plus,
                                                                  const typename K::Value& minus) {
  Eigen::Matrix<double, K::kRows, 1> d;
  if constexpr (expr::is_scalar_kind<K>) {
    d(0) = plus - minus;
  } else if constexpr (expr::is_vector_kind<K>) {
    d = plus - minus;
  } else if constexpr (expr::is_rotation_kind<K>) {
    d = rotation_vector<double>(plus * minus.transpose());
  } else {
    d << plus.origin - minus.origin, rotation_vector<double>(plus.rotation * minus.rotation.transpose());
  }
  return d;
}

// |analytic - reference| <= atol + rtol * |analytic|, entry by entry.
struct Tolerance {
  double atol;
  double rtol;
};

// The largest |analytic - reference| / (atol + rtol |analytic|) over the entries (1 is the
// limit), and where it is.
struct WorstEntry {
  double ratio = 0.0;
  Eigen::Index row = 0, col = 0;
};
template <class DA, class DB>
[[nodiscard]] WorstEntry worst_entry(const Eigen::MatrixBase<DA>& analytic, const Eigen::MatrixBase<DB>& reference,
                                     Tolerance tol) {
  WorstEntry w;
  for (Eigen::Index j = 0; j < analytic.cols(); ++j) {
    for (Eigen::Index i = 0; i < analytic.rows(); ++i) {
      const double a = static_cast<double>(analytic(i, j));
      const double b = static_cast<double>(reference(i, j));
      const double error = std::abs(a - b);
      const double ratio = error == 0.0 ? 0.0 : error / (tol.atol + tol.rtol * std::abs(a));
      if (!(ratio <= w.ratio)) {  // also catches NaN
        w = {std::isnan(ratio) ? INFINITY : ratio, i, j};
      }
    }
  }
  return w;
}

template <class DA, class DB>
[[nodiscard]] ::testing::AssertionResult agree(const Eigen::MatrixBase<DA>& analytic,
                                               const Eigen::MatrixBase<DB>& reference, Tolerance tol) {
  const WorstEntry w = worst_entry(analytic, reference, tol);
  if (w.ratio <= 1.0) return ::testing::AssertionSuccess();
  const Eigen::Index wi = w.row, wj = w.col;
  const double worst_ratio = w.ratio;
  Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", "\n", "  [", "]");
  std::ostringstream os;
  os << "entry (" << wi << ", " << wj << "): analytic " << analytic(wi, wj) << " vs reference " << reference(wi, wj)
     << ", error " << worst_ratio << " x (atol " << tol.atol << " + rtol " << tol.rtol << " |analytic|)\nanalytic:\n"
     << analytic.format(fmt) << "\nreference:\n"
     << reference.format(fmt);
  return ::testing::AssertionFailure() << os.str();
}

template <class K>
[[nodiscard]] ::testing::AssertionResult values_agree(const typename K::Value& value, const typename K::Value& expected,
                                                      Tolerance tol) {
  if constexpr (expr::is_scalar_kind<K>) {
    return agree(Eigen::Matrix<double, 1, 1>(value), Eigen::Matrix<double, 1, 1>(expected), tol);
  } else if constexpr (expr::is_frame_kind<K>) {
    const auto r = agree(value.rotation, expected.rotation, tol);
    if (!r) return ::testing::AssertionFailure() << "frame rotation: " << r.message();
    const auto p = agree(value.origin, expected.origin, tol);
    if (!p) return ::testing::AssertionFailure() << "frame origin: " << p.message();
    return ::testing::AssertionSuccess();
  } else {
    return agree(value, expected, tol);
  }
}

// One point of a variable space and time: [the groups in the space's order; t].
template <class Space>
struct SpacePoint {
  static constexpr int kSize = Space::kSize + 1;
  static constexpr int kTimeIndex = Space::kSize;
  template <class T>
  using Of = Eigen::Matrix<T, kSize, 1>;
  using Point = Of<double>;

  template <class G>
  static constexpr int index_of(int entry) noexcept {
    return Space::template storage_offset<G>() + entry;
  }
  // Where block `id` of a column set starts in a point; -1 when the space lacks it.
  static constexpr int index_of_block(int id) noexcept {
    if (id == expr::kTimeBlockId) return kTimeIndex;
    int offset = 0;
    for (std::size_t i = 0; i < Space::kIds.size(); ++i) {
      if (Space::kIds[i] == id) return offset;
      offset += Space::kSizes[i];
    }
    return -1;
  }

  template <class Context>
  static void load(Context& ctx, const Point& x) {
    load_groups(ctx, x, -1, static_cast<Space*>(nullptr));
    ctx.set_time(x(kTimeIndex));
  }
  // Writes only the group that holds entry `index` (or the time), so a robot's
  // kinematics is recomputed only when one of its joints moved.
  template <class Context>
  static void load_entry(Context& ctx, const Point& x, int index) {
    if (index == kTimeIndex) {
      ctx.set_time(x(kTimeIndex));
    } else {
      load_groups(ctx, x, index, static_cast<Space*>(nullptr));
    }
  }

  // The analytic Jacobian of a result spread over every entry of a point (columns the
  // expression does not read are zero).
  template <class Kind, class Cols>
  static Eigen::Matrix<double, Kind::kRows, kSize> full_jacobian(const expr::Result<Kind, Cols>& r) {
    Eigen::Matrix<double, Kind::kRows, kSize> full = Eigen::Matrix<double, Kind::kRows, kSize>::Zero();
    expr::for_each_block<Cols>([&](auto id, auto size) {
      constexpr int kAt = index_of_block(decltype(id)::value);
      static_assert(kAt >= 0, "the expression reads a group outside the test's variable space");
      full.template middleCols<decltype(size)::value>(kAt) =
          r.jacobian.template middleCols<decltype(size)::value>(Cols::offset_of(decltype(id)::value));
    });
    return full;
  }

  // Central differences (f(x + h e_i) - f(x - h e_i)) / 2h, in derivative rows, for every
  // entry i of the point; leaves the context loaded with x.
  template <class E, class Context>
  static Eigen::Matrix<double, expr::KindOf<E>::kRows, kSize> jacobian(const E& e, Context& ctx, const Point& x,
                                                                       double h) {
    using K = expr::KindOf<E>;
    Eigen::Matrix<double, K::kRows, kSize> fd;
    Point moved = x;
    for (int i = 0; i < kSize; ++i) {
      moved(i) = x(i) + h;
      load_entry(ctx, moved, i);
      const auto plus = e.eval(ctx).value;
      moved(i) = x(i) - h;
      load_entry(ctx, moved, i);
      const auto minus = e.eval(ctx).value;
      moved(i) = x(i);
      load_entry(ctx, moved, i);
      fd.col(i) = derivative_delta<K>(plus, minus) / (2.0 * h);
    }
    return fd;
  }

 private:
  template <class Context, class... Gs>
  static void load_groups(Context& ctx, const Point& x, int only, expr::VariableSpace<Gs...>*) {
    (load_group<Gs>(ctx, x, only), ...);
  }
  template <class G, class Context>
  static void load_group(Context& ctx, const Point& x, int only) {
    constexpr int kAt = Space::template storage_offset<G>();
    if (only >= 0 && (only < kAt || only >= kAt + G::size)) return;
    const Eigen::Matrix<double, G::size, 1> values = x.template segment<G::size>(kAt);
    ctx.template set_values<G>(values);
  }
};

// Step and tolerances of the finite-difference checks. With h = 1e-6 the central
// difference has truncation error ~h^2/6 |f'''| ~ 1e-13 and rounding error
// ~eps |f| / h ~ 1e-10 for the O(1) values here, so atol = 1e-7 and rtol = 1e-6 leave
// three orders of magnitude of margin while an error in any derivative formula (a
// missing term, a wrong sign, body instead of base coordinates) is O(|J|).
struct CheckSettings {
  double step = 1e-6;
  Tolerance jacobian{1e-7, 1e-6};
  Tolerance value{1e-12, 1e-12};  // against an independent computation of the same value
};

// A random case of one operation: the expression, the point, the value it must have.
template <class E, class Point>
struct Case {
  E expression;
  Point point;
  typename expr::KindOf<E>::Value expected;
};

// Draws cases with draw(rng) -> std::optional<Case> (nullopt: rejected, e.g. too close to
// a kink) until `count` are accepted; each is checked for its value and for its
// Jacobian, time column included, against central differences over every variable of
// the space. Stops at the first failing case and names it.
template <class Space, class Context, class Draw>
[[nodiscard]] ::testing::AssertionResult check_cases(Context& ctx, std::uint64_t seed, int count, Draw&& draw,
                                                     const CheckSettings& s = {}) {
  using Points = SpacePoint<Space>;
  std::mt19937_64 rng(seed);
  int accepted = 0;
  long attempts = 0;
  double worst = 0.0;
  while (accepted < count) {
    if (++attempts > 100L * count)
      return ::testing::AssertionFailure() << "only " << accepted << " of " << count << " cases accepted in "
                                           << attempts << " draws";
    const auto c = draw(rng);
    if (!c) continue;
    Points::load(ctx, c->point);
    const auto r = c->expression.eval(ctx);
    using K = typename std::remove_cvref_t<decltype(r)>::KindType;
    const auto value_ok = values_agree<K>(r.value, c->expected, s.value);
    if (!value_ok)
      return ::testing::AssertionFailure() << "seed " << seed << ", case " << accepted << ": value\n"
                                           << value_ok.message();
    const auto fd = Points::jacobian(c->expression, ctx, c->point, s.step);
    const auto analytic = Points::full_jacobian(r);
    worst = std::max(worst, worst_entry(analytic, fd, s.jacobian).ratio);
    const auto jac_ok = agree(analytic, fd, s.jacobian);
    if (!jac_ok)
      return ::testing::AssertionFailure() << "seed " << seed << ", case " << accepted
                                           << ": Jacobian (columns: the space's variables, then time)\n"
                                           << jac_ok.message();
    ++accepted;
  }
  // The margin left: the worst error as a fraction of the tolerance, for the log.
  ::testing::Test::RecordProperty("worst_jacobian_error_over_tolerance", std::to_string(worst));
  if (std::getenv("CONCERTO_FD_REPORT") != nullptr) std::printf("  worst Jacobian error / tolerance: %.3g\n", worst);
  return ::testing::AssertionSuccess();
}

}  // namespace concerto::test
