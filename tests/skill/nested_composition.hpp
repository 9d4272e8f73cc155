// The nested composition of the issue on both arms of the simple simulation, shared by its
// test and its benchmark: master_slave(weight_scaling(CartesianMotion of the iiwa,
// Admittance, |F|), CartesianMotion of the LWR4), and the wrench it is disturbed with.
#pragma once

#include <random>

#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/master_slave.hpp"
#include "concerto/skill/weight_scaling.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using MasterMotion = skill::CartesianMotion<SimArm, SimChi>;
using SlaveMotion = skill::CartesianMotion<SimLwr, SimChi2>;
using Push = skill::Admittance<SimArm, kWrenchSlot>;
using PushForce = decltype(expr::norm(expr::input<expr::Vector3, kWrenchSlot>()));
using Scaled = skill::WeightScaling<MasterMotion, Push, PushForce>;
using Nested = skill::MasterSlave<Scaled, SlaveMotion>;

// zeta = |F| (N), deadband 3 N, alpha 0.2 / N: w(20 N) = tanh(3.4) = 0.998, noise of sigma
// 0.5 N per axis stays below 3 N (six sigma of its norm). sign -1 runs both motions back.
inline Nested make_nested(SkillSimulation& sim, double sign = 1.0) {
  Nested n{{skill::weight_scaling(MasterMotion{}, Push{}, expr::norm(expr::input<expr::Vector3, kWrenchSlot>()), 0.2, 3.0),
            SlaveMotion{}},
           2.0};
  MasterMotion& master = n.first.first;
  SlaveMotion& slave = n.second;
  const Frame a = sim.ctx.kinematics<SimArm>().flange();
  const Frame b = sim.ctx.kinematics<SimLwr>().flange();
  master.parameters.target = a;
  master.parameters.target.origin += sign * Eigen::Vector3d(0.0, -0.4, 0.0);
  master.parameters.limits = {0.08, 0.5, 0.5, 1.0};
  slave.parameters.target = b;
  slave.parameters.target.origin += sign * Eigen::Vector3d(0.3, 0.0, 0.1);
  slave.parameters.limits = {0.2, 0.5, 0.5, 1.0};  // faster alone: the coupling holds it back
  n.activate(sim.ctx);
  return n;
}

struct Disturbance {
  std::mt19937_64 rng{4242};
  std::normal_distribution<double> noise{0.0, 0.5};
  Vector6 at(double t, bool push) {
    Vector6 w = Vector6::Zero();
    for (int i = 0; i < 3; ++i) w[i] = noise(rng);
    if (push && t >= 1.0 && t < 2.0) w[1] += 20.0;  // against the master's motion (-y)
    return w;
  }
};

}  // namespace concerto::test
