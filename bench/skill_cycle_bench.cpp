// Times whole cycles of the nested composition on both arms of the simple
// simulation (master_slave(weight_scaling(CartesianMotion, Admittance), CartesianMotion)):
// per cycle both robots' kinematics, the assembly (joint bounds, expression evaluation,
// rows) and the solve, as medians, p99 and max, and each phase's share. Not RT: it keeps the timings in vectors.
#include <algorithm>
#include <cstdio>
#include <memory>
#include <vector>

#include "skill/nested_composition.hpp"

namespace {

struct Distribution {
  double median = 0.0, p99 = 0.0, max = 0.0;
};
Distribution distribution(std::vector<double> v) {  // not RT
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[v.size() * 99 / 100], v.back()};
}

}  // namespace

int main() {
  constexpr int kUntimed = 500;
  constexpr int kTimed = 20000;  // 20 s of 1 ms cycles: a push every 4 s
  auto sim = std::make_unique<concerto::test::SkillSimulation>();
  auto nested = std::make_unique<concerto::test::Nested>(concerto::test::make_nested(*sim));
  concerto::test::Disturbance disturbance;
  double sign = 1.0;
  std::vector<double> kinematics, assembly, solve, whole;  // us, not RT
  kinematics.reserve(kTimed);
  assembly.reserve(kTimed);
  solve.reserve(kTimed);
  whole.reserve(kTimed);
  for (int k = 0; k < kUntimed + kTimed; ++k) {
    const double t = k * sim->dt;
    sim->set_wrench(disturbance.at(t - 4.0 * static_cast<int>(t / 4.0), true));
    if (!sim->cycle(*nested)) {
      std::fprintf(stderr, "skill_cycle_bench: cycle %d failed\n", k);
      return 1;
    }
    if (nested->first.first.done()) {  // back and forth: start again from where the arms are
      sign = -sign;
      *nested = concerto::test::make_nested(*sim, sign);
    }
    if (k < kUntimed) continue;
    kinematics.push_back(1e-3 * sim->kinematics_ns);
    assembly.push_back(1e-3 * sim->assembly_ns);
    solve.push_back(1e-3 * sim->solve_ns);
    whole.push_back(1e-3 * (sim->kinematics_ns + sim->assembly_ns + sim->solve_ns));
  }
  const Distribution k = distribution(kinematics), a = distribution(assembly), s = distribution(solve),
                     w = distribution(whole);
  std::printf("nested composition, 16 variables, %d cycles (us):\n", kTimed);
  std::printf("  kinematics median %6.2f  p99 %6.2f  max %7.2f  (%.0f %% of the median cycle)\n", k.median, k.p99, k.max,
              100.0 * k.median / w.median);
  std::printf("  assembly   median %6.2f  p99 %6.2f  max %7.2f  (%.0f %%)\n", a.median, a.p99, a.max,
              100.0 * a.median / w.median);
  std::printf("  solve      median %6.2f  p99 %6.2f  max %7.2f  (%.0f %%)\n", s.median, s.p99, s.max,
              100.0 * s.median / w.median);
  std::printf("  cycle      median %6.2f  p99 %6.2f  max %7.2f\n", w.median, w.p99, w.max);
  return 0;
}
