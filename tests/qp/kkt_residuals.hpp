// Scaled KKT residuals of a QP solution, the yardstick the QP tests assert on: stationarity,
// primal feasibility, multiplier signs and complementarity, each relative to the data's size.
#pragma once

#include <algorithm>
#include <cmath>
#include <ostream>

#include <Eigen/Core>

#include "concerto/qp/qp_problem.hpp"

namespace concerto::test {

// For minimize 0.5 x'Hx + f'x s.t. lb <= x <= ub, lA <= Ax <= uA, with the solver's
// convention H x + f + A'y + z = 0 (y_i > 0 only at an upper side, < 0 only at a lower side,
// either sign at an equality; z likewise), and |.| the max norm, |H| the max absolute row sum:
//
//   stationarity     = |Hx + f + A'y + z| / max(1, |H||x|, |f|, |A'y|, |z|)
//                      (relative to the largest term of the sum, so cond(H) and the
//                      magnitude of f do not hide or inflate an error)
//   primal           = max over constraints c of violation_c / scale_c, where
//                      violation_c = max(0, lo_c - v_c, v_c - hi_c), v_c = x_j or a_i'x,
//                      scale_c = max(1, |v_c|, |a_i|_1 |x|, finite |lo_c|, |hi_c|) for a row,
//                      max(1, |x_j|, finite |lb_j|, |ub_j|) for a bound
//                      (a row of norm 1000 may miss its bound by 1000 times more in a'x)
//   dual_sign        = max over c of the multiplier on a side that is infinite (a positive
//                      multiplier with hi_c = inf, a negative one with lo_c = -inf), divided
//                      by max(1, |y|, |z|)
//   complementarity  = max over c of |mult_c| |v_c - side_c| / (max(1, |y|, |z|) scale_c),
//                      side_c = hi_c for a positive multiplier, lo_c for a negative one
//                      (a multiplier is only allowed where its constraint is held)
struct KktResiduals {
  double stationarity = 0.0;
  double primal = 0.0;
  double dual_sign = 0.0;
  double complementarity = 0.0;

  [[nodiscard]] double worst() const {
    return std::max(std::max(stationarity, primal), std::max(dual_sign, complementarity));
  }
};

inline std::ostream& operator<<(std::ostream& os, const KktResiduals& r) {
  return os << "stationarity " << r.stationarity << ", primal " << r.primal << ", dual sign " << r.dual_sign
            << ", complementarity " << r.complementarity;
}

template <int kN, int kM, typename X, typename Y, typename Z>
KktResiduals kkt_residuals(const qp::QpProblem<kN, kM>& p, const Eigen::MatrixBase<X>& x, const Eigen::MatrixBase<Y>& y,
                           const Eigen::MatrixBase<Z>& z) {
  const int n = p.variables();
  const int m = p.rows();
  KktResiduals r;
  if (x.size() != n || y.size() != m || z.size() != n || !x.allFinite() || !y.allFinite() || !z.allFinite()) {
    r.stationarity = r.primal = r.dual_sign = r.complementarity = qp::kInfinity;
    return r;
  }
  const Eigen::VectorXd hx = p.H * x;
  Eigen::VectorXd aty = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd ax = Eigen::VectorXd::Zero(m);
  if (m > 0) {
    aty = p.A.transpose() * y;
    ax = p.A * x;
  }
  const double x_norm = x.cwiseAbs().maxCoeff();
  const double h_norm = p.H.cwiseAbs().rowwise().sum().maxCoeff();
  const double stationarity_scale = std::max({1.0, h_norm * x_norm, p.f.cwiseAbs().maxCoeff(),
                                              m > 0 ? aty.cwiseAbs().maxCoeff() : 0.0, z.cwiseAbs().maxCoeff()});
  r.stationarity = (hx + p.f + aty + z).cwiseAbs().maxCoeff() / stationarity_scale;

  const double multiplier_scale =
      std::max({1.0, z.cwiseAbs().maxCoeff(), m > 0 ? y.cwiseAbs().maxCoeff() : 0.0});
  auto finite_abs = [](double b) { return std::isfinite(b) ? std::abs(b) : 0.0; };
  auto constraint = [&](double v, double lo, double hi, double mult, double scale) {
    scale = std::max({scale, 1.0, std::abs(v), finite_abs(lo), finite_abs(hi)});
    const double violation = std::max({0.0, lo - v, v - hi});
    r.primal = std::max(r.primal, violation / scale);
    if (mult > 0.0) {
      if (hi == qp::kInfinity) r.dual_sign = std::max(r.dual_sign, mult / multiplier_scale);
      else r.complementarity = std::max(r.complementarity, mult * std::abs(v - hi) / (multiplier_scale * scale));
    } else if (mult < 0.0) {
      if (lo == -qp::kInfinity) r.dual_sign = std::max(r.dual_sign, -mult / multiplier_scale);
      else r.complementarity = std::max(r.complementarity, -mult * std::abs(v - lo) / (multiplier_scale * scale));
    }
  };
  for (int j = 0; j < n; ++j) constraint(x[j], p.lb[j], p.ub[j], z[j], 1.0);
  for (int i = 0; i < m; ++i) constraint(ax[i], p.lA[i], p.uA[i], y[i], p.A.row(i).cwiseAbs().sum() * x_norm);
  return r;
}

}  // namespace concerto::test
