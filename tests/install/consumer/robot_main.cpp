// Uses the installed robot headers: the iiwa's flange at the zero configuration is where its
// joint table puts it (every offset stacked along z; the y offsets cancel pairwise).
#include <cmath>
#include <cstdio>

#include "concerto/expr.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

int main() {
  using namespace concerto;
  using Iiwa = expr::JointGroup<0, 7>;
  expr::EvalContext<expr::VariableSpace<Iiwa>> ctx;
  if (ctx.set_chain<Iiwa>(robots::kKukaIiwa14) != ChainStatus::kOk) return 1;
  const double q[7] = {0, 0, 0, 0, 0, 0, 0};
  ctx.set_values<Iiwa>(q);
  const auto r = expr::origin(expr::flange<Iiwa>()).eval(ctx);
  // 0.1475 + 0.2125 + 0.228 + 0.192 + 0.2075 + 0.1925 + 0.091 + 0.035 m.
  const double height = 1.306;
  if (std::abs(r.value.x()) > 1e-12 || std::abs(r.value.y()) > 1e-12 || std::abs(r.value.z() - height) > 1e-12) {
    std::printf("unexpected iiwa flange: %g %g %g\n", r.value.x(), r.value.y(), r.value.z());
    return 1;
  }
  std::printf("consumer: iiwa flange at (%g, %g, %g)\n", r.value.x(), r.value.y(), r.value.z());
  return 0;
}
