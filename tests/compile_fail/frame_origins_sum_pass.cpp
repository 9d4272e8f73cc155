// Twin of frame_plus_scalar_fail.cpp: the origins of two frames are 3-vectors and add.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;
using Lwr = JointGroup<1, 7>;

int main() {
  auto e = origin(flange<Iiwa>()) + origin(flange<Lwr>());
  static_assert(std::is_same_v<KindOf<decltype(e)>, Vector3>);
  static_assert(ColsOf<decltype(e)>::kSize == 14);
  (void)e;
}
