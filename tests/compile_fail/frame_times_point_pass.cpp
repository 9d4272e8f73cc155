// Twin of frame_times_scalar_fail.cpp: a frame applies to a point.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;

int main() {
  auto e = flange<Iiwa>() * Eigen::Vector3d(0.0, 0.0, 0.1);
  static_assert(std::is_same_v<KindOf<decltype(e)>, Vector3>);
  (void)e;
}
