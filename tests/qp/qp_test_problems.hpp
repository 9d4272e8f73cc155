// Test problems for the QP solver: refdata QP files and OPTIMA.txt read into a problem of
// a given capacity, and a generator of random QPs built around a known solution.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "concerto/io/qp_file.hpp"
#include "concerto/qp/qp_problem.hpp"

namespace concerto::test {

// ---- the refdata text format ----------------------------------------------------------------

// One number of OPTIMA.txt: "inf", "+inf", "-inf" or a decimal; false on anything else, so
// a mangled file fails the test instead of reading as zeros.
inline bool parse_qp_number(const std::string& token, double& value) {
  if (token == "inf" || token == "+inf") {
    value = qp::kInfinity;
    return true;
  }
  if (token == "-inf") {
    value = -qp::kInfinity;
    return true;
  }
  char* end = nullptr;
  value = std::strtod(token.c_str(), &end);
  return !token.empty() && end == token.c_str() + token.size() && std::isfinite(value);
}

// Reads a QP file with the library's reader (lib/qp_file.cpp) into `problem`. False, with
// the reader's message in `error`, on a malformed file or sizes over the capacity.
// not RT (file I/O, allocates)
template <int kN, int kM>
bool read_qp_text(const std::filesystem::path& path, qp::QpProblem<kN, kM>& problem, std::string& error) {
  const io::QpFileResult file = io::read_qp_file(path);
  if (!file.ok()) {
    error = file.error;
    return false;
  }
  if (!io::copy_to_problem(*file.data, problem)) {
    error = path.string();
    error += " exceeds the capacity ";
    error += std::to_string(kN);
    error += " x ";
    error += std::to_string(kM);
    return false;
  }
  return true;
}

// OPTIMA.txt: NAME -> f_opt_minus_r (the value 0.5x'Px + q'x must reach). Lines starting
// with '#' are comments; columns NAME n m n_eq r f_opt f_opt_minus_r.
// not RT (file I/O, allocates)
inline bool read_optima(const std::filesystem::path& path, std::map<std::string, double>& optima, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot open " + path.string();
    return false;
  }
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name;
    std::string column[6];
    if (!(fields >> name)) continue;  // blank line
    for (std::string& c : column)
      if (!(fields >> c)) {
        error = "short line in " + path.string() + ": " + line;
        return false;
      }
    double value = 0.0;
    if (!parse_qp_number(column[5], value)) {
      error = "bad f_opt_minus_r in " + path.string() + ": " + line;
      return false;
    }
    optima[name] = value;
  }
  return true;
}

// ---- random problems around a known primal-dual point ---------------------------------------

// What the generator puts in a problem. Fractions are probabilities per constraint.
struct RandomQpOptions {
  int min_variables = 1;
  int max_variables = 60;
  int min_rows = 0;
  int max_rows = 120;
  double min_log10_cond = 0.0;  // cond(H) = 10^U(min, max)
  double max_log10_cond = 8.0;
  double log10_h_scale = 1.0;    // smallest eigenvalue of H = 10^U(-this, this)
  double log10_row_scale = 1.0;  // each row of A scaled by 10^U(-this, this)
  double active_bound_fraction = 0.3;  // bounds held at x*, with a multiplier of the right sign
  double fixed_variable_fraction = 0.03;
  double active_row_fraction = 0.3;
  double equality_fraction = 0.1;
  double duplicate_fraction = 0.05;   // a row repeated (scaled by a positive factor) with its bound
  double dependent_fraction = 0.05;   // a combination of active constraints, itself active at x*
  double weakly_active_fraction = 0.2;  // of the active ones: multiplier exactly zero
  double infinite_bound_fraction = 0.3;  // an inactive side set to +-inf
  double free_row_fraction = 0.03;       // both sides infinite
};

// A problem with its known solution. x_star is the unique minimizer (H is positive
// definite); y_star and z_star are one choice of the multipliers (not unique when active
// constraints are dependent).
struct KnownSolution {
  Eigen::VectorXd x_star;
  Eigen::VectorXd y_star;
  Eigen::VectorXd z_star;
  double cond = 1.0;
  double lambda_min = 1.0;  // smallest eigenvalue of H
  int active_count = 0;
};

