// Twin of rotation_minus_rotation_fail.cpp: the orientation difference is a 3-vector.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;

int main() {
  auto e = orientation_difference(rotation(flange<Iiwa>()), rot_z(joint<Iiwa>(0)));
  static_assert(std::is_same_v<KindOf<decltype(e)>, Vector3>);
  (void)e;
}
