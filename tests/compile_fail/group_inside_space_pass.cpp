// Twin of group_outside_space_fail.cpp.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;
using Lwr = JointGroup<1, 7>;

int main() {
  EvalContext<VariableSpace<Iiwa, Lwr>> ctx;
  auto r = flange<Lwr>().eval(ctx);
  (void)r;
}
