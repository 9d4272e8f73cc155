// A Type II slave's progress cannot be controlled: master_slave refuses it.
#include "composition_skills.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
template struct concerto::skill::MasterSlave<TypeI, TypeII>;
int main() { return 0; }
