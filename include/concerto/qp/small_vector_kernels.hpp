// Dot products and axpy updates on short contiguous runs of doubles (a few to a few dozen
// entries), the inner loops of the QP solver. Eigen's general kernels spend more on their
// set-up (alignment peeling, packet dispatch) than on the arithmetic at these lengths, and a
// dot product summed into one accumulator is bound by the add latency; these use four
// independent accumulators and loops the compiler vectorizes.
#pragma once

namespace concerto::qp::kernels {

// sum_i a[i] b[i] over n entries (n >= 0). Always inlined: at its many call sites GCC's
// inliner, near its growth limits, had left the ones of the iteration's inner steps out of
// line once the solver grew (7 % on the cold cells of bench/qp_protocol_bench).
[[nodiscard, gnu::always_inline]] inline double dot(const double* a, const double* b, int n) noexcept {
  if (n < 2) return n == 1 ? a[0] * b[0] : 0.0;  // a bound of a diagonal H: no reduction
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  double s3 = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  if (i + 2 <= n) {  // the tail in at most two steps, not a loop of up to three
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    i += 2;
  }
  if (i < n) s2 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

// The dot products of four rows with one x over n entries: x is loaded once for all four.
inline void dot_four(const double* a0, const double* a1, const double* a2, const double* a3, const double* x, int n,
                     double* out) noexcept {
  double s0 = 0.0;
  double s1 = 0.0;
  double s2 = 0.0;
  double s3 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    s0 += a0[i] * xi;
    s1 += a1[i] * xi;
    s2 += a2[i] * xi;
    s3 += a3[i] * xi;
  }
  out[0] = s0;
  out[1] = s1;
  out[2] = s2;
  out[3] = s3;
}

// x[i] *= alpha over n entries, four at a time (a row's normalization, a few to a few dozen).
inline void scale(double alpha, double* __restrict x, int n) noexcept {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    x[i] *= alpha;
    x[i + 1] *= alpha;
    x[i + 2] *= alpha;
    x[i + 3] *= alpha;
  }
  for (; i < n; ++i) x[i] *= alpha;
}

// y[i] += alpha x[i] over n entries; x and y do not overlap.
inline void axpy(double alpha, const double* __restrict x, double* __restrict y, int n) noexcept {
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    y[i] += alpha * x[i];
    y[i + 1] += alpha * x[i + 1];
    y[i + 2] += alpha * x[i + 2];
    y[i + 3] += alpha * x[i + 3];
  }
  if (i + 2 <= n) {
    y[i] += alpha * x[i];
    y[i + 1] += alpha * x[i + 1];
    i += 2;
  }
  if (i < n) y[i] += alpha * x[i];
}

// y0[i] += a0 x[i], ..., y3[i] += a3 x[i] over n entries: four rows updated from one load of
// x; no two of x, y0, ..., y3 overlap.
inline void axpy_four(double a0, double a1, double a2, double a3, const double* __restrict x, double* __restrict y0,
                      double* __restrict y1, double* __restrict y2, double* __restrict y3, int n) noexcept {
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    y0[i] += a0 * xi;
    y1[i] += a1 * xi;
    y2[i] += a2 * xi;
    y3[i] += a3 * xi;
  }
}

// y[i] -= a0 x0[i] + a1 x1[i] + a2 x2[i] + a3 x3[i] over n entries: four updates in one pass
// over y, which is loaded and stored once; y overlaps none of x0, ..., x3.
inline void subtract_four(double a0, double a1, double a2, double a3, const double* x0, const double* x1,
                          const double* x2, const double* x3, double* __restrict y, int n) noexcept {
  for (int i = 0; i < n; ++i) y[i] -= (a0 * x0[i] + a1 * x1[i]) + (a2 * x2[i] + a3 * x3[i]);
}

}  // namespace concerto::qp::kernels
