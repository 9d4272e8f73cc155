// Twin of the master_slave rules: a Type II master with a Type I slave compiles.
#include "composition_skills.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(skill::MasterSlave<TypeII, TypeI>::kType == skill::SkillType::kII);
int main() { return 0; }
