// The least-distance form of a QP: H (+ eps I) = R'R and R^-1, the unit normals of the bounds
// and rows with their nonzero spans, the rows' scaled bounds, and x = R^-1 w back from it.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "concerto/qp/qp_problem.hpp"
#include "concerto/qp/qp_settings.hpp"
#include "concerto/qp/small_vector_kernels.hpp"

// Free functions over detail::DualActiveSetWorkspace (dual_active_set_workspace.hpp), passed
// as ws; the solver (dual_active_set_solver.hpp) calls them.
namespace concerto::qp::detail {

// The address of entry (i, j) of a row-major matrix, also one past a row's end (an empty
// run), where Eigen's checked operator() would assert.
template <typename Matrix>
auto address(Matrix& m, int i, int j) noexcept {
  return m.data() + static_cast<std::ptrdiff_t>(i) * m.outerStride() + j;
}

// True when H has no entry off its diagonal (a controller's slack form, a level whose
// tasks touch disjoint variables). H is a plain column-major matrix, packed (stride n): the
// entries between two diagonal ones are one contiguous run of n, n - 1 runs the compiler
// vectorizes.
template <class Hessian>
bool is_diagonal(const Hessian& h, int n) noexcept {
  static_assert(!Hessian::IsRowMajor && std::is_base_of_v<Eigen::PlainObjectBase<Hessian>, Hessian>,
                "a packed column-major H (QpProblem::HessianMatrix)");
  constexpr std::uint64_t kMagnitude = ~(std::uint64_t{1} << 63);  // -0 counts as zero
  for (int j = 0; j + 1 < n; ++j) {
    const double* run = h.data() + static_cast<std::ptrdiff_t>(j) * n + j + 1;  // below (j, j) to above (j + 1, j + 1)
    std::uint64_t bits = 0;  // the OR of the magnitudes: a loop without branches
    for (int i = 0; i < n; ++i) bits |= std::bit_cast<std::uint64_t>(run[i]) & kMagnitude;
    if (bits != 0) return false;
  }
  return true;
}

// Cholesky H + eps I = R'R, then R^-1 (both upper triangular, row-major). Both run in the
// right-looking form: every inner loop is an independent axpy along a contiguous row, none
// a dot product chained on the one before it. False on a pivot that is not positive
// relative to the largest diagonal entry.
template <class Ws, class Hessian>
bool factorize(Ws& ws, const Hessian& h, double eps) noexcept {
  const int n = ws.n;
  ws.r.resize(n, n);  // the upper triangle is written below; the lower one is never read
  ws.r_inverse.resize(n, n);
  double scale = 1.0;
  for (int j = 0; j < n; ++j) scale = std::max(scale, std::abs(h(j, j)));
  const double pivot_floor = 1e-14 * scale;
  ws.diagonal = is_diagonal(h, n);
  if (ws.diagonal) {  // R and R^-1 diagonal: n square roots, the same values as below
    for (int j = 0; j < n; ++j) {
      const double d = h(j, j) + eps;
      if (!(d > pivot_floor)) return false;
      ws.r(j, j) = std::sqrt(d);
      ws.r_row_end[j] = j + 1;
      ws.r_inverse(j, j) = 1.0 / ws.r(j, j);
      ws.r_inverse_row_end[j] = j + 1;
    }
    return true;
  }
  for (int i = 0; i < n; ++i) {
    ws.r(i, i) = h(i, i) + eps;
    for (int k = i + 1; k < n; ++k) ws.r(i, k) = 0.5 * (h(i, k) + h(k, i));  // symmetric part
  }
  for (int j = 0; j < n; ++j) {
    const double d = ws.r(j, j);
    if (!(d > pivot_floor)) return false;
    // Row j of R is final once its pivot is taken: keep where its nonzeros end (a diagonal
    // or block-diagonal H leaves R and R^-1 as sparse).
    int end = n;
    while (end > j + 1 && ws.r(j, end - 1) == 0.0) --end;
    ws.r_row_end[j] = end;
    const double rjj = std::sqrt(d);
    ws.r(j, j) = rjj;
    const double inverse = 1.0 / rjj;
    for (int k = j + 1; k < end; ++k) ws.r(j, k) *= inverse;
    // Trailing rows: W(i, i:) -= R(j, i) R(j, i:).
    for (int i = j + 1; i < end; ++i)
      if (ws.r(j, i) != 0.0) kernels::axpy(-ws.r(j, i), address(ws.r, j, i), address(ws.r, i, i), end - i);
  }
  // Row i of R^-1 = (e_i - sum_k>i R(i, k) row k of R^-1) / R(i, i), from the last row up.
  // Its nonzeros lie in [i, e_i) with e_i the largest end of row i of R and of the rows k
  // of R^-1 it sums: every run below stops there (an axpy of an exact zero changes nothing,
  // so the factors are the dense computation's bit for bit), which makes R^-1 of a diagonal
  // H cost n entries and of a block-diagonal H its blocks. Only those runs are written, and
  // nothing reads R^-1 outside them.
  for (int i = n - 1; i >= 0; --i) {
    int end = i + 1;
    for (int k = i + 1; k < ws.r_row_end[i]; ++k)
      if (ws.r(i, k) != 0.0) end = std::max(end, ws.r_inverse_row_end[k]);
    ws.r_inverse_row_end[i] = end;
    ws.r_inverse(i, i) = 1.0;
    for (int k = i + 1; k < end; ++k) ws.r_inverse(i, k) = 0.0;
    for (int k = i + 1; k < ws.r_row_end[i]; ++k)
      if (ws.r(i, k) != 0.0)
        kernels::axpy(-ws.r(i, k), address(ws.r_inverse, k, k), address(ws.r_inverse, i, k), ws.r_inverse_row_end[k] - k);
    const double inverse = 1.0 / ws.r(i, i);
    for (int k = i; k < end; ++k) ws.r_inverse(i, k) *= inverse;
  }
  return true;
}

// Each normal scaled to unit length, its span trimmed of entries that cancelled to zero, and
// the least-distance space's dimension counted.
template <class Ws, class Problem>
void normalize_rows(Ws& ws, const Problem& p) noexcept {
  const int n = ws.n;
  const int c = n + ws.m;
  // A soft row (weight rho) is the hard row a_i'x - s_i of a slack s_i with curvature rho;
  // its least-distance normal has one more coordinate, -1 / sqrt(rho), of its own. That
  // coordinate is never shared: it adds 1 / rho to |m_i|^2 and nothing to a product with
  // another row, so the slack never appears as a variable (DAQP's soft constraints).
  ws.dimension = n;
  double largest_norm = 0.0;
  for (int i = 0; i < c; ++i) {
    // The span's ends trimmed of entries that cancelled to zero (an empty row: [n, n)).
    int begin = ws.span_begin[i];
    int end = ws.span_end[i];
    while (begin < end && ws.normals(i, begin) == 0.0) ++begin;
    while (end > begin && ws.normals(i, end - 1) == 0.0) --end;
    if (begin == end) begin = end = n;
    ws.span_begin[i] = begin;
    ws.span_end[i] = end;
    double* normal = address(ws.normals, i, begin);
    const double rho = i < n ? 0.0 : p.soft_weight[i - n];
    ws.dimension += rho > 0.0 ? 1 : 0;
    const double own = rho > 0.0 ? 1.0 / rho : 0.0;  // the slack coordinate's square
    const double norm = std::sqrt(kernels::dot(normal, normal, end - begin) + own);
    ws.norms[i] = norm;
    largest_norm = std::max(largest_norm, norm);
    const double inverse = norm > 0.0 ? 1.0 / norm : 0.0;
    ws.inverse_norms[i] = inverse;
    ws.soft_share[i] = own > 0.0 ? own / (norm * norm) : 0.0;
    kernels::scale(inverse, normal, end - begin);  // nothing for a zero row
  }
  // 1 / max_i |m_i| <= 1 / |m_i| of every nonzero row (a soft row's norm counts its slack
  // coordinate too: a larger norm, a smaller bound; zero rows do not change the maximum).
  ws.min_inverse_norm = 1.0 / largest_norm;
}

// Unit normals in the least-distance space: bounds first (rows of R^-1, upper triangular,
// so bound j's normal starts at column j), then the general rows a_i' R^-1 (a sum of the
// rows of R^-1). Each row's nonzero span [begin, end) is kept: a diagonal H makes a bound's
// normal e_j, a row of one robot in a block-diagonal H stays within that robot's columns.
// Every pass below runs over a row's possible nonzeros only (a bound's run of R^-1, a
// general row's union of the runs its entries sum), so a diagonal H costs n + nnz(A), not
// (n + m) n. Readers of a bound's normal stay inside its span (its other entries are not
// written); a general row is zero outside its span (the four-row scan reads the union).
template <class Ws, class Problem>
void compute_normals(Ws& ws, const Problem& p) noexcept {
  const int n = ws.n;
  const int c = n + ws.m;
  ws.normals.resize(c, n);
  ws.norms.resize(c);
  ws.inverse_norms.resize(c);
  for (int j = 0; j < n; ++j) {
    for (int k = j; k < ws.r_inverse_row_end[j]; ++k) ws.normals(j, k) = ws.r_inverse(j, k);
    ws.span_begin[j] = j;
    ws.span_end[j] = ws.r_inverse_row_end[j];
  }
  if (ws.diagonal) {
    // Row i's normal is a_i' R^-1 entry by entry (the sums below, without their zeros).
    for (int i = 0; i < ws.m; ++i) {
      double* normal = address(ws.normals, n + i, 0);
      for (int l = 0; l < n; ++l) normal[l] = p.A(i, l) * ws.r_inverse(l, l);
      ws.span_begin[n + i] = 0;
      ws.span_end[n + i] = n;
    }
    normalize_rows(ws, p);
    return;
  }
  ws.normals.bottomRows(ws.m).setZero();
  // Row i sums the runs [l, e_l) of R^-1 of its nonzeros a_il: its span starts at its first
  // nonzero and ends at the largest e_l (found at once where R^-1 is dense: e_l = n).
  for (int i = 0; i < ws.m; ++i) {
    int begin = 0;
    while (begin < n && p.A(i, begin) == 0.0) ++begin;
    int end = begin;
    for (int l = begin; l < n && end < n; ++l)
      if (p.A(i, l) != 0.0) end = std::max(end, ws.r_inverse_row_end[l]);
    ws.span_begin[n + i] = begin;
    ws.span_end[n + i] = end;
  }
  // Four rows at a time: each row of R^-1 is loaded once per four rows of A, over its
  // nonzero run only, and not at all where the four rows have no entry in its column (the
  // skipped terms are exact zeros: the same normals as the dense sums).
  int i = 0;
  for (; i + 4 <= ws.m; i += 4)
    for (int l = 0; l < n; ++l) {
      const double a0 = p.A(i, l);
      const double a1 = p.A(i + 1, l);
      const double a2 = p.A(i + 2, l);
      const double a3 = p.A(i + 3, l);
      if (a0 == 0.0 && a1 == 0.0 && a2 == 0.0 && a3 == 0.0) continue;
      kernels::axpy_four(a0, a1, a2, a3, address(ws.r_inverse, l, l), address(ws.normals, n + i, l),
                         address(ws.normals, n + i + 1, l), address(ws.normals, n + i + 2, l),
                         address(ws.normals, n + i + 3, l), ws.r_inverse_row_end[l] - l);
    }
  for (; i < ws.m; ++i)
    for (int l = 0; l < n; ++l)
      if (p.A(i, l) != 0.0)
        kernels::axpy(p.A(i, l), address(ws.r_inverse, l, l), address(ws.normals, n + i, l), ws.r_inverse_row_end[l] - l);
  normalize_rows(ws, p);
}

// |z| where |z|^2 overflowed (entries beyond about 1e154): scaled by its largest entry
// first. Out of line, so that the scans it serves keep their size.
template <class Vector>
[[gnu::cold, gnu::noinline]] double norm_beyond_overflow(const Vector& z) noexcept {
  const double largest = z.cwiseAbs().maxCoeff();
  if (!(largest < kInfinity)) return largest;  // inf (or NaN)
  return largest * (z / largest).norm();
}

// For f_eff (f, or f - eps x_k in a proximal iteration): v = R^-T f_eff, every row's
// bounds lo_i / |m_i|, hi_i / |m_i| and its accepted violation. The row holds
// m_i'(u - v) in [lo_i, hi_i] / |m_i|.
template <class Ws, class Problem, class Vector>
void compute_row_bounds(Ws& ws, const Problem& p, const Vector& f_eff, const QpSettings& settings) noexcept {
  const int n = ws.n;
  // v = R^-T f = sum_k f_k (row k of R^-1)': independent updates, where a substitution
  // with R' would chain every entry on the one before.
  ws.v.setZero(n);
  for (int k = 0; k < n; ++k) kernels::axpy(f_eff[k], address(ws.r_inverse, k, k), ws.v.data() + k, ws.span_end[k] - k);
  ws.v_norm = ws.v.norm();
  if (!(ws.v_norm < kInfinity)) ws.v_norm = norm_beyond_overflow(ws.v);
  const int c = n + ws.m;
  ws.lo.resize(c);
  ws.hi.resize(c);
  for (int j = 0; j < n; ++j) set_row_bounds(ws, j, p.lb[j], p.ub[j]);
  for (int i = 0; i < ws.m; ++i) set_row_bounds(ws, n + i, p.lA[i], p.uA[i]);
  ws.primal_tolerance = settings.primal_tolerance;
  ws.forward_count = 0;  // the working set's right-hand side changed
}

// Row i's bounds scaled to its unit normal. In the least-distance space the row holds
// m_i'u in [lo_i, hi_i] + m_i'v; the offset m_i'v is added only where a row is held (its
// bound in b_W), and the scan compares m_i'(u - v) with [lo_i, hi_i] directly, which
// also keeps the rounding of a large, nearly cancelling u and v out of it.
template <class Ws>
void set_row_bounds(Ws& ws, int i, double lo, double hi) noexcept {
  const double inverse_norm = ws.inverse_norms[i];
  if (inverse_norm == 0.0) {  // a zero row of A: 0 in [lo, hi] or the problem is infeasible
    ws.lo[i] = lo > 0.0 ? kInfinity : -kInfinity;
    ws.hi[i] = hi < 0.0 ? -kInfinity : kInfinity;
    return;
  }
  ws.lo[i] = lo * inverse_norm;
  ws.hi[i] = hi * inverse_norm;
}

// The violation row i may keep: relative to the row's own bounds in the problem's units,
// max(1, |lo|, |hi|) over the finite ones, mapped into the normalized row (times 1 / |m_i|),
// which is max(1 / |m_i|, |lo_i|, |hi_i|) of the scaled bounds. Evaluated only for a row
// violated more than every row before it in the scan, not for every row at every solve.
template <class Ws>
double accepted_violation(const Ws& ws, int i) noexcept {
  const auto finite_size = [](double bound) { return std::abs(bound) < kInfinity ? std::abs(bound) : 0.0; };
  return ws.primal_tolerance * std::max(ws.inverse_norms[i], std::max(finite_size(ws.lo[i]), finite_size(ws.hi[i])));
}

// m_i'w over the row's nonzero span (one entry for a bound of a diagonal H).
template <class Ws, class Vector>
double row_value(const Ws& ws, int i, const Vector& w) noexcept {
  const int b = ws.span_begin[i];
  const int length = ws.span_end[i] - b;
  const double* normal = address(ws.normals, i, b);
  return length == 1 ? normal[0] * w[b] : kernels::dot(normal, w.data() + b, length);
}

template <class Ws>
double dot_rows(const Ws& ws, int a, int b) noexcept {
  const int begin = std::max(ws.span_begin[a], ws.span_begin[b]);
  const int end = std::min(ws.span_end[a], ws.span_end[b]);
  return end > begin ? kernels::dot(address(ws.normals, a, begin), address(ws.normals, b, begin), end - begin) : 0.0;
}

// x = R^-1 (u - v).
template <class Ws, class Vector>
void recover_primal(const Ws& ws, Vector& x) noexcept {
  const auto& w = ws.w;
  x.resize(ws.n);
  // Row i of R^-1 has bound i's normal's nonzeros.
  for (int i = 0; i < ws.n; ++i) x[i] = kernels::dot(address(ws.r_inverse, i, i), w.data() + i, ws.span_end[i] - i);
}

}  // namespace concerto::qp::detail
