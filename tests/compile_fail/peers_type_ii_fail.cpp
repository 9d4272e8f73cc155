// Peers synchronize controlled progress: a Type II peer is refused.
#include "composition_skills.hpp"
#include "concerto/skill/peers.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
template struct concerto::skill::Peers<TypeI, TypeII>;
int main() { return 0; }
