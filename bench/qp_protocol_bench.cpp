// Times the QP solver under the measurement protocol of ../shared/bench/README.md and
// prints one line per problem, regime and start: median, p99 and max solve time (us),
// mean iterations and failures. Not RT: it reads files and keeps timings in vectors.
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "concerto/io/qp_file.hpp"
#include "concerto/qp/dual_active_set_solver.hpp"
#include "support/solve_timing.hpp"

namespace {

constexpr int kMaxVariables = 64;
constexpr int kMaxRows = 128;
using Problem = concerto::qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = concerto::qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

constexpr int kVariants = 64;       // K: points on the closed curve
constexpr double kDelta = 0.05;     // size of the perturbation relative to the data's RMS
constexpr int kUntimed = 200;
constexpr int kTimed = 5000;

double rms(const Eigen::MatrixXd& m) { return m.size() == 0 ? 0.0 : std::sqrt(m.squaredNorm() / double(m.size())); }

// The finite entries of v, perturbed by d scaled by their RMS (infinite ones stay).
Eigen::VectorXd perturb_finite(const Eigen::VectorXd& v, const Eigen::VectorXd& d) {
  double sum = 0.0;
  int count = 0;
  for (int i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) {
      sum += v[i] * v[i];
      ++count;
    }
  const double scale = count > 0 ? std::sqrt(sum / count) : 0.0;
  Eigen::VectorXd out = v;
  for (int i = 0; i < v.size(); ++i)
    if (std::isfinite(v[i])) out[i] += scale * d[i];
  return out;
}

// Variant k of the closed loop, d = delta (cos(theta) - 1) u1 + delta sin(theta) u2.
struct Loop {
  Eigen::MatrixXd u1_a, u2_a, u1_h;
  Eigen::VectorXd u1_f, u2_f, u1_l, u2_l;
};

std::vector<std::unique_ptr<Problem>> make_variants(const concerto::io::QpData& base, bool all) {
  const int n = base.variables();
  const int m = base.rows();
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  const auto draw = [&](int rows, int cols) {
    Eigen::MatrixXd x(rows, cols);
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) x(i, j) = normal(rng);
    return x;
  };
  const Eigen::VectorXd u1_f = draw(n, 1), u2_f = draw(n, 1);
  const Eigen::VectorXd u1_l = draw(m, 1), u2_l = draw(m, 1);
  const Eigen::MatrixXd u1_a = draw(m, n), u2_a = draw(m, n);
  const Eigen::MatrixXd b = draw(n, n);
  const Eigen::MatrixXd psd = b * b.transpose() / double(n);  // positive semidefinite, RMS about 1
  std::vector<std::unique_ptr<Problem>> out;
  for (int k = 0; k < kVariants; ++k) {
    const double theta = 2.0 * M_PI * k / kVariants;
    const double c1 = kDelta * (std::cos(theta) - 1.0);
    const double c2 = kDelta * std::sin(theta);
    concerto::io::QpData v = base;
    v.q = base.q + rms(base.q) * (c1 * u1_f + c2 * u2_f);
    const Eigen::VectorXd dl = c1 * u1_l + c2 * u2_l;
    const Eigen::VectorXd width = base.u - base.l;
    v.l = perturb_finite(base.l, dl);
    v.u = perturb_finite(base.u, dl);  // the same shift: equalities stay equalities
    for (int i = 0; i < m; ++i)
      if (width[i] == 0.0) v.u[i] = v.l[i];
    if (all) {
      v.A = base.A + rms(base.A) * (c1 * u1_a + c2 * u2_a);
      v.P = base.P + rms(base.P) * (std::abs(c1) + std::abs(c2)) * psd;
    }
    auto p = std::make_unique<Problem>();
    if (!concerto::io::copy_to_problem(v, *p)) return {};
    out.push_back(std::move(p));
  }
  return out;
}

concerto::bench::SolveFigures run(const std::vector<std::unique_ptr<Problem>>& variants, bool all, bool warm) {
  auto solver = std::make_unique<Solver>();
  const concerto::qp::QpSettings settings;
  const auto variant = [&](int r) -> const Problem& { return *variants[static_cast<std::size_t>(r % kVariants)]; };
  return concerto::bench::time_solves(
      kUntimed, kTimed,
      [&](int r) {
        // Cold: nothing kept from the previous variant, except that in regime fb, where H
        // and A do not change, the factorizations of the first solve stay (the protocol
        // allows it).
        if (warm) return;
        if (all || r == 0) solver->reset();
        else solver->clear_working_set();
      },
      [&](int r) {
        return (!all && r > 0) ? solver->solve_changed_vectors(variant(r), settings) : solver->solve(variant(r), settings);
      },
      [&] { return solver->iterations(); });
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help") {
    std::printf(
        "usage: qp_protocol_bench FILE...\n"
        "Times DualActiveSetSolver<%d, %d> on each QP file (refdata qp text format) under the\n"
        "protocol of shared/bench/README.md: %d variants on a closed curve (delta %.2f),\n"
        "%d untimed then %d timed solves, regimes fb (f and row bounds change; solved by\n"
        "solve_changed_vectors, cold after clear_working_set) and all (H and A change too;\n"
        "cold after reset), cold and warm. Columns: file regime start median_us p99_us max_us mean_iterations failures.\n",
        kMaxVariables, kMaxRows, kVariants, kDelta, kUntimed, kTimed);
    return argc < 2 ? 2 : 0;
  }
  int exit_code = 0;
  std::printf("%-28s %-6s %-5s %10s %10s %10s %8s %8s\n", "file", "regime", "start", "median_us", "p99_us", "max_us",
              "iters", "failures");
  for (int a = 1; a < argc; ++a) {
    const concerto::io::QpFileResult file = concerto::io::read_qp_file(argv[a]);
    if (!file.ok()) {
      std::fprintf(stderr, "qp_protocol_bench: %s\n", file.error.c_str());
      exit_code = 1;
      continue;
    }
    std::string name = argv[a];
    name = name.substr(name.find_last_of('/') + 1);
    for (const bool all : {false, true}) {
      const auto variants = make_variants(*file.data, all);
      if (variants.empty()) {
        std::fprintf(stderr, "qp_protocol_bench: %s exceeds the capacity %d x %d\n", argv[a], kMaxVariables, kMaxRows);
        exit_code = 1;
        break;
      }
      for (const bool warm : {false, true}) {
        const concerto::bench::SolveFigures f = run(variants, all, warm);
        std::printf("%-28s %-6s %-5s %10.3f %10.2f %10.2f %8.2f %8d\n", name.c_str(), all ? "all" : "fb",
                    warm ? "warm" : "cold", f.median_us, f.p99_us, f.max_us, f.mean_iterations, f.failures);
      }
    }
  }
  return exit_code;
}
