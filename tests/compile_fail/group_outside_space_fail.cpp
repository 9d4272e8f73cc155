// Must not compile: an expression reads a robot the context does not hold.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;
using Lwr = JointGroup<1, 7>;

int main() {
  EvalContext<VariableSpace<Iiwa>> ctx;
  auto r = flange<Lwr>().eval(ctx);
  (void)r;
}
