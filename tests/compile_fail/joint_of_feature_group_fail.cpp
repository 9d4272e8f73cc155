// Must not compile: feature variables are read with feature(), not joint().
#include "concerto/expr.hpp"

using namespace concerto::expr;
using Chi = FeatureGroup<2, 1>;

int main() {
  auto e = joint<Chi>(0);
  (void)e;
}
