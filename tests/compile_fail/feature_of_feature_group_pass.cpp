// Twin of joint_of_feature_group_fail.cpp.
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Chi = FeatureGroup<2, 1>;

int main() {
  auto e = feature<Chi>(0);
  static_assert(ColsOf<decltype(e)>::kSize == 1);
  (void)e;
}
