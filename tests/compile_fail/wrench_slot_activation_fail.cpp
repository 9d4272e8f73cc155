// A weight scaling whose admittance reads the robot's wrench at [0, 6), provided, but whose
// activation reads a force at [6, 9) that no robot provides: the composition is checked
// through its activation too. (Twin: wrench_slot_provided_pass.cpp.)
#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "input_skills.hpp"

using namespace concerto;
using namespace concerto::compile_check;
using Chi = expr::FeatureGroup<1, 1>;
using Activation = decltype(expr::norm(expr::input<expr::Vector3, 6>()));
using Scaled = skill::WeightScaling<skill::CartesianMotion<Arm, Chi>, skill::Admittance<Arm, 0>, Activation>;
using Ctx = expr::EvalContext<expr::VariableSpace<Arm, Chi>, 16, 8>;
static_assert(sizeof(control::Controller<OneSkillMachine<Scaled>, Ctx, 32, 1, control::Robot<Arm, 0>>) > 0);
int main() { return 0; }