// H = Q diag(lambda) Q' with Q a random orthogonal matrix (QR of a Gaussian matrix, signs
// fixed so Q is Haar distributed) and lambda logspaced over [scale, scale * cond].
// not RT (allocates)
inline Eigen::MatrixXd random_spd_matrix(std::mt19937_64& rng, int n, double cond, double scale) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  Eigen::MatrixXd g(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) g(i, j) = gauss(rng);
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
  Eigen::MatrixXd q = qr.householderQ();
  const Eigen::MatrixXd r = qr.matrixQR().triangularView<Eigen::Upper>();
  for (int j = 0; j < n; ++j)
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  Eigen::VectorXd lambda(n);
  for (int j = 0; j < n; ++j) {
    const double t = n == 1 ? 0.0 : static_cast<double>(j) / (n - 1);
    lambda[j] = scale * std::pow(cond, t);
  }
  if (n == 1) lambda[0] = scale * std::sqrt(cond);  // cond means nothing for one variable
  Eigen::MatrixXd h = q * lambda.asDiagonal() * q.transpose();
  return 0.5 * (h + h.transpose());
}

// Fills `problem` with a random feasible strictly convex QP whose solution `known` is
// built first: x*, then for every constraint a role (active at a side with a multiplier of
// that side's sign, weakly active with a zero multiplier, equality, inactive with a gap,
// free), then f = -(H x* + A'y + z) so stationarity holds. Duplicate rows and rows that are
// positive combinations of active constraints make the active set degenerate (more active
// rows than independent directions, or dependent ones). False only when the sizes exceed
// the capacity. not RT (allocates)
template <int kN, int kM>
bool make_random_qp(std::mt19937_64& rng, const RandomQpOptions& o, qp::QpProblem<kN, kM>& problem,
                    KnownSolution& known) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  auto uniform_int = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto chance = [&](double p) { return unit(rng) < p; };
  auto magnitude = [&]() { return std::pow(10.0, -1.0 + 2.0 * unit(rng)); };  // in [0.1, 10]
  auto gap = [&]() { return 0.01 + unit(rng); };

  const int n = uniform_int(o.min_variables, o.max_variables);
  const int m = uniform_int(o.min_rows, o.max_rows);
  if (!problem.resize(n, m)) return false;
  known.cond = std::pow(10.0, o.min_log10_cond + (o.max_log10_cond - o.min_log10_cond) * unit(rng));
  const double h_scale = std::pow(10.0, o.log10_h_scale * (2.0 * unit(rng) - 1.0));
  const Eigen::MatrixXd h = random_spd_matrix(rng, n, known.cond, h_scale);
  problem.H = h;
  known.lambda_min = h_scale;

  known.x_star.resize(n);
  for (int j = 0; j < n; ++j) known.x_star[j] = 2.0 * unit(rng) - 1.0;
  known.y_star.setZero(m);
  known.z_star.setZero(n);
  known.active_count = 0;
  const Eigen::VectorXd& x = known.x_star;

  // A side held at its value v with multiplier sign s (+1 upper, -1 lower); the other side
  // gets a gap or becomes infinite.
  auto set_active = [&](double& lo, double& hi, double v, double& multiplier, double sign, double width) {
    const bool weak = chance(o.weakly_active_fraction);
    multiplier = weak ? 0.0 : sign * magnitude();
    const double other = chance(o.infinite_bound_fraction) ? qp::kInfinity : gap() * width;
    if (sign > 0) {
      hi = v;
      lo = v - other;
    } else {
      lo = v;
      hi = v + other;
    }
    ++known.active_count;
  };
  auto set_inactive = [&](double& lo, double& hi, double v, double width) {
    lo = chance(o.infinite_bound_fraction) ? -qp::kInfinity : v - gap() * width;
    hi = chance(o.infinite_bound_fraction) ? qp::kInfinity : v + gap() * width;
  };

  // Bounds.
  for (int j = 0; j < n; ++j) {
    double& z = known.z_star[j];
    if (chance(o.fixed_variable_fraction)) {
      problem.lb[j] = problem.ub[j] = x[j];
      z = gauss(rng);
      ++known.active_count;
    } else if (chance(o.active_bound_fraction)) {
      set_active(problem.lb[j], problem.ub[j], x[j], z, chance(0.5) ? 1.0 : -1.0, 1.0);
    } else {
      set_inactive(problem.lb[j], problem.ub[j], x[j], 1.0);
    }
  }

  // Rows. `active_rows` remembers the active ones (with their side) for dependent rows.
  std::vector<std::pair<int, double>> active_rows;
  for (int i = 0; i < m; ++i) {
    const double row_scale = std::pow(10.0, o.log10_row_scale * (2.0 * unit(rng) - 1.0));
    double& y = known.y_star[i];
    double& lo = problem.lA[i];
    double& hi = problem.uA[i];
    if (i > 0 && chance(o.duplicate_fraction)) {
      // A copy of an earlier row scaled by c > 0, with its bounds scaled alike: the same
      // constraint twice, so at most one of the two can be in an independent working set.
      const int k = uniform_int(0, i - 1);
      const double c = chance(0.5) ? 1.0 : magnitude();
      problem.A.row(i) = c * problem.A.row(k);
      lo = c * problem.lA[k];
      hi = c * problem.uA[k];
      const double yk = known.y_star[k];
      // The multiplier of the copy has the sign of the original's side (or is zero). The
      // original's side is read off its own row: c (a'x) and (c a)'x may differ by rounding.
      const double vk = problem.A.row(k).dot(x);
      const bool at_upper = problem.uA[k] == vk;
      const bool at_lower = problem.lA[k] == vk;
      if (at_upper && at_lower) y = gauss(rng);
      else if (at_upper && yk >= 0.0) y = magnitude() * unit(rng);
      else if (at_lower && yk <= 0.0) y = -magnitude() * unit(rng);
      else y = 0.0;
      if (at_upper || at_lower) {
        ++known.active_count;
        active_rows.emplace_back(i, at_upper ? 1.0 : -1.0);
      }
      continue;
    }
    if (!active_rows.empty() && chance(o.dependent_fraction)) {
      // a_i = sum of c_k s_k a_k over a few active rows (s_k their side, c_k > 0), held at
      // the upper side: a'x <= a'x* is implied by the rows it combines, so it is active and
      // redundant (degenerate); its multiplier may still be positive.
      Eigen::RowVectorXd a = Eigen::RowVectorXd::Zero(n);
      const int terms = uniform_int(1, 3);
      for (int t = 0; t < terms; ++t) {
        const auto& [k, side] = active_rows[static_cast<std::size_t>(uniform_int(0, static_cast<int>(active_rows.size()) - 1))];
        a += magnitude() * side * problem.A.row(k);
      }
      problem.A.row(i) = a;
      const double v = a.dot(x);
      hi = v;
      lo = chance(o.infinite_bound_fraction) ? -qp::kInfinity : v - gap() * row_scale;
      y = chance(0.5) ? 0.0 : magnitude();
      ++known.active_count;
      active_rows.emplace_back(i, 1.0);
      continue;
    }
    for (int j = 0; j < n; ++j) problem.A(i, j) = row_scale * gauss(rng);
    const double v = problem.A.row(i).dot(x);
    const double width = row_scale * std::sqrt(static_cast<double>(n));
    if (chance(o.free_row_fraction)) {
      lo = -qp::kInfinity;
      hi = qp::kInfinity;
    } else if (chance(o.equality_fraction)) {
      lo = hi = v;
      y = gauss(rng);
      ++known.active_count;
      active_rows.emplace_back(i, y >= 0.0 ? 1.0 : -1.0);
    } else if (chance(o.active_row_fraction)) {
      const double sign = chance(0.5) ? 1.0 : -1.0;
      set_active(lo, hi, v, y, sign, row_scale);
      active_rows.emplace_back(i, sign);
    } else {
      set_inactive(lo, hi, v, width);
    }
  }
  problem.f = -(h * x + problem.A.transpose() * known.y_star + known.z_star);
  return true;
}

