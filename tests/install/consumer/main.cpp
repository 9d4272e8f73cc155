// Uses the installed headers: a one-joint chain's flange is at the expected place.
#include <cmath>
#include <cstdio>

#include "concerto/expr.hpp"

int main() {
  using namespace concerto;
  using Arm = expr::JointGroup<0, 1>;
  SerialChain<2> chain{};
  chain.segments[0] = {JointType::kRevolute, {0, 0, 0}, {0, 0, 0}, {0, 0, 1}, -3, 3, 1};
  chain.segments[1] = {JointType::kFixed, {0.5, 0, 0}, {0, 0, 0}, {1, 0, 0}, 0, 0, 0};
  chain.segment_count = 2;
  expr::EvalContext<expr::VariableSpace<Arm>> ctx;
  if (ctx.set_chain<Arm>(chain) != ChainStatus::kOk) return 1;
  const double q[1] = {M_PI / 2};
  ctx.set_values<Arm>(q);
  const auto r = expr::origin(expr::flange<Arm>()).eval(ctx);
  // The 0.5 m link turned a quarter turn about z points along +y; d(y)/dq = 0 there, d(x)/dq = -0.5.
  if (std::abs(r.value.y() - 0.5) > 1e-12 || std::abs(r.jacobian(0, 0) + 0.5) > 1e-12) {
    std::printf("unexpected flange: %g %g\n", r.value.x(), r.value.y());
    return 1;
  }
  std::printf("consumer: flange at (%g, %g, %g)\n", r.value.x(), r.value.y(), r.value.z());
  return 0;
}
