// The proximal-point path for a positive semidefinite H: eps relative to the scale of H, and
// the outer loop of min 0.5 x'Hx + f'x + eps/2 |x - x_k|^2 with its stopping rules.
#pragma once

#include <algorithm>
#include <cmath>

#include "concerto/qp/detail/dual_iteration.hpp"
#include "concerto/qp/detail/least_distance_form.hpp"
#include "concerto/qp/detail/working_set_factors.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/qp_status.hpp"

// Free functions over detail::DualActiveSetWorkspace (dual_active_set_workspace.hpp), passed
// as ws, and the solve's QpResult, passed as result; the solver calls them.
namespace concerto::qp::detail {

// The scale eps is relative to: max(1, max_j |H_jj|, max_i rho_i |a_i|^2). An absolute eps far
// below H's large entries makes the least-distance rows nearly dependent (a working set with
// condition 1/eps), and the rows the solution holds lose their digits. A soft row adds the
// curvature rho_i a_i a_i' through its slack: it counts too.
template <class Problem>
double proximal_scale(const Problem& p) noexcept {
  double scale = 1.0;
  for (int j = 0; j < p.variables(); ++j) scale = std::max(scale, std::abs(p.H(j, j)));
  for (int i = 0; i < p.rows(); ++i)
    if (p.soft_weight[i] > 0.0) scale = std::max(scale, p.soft_weight[i] * p.A.row(i).squaredNorm());
  return scale;
}

// H + eps I = R'R and R^-1 (least_distance_form.hpp), counted in the result.
template <class Ws, class Result, class Hessian>
bool factorize_counted(Ws& ws, Result& result, const Hessian& h, double eps) noexcept {
  ++result.factorizations;
  return factorize(ws, h, eps);
}

// Proximal point with ws.proximal_eps set and H + eps I factorized: each outer iteration
// solves the least-distance problem of f - eps x_k from the working set the last one ended
// with. Leaves x in result.x and returns the status.
// x_0 is 0 projected onto the bounds, where the first outer iteration from 0 would take
// the bounds anyway: a level of the controller whose bounds (velocity limits around the
// current motion) exclude 0 and whose rows hold there is then solved by one pass with an
// empty working set, instead of entering each bound and iterating again from x_1 (on a dumped
// level: 2 outer iterations and 7 passes before). Any x_0 gives an optimum; where the optima
// are many (zero curvature along the rows' null space), the one nearest x_0 in the proximal
// metric.
template <class Ws, class Result, class Problem>
QpStatus run_proximal(Ws& ws, Result& result, const Problem& p, const QpSettings& settings) noexcept {
  using VariableVector = typename Problem::VariableVector;
  ws.x_prox = VariableVector::Zero(ws.n).cwiseMax(p.lb).cwiseMin(p.ub);
  double previous_change = kInfinity;
  for (int outer = 0; outer < settings.max_proximal_iterations; ++outer) {
    ++result.proximal_iterations;
    const VariableVector f_eff = p.f - ws.proximal_eps * ws.x_prox;
    compute_row_bounds(ws, p, f_eff, settings);
    const QpStatus inner = iterate(ws, result, settings, settings.max_iterations - result.iterations);
    recover_primal(ws, result.x);
    if (inner != QpStatus::kOptimal) return inner;
    const double change = (result.x - ws.x_prox).cwiseAbs().maxCoeff();
    ws.x_prox = result.x;
    // x_k+1 solves the QP up to a stationarity residual of exactly eps (x_k+1 - x_k).
    // Along a flat direction rounding leaves a gradient of a few hundred eps of the
    // data, which the proximal term turns into a steady drift of gradient / eps per
    // iteration: stop once that residual is at the rounding level of the gradient
    // (|f| + scale |x|), as well as when x stops moving.
    const double gradient_scale = std::max({1.0, p.f.cwiseAbs().maxCoeff(), ws.proximal_scale * result.x.cwiseAbs().maxCoeff()});
    if (change <= settings.proximal_tolerance * std::max(1.0, result.x.cwiseAbs().maxCoeff()) ||
        ws.proximal_eps * change <= Ws::kStationarityFloor * gradient_scale)
      return QpStatus::kOptimal;
    // Where the objective's curvature along the path to the optimum is far below eps
    // (a soft row nearly orthogonal to the directions the bounds leave free), each
    // iteration moves x by about the same step and the method crawls: a step that did
    // not halve makes eps ten times smaller (down to kMinProximalWeight of the scale),
    // refactorized with the same working set.
    if (change > 0.5 * previous_change && ws.proximal_eps > 10.0 * Ws::kMinProximalWeight * ws.proximal_scale) {
      ws.proximal_eps *= 0.1;
      if (!factorize_counted(ws, result, p.H, ws.proximal_eps)) return QpStatus::kNumericalFailure;
      compute_normals(ws, p);
      refactorize_working_set(ws);
    }
    previous_change = change;
  }
  return QpStatus::kIterationLimit;
}

}  // namespace concerto::qp::detail
