// Must not compile: rotations do not subtract (use orientation_difference).
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;

int main() {
  auto e = rotation(flange<Iiwa>()) - rot_z(joint<Iiwa>(0));
  (void)e;
}
