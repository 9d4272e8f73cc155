// Must not compile: a frame cannot be scaled.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;

int main() {
  auto e = flange<Iiwa>() * 2.0;
  (void)e;
}
