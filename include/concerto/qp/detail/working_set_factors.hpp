// The working set's LDL' factors of M_W M_W' (M_W its unit normals): append a row, remove
// one by a rank-one update, solve for lambda*, refactorize; and u = -M_W' lambda from them.
#pragma once

#include <algorithm>
#include <array>

#include "concerto/qp/detail/dual_active_set_workspace.hpp"
#include "concerto/qp/detail/least_distance_form.hpp"
#include "concerto/qp/small_vector_kernels.hpp"

// Free functions over detail::DualActiveSetWorkspace (dual_active_set_workspace.hpp), passed
// as ws; the solver (dual_active_set_solver.hpp) calls them.
namespace concerto::qp::detail {

// w = u - v with u = -M_W' lambda (the point of the least-distance problem, shifted so
// that x = R^-1 w).
template <class Ws>
void compute_u(Ws& ws) noexcept {
  ws.w = -ws.v;
  for (int k = 0; k < ws.active_count; ++k) {
    const int c = ws.active[k];
    const int b = ws.span_begin[c];
    kernels::axpy(-ws.lambda[k], address(ws.normals, c, b), ws.w.data() + b, ws.span_end[c] - b);
  }
}

// Appends row i as the last working-set entry; false (and nothing changed) when it is
// linearly dependent on the entries (pivot below tolerance) or the working set already
// holds n rows. ws.new_row and ws.new_pivot keep its would-be L row l = D^-1 L^-1 g
// (g_k = m_k'm_i) and pivot either way.
template <class Ws>
bool append_active(Ws& ws, int i) noexcept {
  const int r = ws.active_count;
  double d = 1.0;  // |m_i|^2 of a unit row, minus its projection on the working set
  for (int k = 0; k < r; ++k) {
    // (L^-1 g)_k = g_k - sum_j<k L_kj D_j l_j, with ws.work = D l.
    const double y = dot_rows(ws, ws.active[k], i) - kernels::dot(address(ws.l, k, 0), ws.work.data(), k);
    ws.work[k] = y;
    ws.new_row[k] = y / ws.d[k];
    d -= y * ws.new_row[k];
  }
  ws.new_pivot = d;
  if (r == ws.dimension || d < ws.pivot_tolerance) return false;
  for (int k = 0; k < r; ++k) ws.l(r, k) = ws.new_row[k];
  ws.l(r, r) = 1.0;
  ws.d[r] = d;
  ws.active[r] = i;
  ws.active_count = r + 1;
  return true;
}

// Removes working-set entry k: rows below it take the rank-one update by D_k L_:k.
template <class Ws>
void remove_active(Ws& ws, int k) noexcept {
  const int r = ws.active_count;
  ws.side[ws.active[k]] = Side::kInactive;
  double alpha = ws.d[k];
  for (int i = k + 1; i < r; ++i) ws.work[i] = ws.l(i, k);
  for (int j = k + 1; j < r; ++j) {
    const double p = ws.work[j];
    const double d_new = ws.d[j] + alpha * p * p;
    const double inverse = d_new > 0.0 ? 1.0 / d_new : 0.0;  // 0: the dependent entry, still dependent
    const double beta = alpha * p * inverse;
    alpha = ws.d[j] * alpha * inverse;
    ws.d[j] = d_new;
    for (int i = j + 1; i < r; ++i) {
      ws.work[i] -= p * ws.l(i, j);
      ws.l(i, j) += beta * ws.work[i];
    }
  }
  // Close the gap: entry k's row and column leave.
  for (int i = k; i < r - 1; ++i) {
    ws.active[i] = ws.active[i + 1];
    ws.lambda[i] = ws.lambda[i + 1];
    ws.d[i] = ws.d[i + 1];
    for (int j = 0; j < k; ++j) ws.l(i, j) = ws.l(i + 1, j);
    for (int j = k; j < i; ++j) ws.l(i, j) = ws.l(i + 1, j + 1);
    ws.l(i, i) = 1.0;
  }
  ws.active_count = r - 1;
  ws.forward_count = std::min(ws.forward_count, k);
}

// z := L^-T z over the first r entries, as updates along the rows of L, four rows at a
// time: their 4 x 4 triangle resolved in registers, then one pass over the entries before
// them (a chain of single-row updates would store and reload z once per row).
template <class Ws>
void back_substitute(const Ws& ws, double* z, int r) noexcept {
  int k = r - 1;
  for (; k >= 4; k -= 4) {
    const double* l0 = address(ws.l, k, 0);
    const double* l1 = address(ws.l, k - 1, 0);
    const double* l2 = address(ws.l, k - 2, 0);
    const double* l3 = address(ws.l, k - 3, 0);
    const double z0 = z[k];
    const double z1 = z[k - 1] - z0 * l0[k - 1];
    const double z2 = z[k - 2] - (z0 * l0[k - 2] + z1 * l1[k - 2]);
    const double z3 = z[k - 3] - ((z0 * l0[k - 3] + z1 * l1[k - 3]) + z2 * l2[k - 3]);
    z[k - 1] = z1;
    z[k - 2] = z2;
    z[k - 3] = z3;
    kernels::subtract_four(z0, z1, z2, z3, l0, l1, l2, l3, z, k - 3);
  }
  for (; k > 0; --k) kernels::axpy(-z[k], address(ws.l, k, 0), z, k);
}

// lambda* = -(M_W M_W')^-1 b_W by the LDL' factors. The forward part y = L^-1 (-b_W) is
// kept across iterations: entries before the first changed working-set row stay valid, so
// after an append only its own entry is computed (O(|W|)).
template <class Ws>
void solve_lambda_star(Ws& ws) noexcept {
  const int r = ws.active_count;
  for (int k = ws.forward_count; k < r; ++k) {
    const int c = ws.active[k];
    const double b = (ws.side[c] == Side::kLower ? ws.lo[c] : ws.hi[c]) + row_value(ws, c, ws.v);  // the held bound, offset
    ws.forward[k] = -b - kernels::dot(address(ws.l, k, 0), ws.forward.data(), k);
  }
  ws.forward_count = r;
  for (int k = 0; k < r; ++k) ws.lambda_star[k] = ws.forward[k] / ws.d[k];
  back_substitute(ws, ws.lambda_star.data(), r);
}

// Rebuilds the LDL' factors of the working set from its rows in order; a row that has
// become dependent on the rows before it leaves (its multiplier with it).
template <class Ws>
void refactorize_working_set(Ws& ws) noexcept {
  const int r = ws.active_count;
  std::array<int, Ws::kMaxWorkingSet> rows{};
  std::array<double, Ws::kMaxWorkingSet> multipliers{};
  for (int k = 0; k < r; ++k) {
    rows[k] = ws.active[k];
    multipliers[k] = ws.lambda[k];
  }
  ws.active_count = 0;
  ws.forward_count = 0;
  for (int k = 0; k < r; ++k) {
    if (append_active(ws, rows[k])) {
      ws.lambda[ws.active_count - 1] = multipliers[k];
    } else {
      ws.side[rows[k]] = Side::kInactive;
    }
  }
  compute_u(ws);
}

}  // namespace concerto::qp::detail
