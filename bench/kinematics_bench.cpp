// Cost of one kinematics update (flange pose + geometric Jacobian from joint positions):
// concerto's ChainFrames update on its ChainModel (what the evaluation context runs once per
// robot per cycle) and expression evaluation against Orocos KDL on the same chain.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include <benchmark/benchmark.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "concerto/expr.hpp"
#include "concerto/kinematics/chain_frames.hpp"
#include "concerto/kinematics/chain_model.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"
#include "support/kdl_chain.hpp"

namespace {

using concerto::ChainFrames;
using concerto::ChainModel;
using Positions = Eigen::Map<const Eigen::Matrix<double, 7, 1>>;
using concerto::ChainStatus;
using concerto::Frame;
using Configuration = std::array<double, 7>;

// Each iteration reads the next of these, so no result can be hoisted out of the loop;
// 64 x 7 doubles stay in L1 next to the kinematics state.
constexpr std::size_t kConfigurations = 64;

template <int kMaxSegments>
std::array<Configuration, kConfigurations> random_configurations(const concerto::SerialChain<kMaxSegments>& chain,
                                                                 std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::array<Configuration, kConfigurations> out{};
  for (Configuration& q : out) {
    for (int j = 0; j < 7; ++j) {
      const concerto::ChainSegment& s = *chain.joint(j);
      q[static_cast<std::size_t>(j)] = std::uniform_real_distribution<double>(0.9 * s.lower, 0.9 * s.upper)(rng);
    }
  }
  return out;
}

const std::array<Configuration, kConfigurations> kIiwaQ = random_configurations(concerto::robots::kKukaIiwa14, 1);
const std::array<Configuration, kConfigurations> kLwrQ = random_configurations(concerto::robots::kKukaLwr4, 2);

void BM_ConcertoIiwa14(benchmark::State& state) {
  ChainModel<7> model;
  ChainFrames<7> kin;
  if (model.configure(concerto::robots::kKukaIiwa14) != ChainStatus::kOk) state.SkipWithError("configure failed");
  std::size_t i = 0;
  for (auto _ : state) {
    const double* q = kIiwaQ[i++ % kConfigurations].data();
    benchmark::DoNotOptimize(q);
    kin.update(model, Positions(q));
    benchmark::DoNotOptimize(kin.flange());
    benchmark::DoNotOptimize(kin.flange_jacobian());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ConcertoIiwa14);

void BM_ConcertoIiwa14AndLwr4(benchmark::State& state) {
  ChainModel<7> iiwa_model;
  ChainModel<7> lwr_model;
  ChainFrames<7> iiwa;
  ChainFrames<7> lwr;
  if (iiwa_model.configure(concerto::robots::kKukaIiwa14) != ChainStatus::kOk ||
      lwr_model.configure(concerto::robots::kKukaLwr4) != ChainStatus::kOk) {
    state.SkipWithError("configure failed");
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kConfigurations;
    const double* qa = kIiwaQ[k].data();
    const double* qb = kLwrQ[k].data();
    benchmark::DoNotOptimize(qa);
    benchmark::DoNotOptimize(qb);
    iiwa.update(iiwa_model, Positions(qa));
    lwr.update(lwr_model, Positions(qb));
    benchmark::DoNotOptimize(iiwa.flange());
    benchmark::DoNotOptimize(iiwa.flange_jacobian());
    benchmark::DoNotOptimize(lwr.flange());
    benchmark::DoNotOptimize(lwr.flange_jacobian());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ConcertoIiwa14AndLwr4);

namespace ex = concerto::expr;
using Iiwa = ex::JointGroup<0, 7>;
using Lwr = ex::JointGroup<1, 7>;
using Context = ex::EvalContext<ex::VariableSpace<Iiwa, Lwr>>;

// A flange target 10 cm in front of the robot, turned a little about every axis.
Frame target_frame() {
  Frame f;
  f.rotation = concerto::so3::exp(Eigen::Vector3d(0.3, -0.2, 0.5));
  f.origin = Eigen::Vector3d(0.5, 0.1, 0.6);
  return f;
}

// set_values recomputes the iiwa's kinematics, then the 6-row pose difference to a
// constant frame and its 6 x 7 Jacobian.
void BM_ExprPoseDifferenceIiwa14(benchmark::State& state) {
  Context ctx;
  if (ctx.set_chain<Iiwa>(concerto::robots::kKukaIiwa14) != ChainStatus::kOk) state.SkipWithError("set_chain");
  const auto e = ex::pose_difference(ex::flange<Iiwa>(), ex::constant(target_frame()));
  std::size_t i = 0;
  for (auto _ : state) {
    const Configuration& q = kIiwaQ[i++ % kConfigurations];
    benchmark::DoNotOptimize(q);
    ctx.set_values<Iiwa>(q);
    const auto r = e.eval(ctx);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ExprPoseDifferenceIiwa14);

// Both robots' kinematics, then the pose difference between the two flanges (6 x 14).
void BM_ExprPoseDifferenceIiwa14ToLwr4(benchmark::State& state) {
  Context ctx;
  if (ctx.set_chain<Iiwa>(concerto::robots::kKukaIiwa14) != ChainStatus::kOk ||
      ctx.set_chain<Lwr>(concerto::robots::kKukaLwr4) != ChainStatus::kOk) {
    state.SkipWithError("set_chain");
  }
  const auto e = ex::pose_difference(ex::flange<Iiwa>(), ex::flange<Lwr>());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kConfigurations;
    benchmark::DoNotOptimize(kIiwaQ[k]);
    benchmark::DoNotOptimize(kLwrQ[k]);
    ctx.set_values<Iiwa>(kIiwaQ[k]);
    ctx.set_values<Lwr>(kLwrQ[k]);
    const auto r = e.eval(ctx);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ExprPoseDifferenceIiwa14ToLwr4);

// KDL on the same chain as kdl_parser would build it: FK of the flange and the flange
// Jacobian, each solver walking the chain once.
void BM_KdlIiwa14(benchmark::State& state) {
  const KDL::Chain chain = concerto::test::make_kdl_chain(concerto::robots::kKukaIiwa14);
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac_solver(chain);
  KDL::JntArray q(7);
  KDL::Frame pose;
  KDL::Jacobian jac(7);
  std::size_t i = 0;
  for (auto _ : state) {
    const Configuration& c = kIiwaQ[i++ % kConfigurations];
    benchmark::DoNotOptimize(c);
    for (unsigned j = 0; j < 7; ++j) q(j) = c[j];
    const int fk_status = fk.JntToCart(q, pose);
    const int jac_status = jac_solver.JntToJac(q, jac);
    benchmark::DoNotOptimize(fk_status);
    benchmark::DoNotOptimize(jac_status);
    benchmark::DoNotOptimize(pose);
    benchmark::DoNotOptimize(jac.data);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KdlIiwa14);

}  // namespace

BENCHMARK_MAIN();
