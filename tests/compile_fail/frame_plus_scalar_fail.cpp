// Must not compile: a frame plus a scalar has no meaning.
#include "concerto/expr.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;

int main() {
  auto e = flange<Iiwa>() + joint<Iiwa>(0);
  (void)e;
}
