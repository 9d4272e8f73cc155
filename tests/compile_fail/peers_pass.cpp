// Twin of the peers rule: two Type I skills compile.
#include "composition_skills.hpp"
#include "concerto/skill/peers.hpp"
#include "concerto/expr/signals.hpp"

using namespace concerto;
using namespace concerto::compile_check;
static_assert(skill::Peers<TypeI, TypeI>::kType == skill::SkillType::kI);
int main() { return 0; }