// ---- rescaled problems -----------------------------------------------------------------------

// The factors of a change of units that keeps a problem's solution known: variable j measured
// in units of d_j (x = D x~), the objective times sigma, row i times r_i. Then
//   H~ = sigma D H D, f~ = sigma D f, A~ = R A D, lA~ = R lA (uA~ likewise), lb~ = D^-1 lb
// (ub~ likewise), and x~* = D^-1 x*, y~* = sigma R^-1 y*, z~* = sigma D z* solve it.
struct QpScaling {
  double objective = 1.0;   // sigma
  Eigen::VectorXd variable;  // d, n entries > 0
  Eigen::VectorXd row;       // r, m entries > 0
};

// Rescales `problem` and its known solution in place. cond and lambda_min of `known` describe
// the problem before the change of units (D H D has another spectrum). not RT (allocates)
template <int kN, int kM>
void rescale_qp(const QpScaling& s, qp::QpProblem<kN, kM>& problem, KnownSolution& known) {
  const int n = problem.variables();
  const int m = problem.rows();
  const Eigen::VectorXd& d = s.variable;
  const Eigen::VectorXd& r = s.row;
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) problem.H(j, k) *= s.objective * (d[j] * d[k]);  // d_j d_k = d_k d_j: H stays symmetric
  for (int j = 0; j < n; ++j) {
    problem.f[j] *= s.objective * d[j];
    problem.lb[j] /= d[j];  // an infinite bound stays infinite
    problem.ub[j] /= d[j];
    known.x_star[j] /= d[j];
    known.z_star[j] *= s.objective * d[j];
  }
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) problem.A(i, j) *= r[i] * d[j];
    problem.lA[i] *= r[i];
    problem.uA[i] *= r[i];
    known.y_star[i] *= s.objective / r[i];
  }
}

}  // namespace concerto::test
