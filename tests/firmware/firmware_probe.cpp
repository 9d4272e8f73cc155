// One translation unit that includes every core header and instantiates the control-path
// code (both robots' kinematics and a mixed expression), built without exceptions or RTTI
// for the host and for a Cortex-M7.
#include "concerto_all_core_headers.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace {

using namespace concerto::expr;
using Iiwa = JointGroup<0, 7>;
using Lwr = JointGroup<1, 7>;
using Chi = FeatureGroup<2, 1>;
using Space = VariableSpace<Iiwa, Lwr, Chi>;

EvalContext<Space, 16, 16> context;

}  // namespace

// Sets both robots to q (7 + 7 values) and chi to `chi_value`, then returns the sum of a
// pose difference between the flanges, its Jacobian entries and a scalar expression of
// time and the feature; 0 when a chain fails to configure.
extern "C" double concerto_firmware_probe(const double* q, double chi_value, double t) {
  if (!context.chain_configured<Iiwa>() &&
      context.set_chain<Iiwa>(concerto::robots::kKukaIiwa14) != concerto::ChainStatus::kOk)
    return 0.0;
  if (!context.chain_configured<Lwr>() &&
      context.set_chain<Lwr>(concerto::robots::kKukaLwr4) != concerto::ChainStatus::kOk)
    return 0.0;
  context.set_values<Iiwa>(q);
  context.set_values<Lwr>(q + 7);
  const double chi[1] = {chi_value};
  context.set_values<Chi>(chi);
  context.set_time(t);
  const auto e = pose_difference(flange<Iiwa>(), flange<Lwr>() * constant(concerto::Frame{}));
  const auto r = e.eval(context);
  const auto s = (tanh(feature<Chi>(0) * time()) + atan2(z_of(origin(link_frame<Iiwa>(3))), 1.0)).eval(context);
  return r.value.sum() + r.jacobian.sum() + s.value + s.jacobian.sum();
}
