// A Type III master has no progress to follow: master_slave refuses it.
#include "composition_skills.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
template struct concerto::skill::MasterSlave<TypeIII, TypeI>;
int main() { return 0; }
