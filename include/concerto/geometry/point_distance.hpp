// The distance between two points given by 3-vector expressions (e.g. two spheres'
// centres), as a scalar expression whose Jacobian is finite even where they coincide.
#pragma once

#include <type_traits>

#include <Eigen/Core>

#include "concerto/expr/constant.hpp"
#include "concerto/expr/expression.hpp"
#include "concerto/geometry/separation_direction.hpp"

namespace concerto::geometry {

// |b - a| (m, base coordinates); d distance = n' (db - da), n = (b - a) / |b - a|.
// Where the points coincide (|b - a| <= kCoincidentDistance) n is base z (0, 0, 1), the
// fallback of separation_direction, instead of expr::norm's zero row: a collision row
// between concentric spheres then still pushes them apart.
template <class A, class B>
struct PointDistance {
  static_assert(std::is_same_v<expr::KindOf<A>, expr::Vector3> && std::is_same_v<expr::KindOf<B>, expr::Vector3>,
                "concerto: point_distance takes two 3-vector expressions");
  static constexpr bool kIsExpression = true;
  using Operands = expr::Operands<A, B>;
  using Kind = expr::Scalar;
  using Cols = expr::Union<expr::ColsOf<A>, expr::ColsOf<B>>;
  A a;
  B b;

  template <class Context>
  [[nodiscard]] expr::Result<Kind, Cols> eval(const Context& ctx) const noexcept {
    const auto ra = a.eval(ctx);
    const auto rb = b.eval(ctx);
    const Eigen::Vector3d delta = rb.value - ra.value;
    expr::Result<Kind, Cols> r;
    r.value = delta.norm();
    const Eigen::RowVector3d n =
        separation_direction(delta, r.value, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).transpose();
    r.jacobian.setZero();
    expr::accumulate<Cols, expr::ColsOf<A>>(r.jacobian, Eigen::RowVector3d(-n), ra.jacobian);
    expr::accumulate<Cols, expr::ColsOf<B>>(r.jacobian, n, rb.jacobian);
    return r;
  }
};

// The distance between points a and b; 3-vector expressions or Eigen vectors.
template <class A, class B>
[[nodiscard]] auto point_distance(const A& a, const B& b) noexcept {
  return PointDistance<expr::ExpressionType<A>, expr::ExpressionType<B>>{expr::as_expression(a),
                                                                         expr::as_expression(b)};
}

}  // namespace concerto::geometry
