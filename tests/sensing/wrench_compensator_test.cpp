// The wrench the skills read (WrenchCompensator): a noise-free simulated sensor on the iiwa
// with a tool, a payload and a bias; the payload's weight removed through 50 orientations,
// the residual of a 10 % wrong mass against its prediction, a known TCP wrench recovered,
// the robot's own load compensation not removed twice, the tare request, the settings'
// checks, the whole cell moved by a rigid transform, and no heap in the cycle.

#include "concerto/sensing/wrench_compensator.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "concerto/core/so3.hpp"
#include "concerto/expr.hpp"
#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"
#include "support/allocation_counter.hpp"

namespace concerto {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Vector7 = Eigen::Matrix<double, 7, 1>;

constexpr double kTolerance = 1e-9;  // N and N m: the bound for a noise-free sensor

Frame make_frame(const Eigen::Vector3d& rotation_vector, const Eigen::Vector3d& origin) {
  Frame f;
  f.rotation = so3::exp(rotation_vector);
  f.origin = origin;
  return f;
}

// The cell of these tests: the iiwa with a tool 15 cm out, turned; a sensor 3 cm above the
// flange, turned 30 degrees about flange z; 2 kg whose centre of mass is off every axis.
Frame tool_frame() { return make_frame(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0.01, -0.02, 0.15)); }
Frame sensor_frame() { return make_frame(Eigen::Vector3d(0.0, 0.0, 0.5236), Eigen::Vector3d(0.0, 0.0, 0.03)); }
Payload payload(double mass) { return {mass, Eigen::Vector3d(0.02, -0.01, 0.08)}; }
const Vector6 kBias = (Vector6() << 1.5, -2.0, 0.7, 0.05, -0.08, 0.02).finished();  // sensor axes

WrenchCompensationSettings settings(double mass) {
  WrenchCompensationSettings s;
  s.payload = payload(mass);
  s.sensor_in_flange = sensor_frame();
  return s;
}

ChainKinematics<7> iiwa() {
  ChainKinematics<7> k;
  EXPECT_EQ(k.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  EXPECT_EQ(k.set_tool(tool_frame()), ChainStatus::kOk);
  return k;
}

Vector7 random_configuration(std::mt19937_64& rng) {
  Vector7 q;
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaIiwa14.joint(j);
    q[j] = std::uniform_real_distribution<double>(0.95 * s->lower, 0.95 * s->upper)(rng);
  }
  return q;
}

// The noise-free sensor, written from the physics rather than from the compensator: it
// carries the payload (weight m g at its centre of mass) and whatever the environment
// applies at the TCP (force f_tcp and moment m_tcp about the TCP, cell coordinates), and
// reports their resultant about its own origin in its own axes, plus its bias.
struct SimulatedSensor {
  Frame sensor_in_flange = sensor_frame();
  Payload load = payload(2.0);
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  Vector6 bias = kBias;
  bool robot_removes_load = false;  // the robot's controller already took the load out

  Wrench read(const Frame& flange, const Frame& tcp, const Eigen::Vector3d& f_tcp = Eigen::Vector3d::Zero(),
              const Eigen::Vector3d& m_tcp = Eigen::Vector3d::Zero()) const {
    const Frame sensor = flange * sensor_in_flange;
    Eigen::Vector3d force = f_tcp;
    Eigen::Vector3d moment = m_tcp + (tcp.origin - sensor.origin).cross(f_tcp);
    if (!robot_removes_load) {
      const Eigen::Vector3d weight = load.mass * gravity;
      force += weight;
      moment += (flange.apply(load.center_of_mass) - sensor.origin).cross(weight);
    }
    Wrench w;
    w.force = sensor.rotation.transpose() * force + bias.head<3>();
    w.torque = sensor.rotation.transpose() * moment + bias.tail<3>();
    w.stamp_ns = 7;
    w.valid = true;
    return w;
  }
};

// Configures `c`, moves `k` to a random pose and tares there through a request the next
// compute() honours (zero wrench, valid, the bias recorded).
void tare_at_a_random_pose(const WrenchCompensationSettings& s, const SimulatedSensor& sensor, std::mt19937_64& rng,
                           ChainKinematics<7>& k, WrenchCompensator& c) {
  ASSERT_EQ(c.configure(s), WrenchCompensationConfigStatus::kOk);
  k.update(random_configuration(rng));
  c.request_tare();
  const CompensatedWrench tared = c.compute(sensor.read(k.flange(), k.tool()), k.frames());
  ASSERT_EQ(tared.status, WrenchCompensationStatus::kTared);
  EXPECT_TRUE(tared.wrench.valid);
  EXPECT_TRUE(tared.wrench.force.isZero(0.0));
}

double norm6(const Wrench& w) { return std::sqrt(w.force.squaredNorm() + w.torque.squaredNorm()); }

TEST(WrenchCompensator, RemovesTwoKilogramsThroughFiftyOrientations) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  WrenchCompensator c;
  std::mt19937_64 rng(1601);
  tare_at_a_random_pose(settings(2.0), sensor, rng, k, c);
  EXPECT_LT((c.bias() - kBias).norm(), kTolerance) << "the tare recorded the sensor's offset, not the payload";
  double worst = 0.0;
  double raw_smallest = std::numeric_limits<double>::infinity();
  for (int n = 0; n < 50; ++n) {
    k.update(random_configuration(rng));
    const Wrench raw = sensor.read(k.flange(), k.tool());
    const CompensatedWrench r = c.compute(raw, k.frames());
    ASSERT_EQ(r.status, WrenchCompensationStatus::kOk);
    EXPECT_TRUE(r.wrench.valid);
    EXPECT_EQ(r.wrench.stamp_ns, 7);
    worst = std::max(worst, norm6(r.wrench));
    raw_smallest = std::min(raw_smallest, raw.force.norm());
  }
  EXPECT_LT(worst, kTolerance);
  EXPECT_GT(raw_smallest, 15.0) << "the raw readings carry the 19.6 N weight (and the bias)";
}

// Tared with the right model, then configured 10 % heavy: what is left is the weight of
// -0.1 m at the centre of mass, as an environment wrench, moved to the TCP in cell axes.
TEST(WrenchCompensator, WrongMassLeavesItsPredictedResidual) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  WrenchCompensator c;
  std::mt19937_64 rng(1602);
  tare_at_a_random_pose(settings(2.0), sensor, rng, k, c);
  ASSERT_EQ(c.configure(settings(2.2)), WrenchCompensationConfigStatus::kOk);  // the bias stays
  for (int n = 0; n < 50; ++n) {
    k.update(random_configuration(rng));
    const CompensatedWrench r = c.compute(sensor.read(k.flange(), k.tool()), k.frames());
    ASSERT_EQ(r.status, WrenchCompensationStatus::kOk);
    const Eigen::Vector3d residual_force = (2.0 - 2.2) * sensor.gravity;  // -0.1 m g
    const Eigen::Vector3d com = k.flange().apply(sensor.load.center_of_mass);
    const Eigen::Vector3d residual_moment = (com - k.tool().origin).cross(residual_force);
    EXPECT_LT((r.wrench.force - residual_force).norm(), kTolerance);
    EXPECT_LT((r.wrench.torque - residual_moment).norm(), kTolerance);
    EXPECT_GT(residual_force.norm(), 1.9);
  }
}

TEST(WrenchCompensator, RecoversAKnownWrenchAtTheTcp) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  WrenchCompensator c;
  ASSERT_EQ(c.configure(settings(2.0)), WrenchCompensationConfigStatus::kOk);
  std::mt19937_64 rng(1603);
  k.update(random_configuration(rng));
  ASSERT_EQ(c.tare_now(sensor.read(k.flange(), k.tool()), k.flange()), WrenchCompensationStatus::kTared);
  std::uniform_real_distribution<double> f(-40.0, 40.0);
  std::uniform_real_distribution<double> m(-5.0, 5.0);
  for (int n = 0; n < 50; ++n) {
    k.update(random_configuration(rng));
    const Eigen::Vector3d force(f(rng), f(rng), f(rng));
    const Eigen::Vector3d moment(m(rng), m(rng), m(rng));
    const CompensatedWrench r = c.compute(sensor.read(k.flange(), k.tool(), force, moment), k.frames());
    ASSERT_EQ(r.status, WrenchCompensationStatus::kOk);
    EXPECT_LT((r.wrench.force - force).norm(), kTolerance);
    EXPECT_LT((r.wrench.torque - moment).norm(), kTolerance) << "the moment about the TCP";
  }
}

// Sunrise with load data, the KRC with its tool: the reading has no payload weight in it.
TEST(WrenchCompensator, LoadCompensatedByTheRobotIsNotRemovedTwice) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  sensor.robot_removes_load = true;
  sensor.bias.setZero();
  WrenchCompensationSettings s = settings(2.0);
  s.load_compensated_by_robot = true;
  WrenchCompensator c;
  ASSERT_EQ(c.configure(s), WrenchCompensationConfigStatus::kOk);
  WrenchCompensator twice;  // the same payload removed again: off by its weight
  ASSERT_EQ(twice.configure(settings(2.0)), WrenchCompensationConfigStatus::kOk);
  std::mt19937_64 rng(1604);
  const Eigen::Vector3d force(3.0, -4.0, 12.0);
  for (int n = 0; n < 20; ++n) {
    k.update(random_configuration(rng));
    const Wrench raw = sensor.read(k.flange(), k.tool(), force);
    const CompensatedWrench r = c.compute(raw, k.frames());
    EXPECT_LT((r.wrench.force - force).norm(), kTolerance);
    EXPECT_LT(r.wrench.torque.norm(), kTolerance);
    EXPECT_NEAR((twice.compute(raw, k.frames()).wrench.force - force).norm(), 2.0 * 9.81, 1e-9);
  }
}

// The same wrench about the flange origin for skills specified on the flange.
TEST(WrenchCompensator, AboutTheFlangeOrigin) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  WrenchCompensationSettings s = settings(2.0);
  s.about = WrenchReference::kFlange;
  WrenchCompensator c;
  std::mt19937_64 rng(1607);
  tare_at_a_random_pose(s, sensor, rng, k, c);
  const Eigen::Vector3d force(-6.0, 2.0, 9.0);
  const Eigen::Vector3d moment(0.5, -0.4, 0.3);  // about the TCP
  for (int n = 0; n < 20; ++n) {
    k.update(random_configuration(rng));
    const CompensatedWrench r = c.compute(sensor.read(k.flange(), k.tool(), force, moment), k.frames());
    const Eigen::Vector3d about_flange = moment + (k.tool().origin - k.flange().origin).cross(force);
    EXPECT_LT((r.wrench.force - force).norm(), kTolerance);
    EXPECT_LT((r.wrench.torque - about_flange).norm(), kTolerance);
  }
}

TEST(WrenchCompensator, TareWaitsForAValidSampleAndSettingsAreChecked) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  WrenchCompensator c;
  ASSERT_EQ(c.configure(settings(2.0)), WrenchCompensationConfigStatus::kOk);
  c.request_tare();
  Wrench raw = sensor.read(k.flange(), k.tool());
  raw.valid = false;
  EXPECT_EQ(c.compute(raw, k.frames()).status, WrenchCompensationStatus::kInvalid);
  EXPECT_FALSE(c.compute(raw, k.frames()).wrench.valid);
  raw.valid = true;
  raw.force.x() = std::numeric_limits<double>::quiet_NaN();
  const CompensatedWrench bad = c.compute(raw, k.frames());
  EXPECT_EQ(bad.status, WrenchCompensationStatus::kNotFinite);
  EXPECT_FALSE(bad.wrench.valid);
  EXPECT_TRUE(bad.wrench.force.isZero(0.0));
  EXPECT_TRUE(c.tare_pending());
  EXPECT_EQ(c.compute(sensor.read(k.flange(), k.tool()), k.frames()).status, WrenchCompensationStatus::kTared);
  EXPECT_FALSE(c.tare_pending());
  EXPECT_EQ(c.compute(sensor.read(k.flange(), k.tool()), k.frames()).status, WrenchCompensationStatus::kOk);

  WrenchCompensationSettings s = settings(-1.0);
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadMass);
  s = settings(std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadMass);
  s = settings(1.0);
  s.payload.center_of_mass.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadCenterOfMass);
  s = settings(1.0);
  s.sensor_in_flange.rotation(0, 1) += 1e-6;
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadSensorFrame);
  s = settings(1.0);
  s.sensor_in_flange.rotation.col(2) *= -1.0;  // a reflection
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadSensorFrame);
  s = settings(1.0);
  s.gravity.z() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(c.configure(s), WrenchCompensationConfigStatus::kBadGravity);
  EXPECT_EQ(c.settings().payload.mass, 2.0) << "a refused configuration keeps the last good one";
  for (int i = 0; i <= static_cast<int>(WrenchCompensationConfigStatus::kBadGravity); ++i)
    EXPECT_STRNE(to_string(static_cast<WrenchCompensationConfigStatus>(i)), "unknown");
  for (int i = 0; i <= static_cast<int>(WrenchCompensationStatus::kNotFinite); ++i)
    EXPECT_STRNE(to_string(static_cast<WrenchCompensationStatus>(i)), "unknown");
}

// Two arms with their bases; the whole cell (both bases and gravity) moved by a rigid
// transform T: every frame becomes T times the old one, the Jacobians turn with T's
// rotation, the distances between the arms' capsules stay, and the compensated wrench
// turns with T (the payload's weight is removed with the moved gravity).
namespace ex = expr;
using Iiwa = ex::JointGroup<0, 7>;
using Lwr = ex::JointGroup<1, 7>;
using Context = ex::EvalContext<ex::VariableSpace<Iiwa, Lwr>>;

Context cell(const Frame& move) {
  Context ctx;
  Frame lwr_base;
  lwr_base.origin = Eigen::Vector3d(0.0, -0.9, 0.0);
  EXPECT_EQ(ctx.set_chain<Iiwa>(robots::kKukaIiwa14), ChainStatus::kOk);
  EXPECT_EQ(ctx.set_chain<Lwr>(robots::kKukaLwr4), ChainStatus::kOk);
  EXPECT_EQ(ctx.set_base<Iiwa>(move), ChainStatus::kOk);
  EXPECT_EQ(ctx.set_base<Lwr>(move * lwr_base), ChainStatus::kOk);
  EXPECT_EQ(ctx.set_tool<Iiwa>(tool_frame()), ChainStatus::kOk);
  EXPECT_EQ(ctx.set_tool<Lwr>(tool_frame()), ChainStatus::kOk);
  return ctx;
}

TEST(WrenchCompensator, MovingTheWholeCellMovesEverythingConsistently) {
  const Frame move = make_frame(Eigen::Vector3d(0.4, -1.1, 0.7), Eigen::Vector3d(1.5, -2.0, 0.8));
  Context a = cell(Frame::identity());
  Context b = cell(move);
  const auto distances = [](const Context& ctx) {
    const auto d1 = geometry::capsule_distance(ex::origin(ex::link_frame<Iiwa>(5)), ex::origin(ex::tool<Iiwa>()), 0.05,
                                               ex::origin(ex::link_frame<Lwr>(5)), ex::origin(ex::tool<Lwr>()), 0.05);
    const auto d2 = geometry::capsule_distance(ex::origin(ex::link_frame<Iiwa>(3)), ex::origin(ex::link_frame<Iiwa>(5)),
                                               0.07, ex::origin(ex::link_frame<Lwr>(3)), ex::origin(ex::tool<Lwr>()), 0.05);
    return Eigen::Vector2d(d1.eval(ctx).value, d2.eval(ctx).value);
  };
  WrenchCompensator ca;
  WrenchCompensator cb;
  ASSERT_EQ(ca.configure(settings(2.0)), WrenchCompensationConfigStatus::kOk);
  WrenchCompensationSettings moved = settings(2.0);
  moved.gravity = move.rotation * moved.gravity;
  ASSERT_EQ(cb.configure(moved), WrenchCompensationConfigStatus::kOk);
  SimulatedSensor sensor;
  sensor.bias.setZero();
  SimulatedSensor moved_sensor = sensor;
  moved_sensor.gravity = moved.gravity;
  const Eigen::Vector3d push(5.0, -3.0, 8.0);  // N, in the unmoved cell's axes
  std::mt19937_64 rng(1605);
  for (int n = 0; n < 50; ++n) {
    const Vector7 qi = random_configuration(rng);
    const Vector7 ql = random_configuration(rng);
    a.set_values<Iiwa>(qi);
    b.set_values<Iiwa>(qi);
    a.set_values<Lwr>(ql);
    b.set_values<Lwr>(ql);
    EXPECT_LT((distances(a) - distances(b)).cwiseAbs().maxCoeff(), 1e-12);
    for (int j = 0; j < 7; ++j) {
      const Frame expected = move * a.kinematics<Lwr>().link_frame(j);
      EXPECT_LT((b.kinematics<Lwr>().link_frame(j).origin - expected.origin).norm(), 1e-12);
      EXPECT_LT((b.kinematics<Lwr>().link_frame(j).rotation - expected.rotation).norm(), 1e-12);
    }
    const Frame tool = move * a.kinematics<Iiwa>().tool();
    EXPECT_LT((b.kinematics<Iiwa>().tool().origin - tool.origin).norm(), 1e-12);
    EXPECT_LT((b.kinematics<Iiwa>().tool().rotation - tool.rotation).norm(), 1e-12);
    Eigen::Matrix<double, 6, 6> turn = Eigen::Matrix<double, 6, 6>::Zero();
    turn.topLeftCorner<3, 3>() = move.rotation;
    turn.bottomRightCorner<3, 3>() = move.rotation;
    EXPECT_LT((b.kinematics<Iiwa>().tool_jacobian() - turn * a.kinematics<Iiwa>().tool_jacobian()).norm(), 1e-12);
    EXPECT_LT((b.kinematics<Lwr>().flange_jacobian() - turn * a.kinematics<Lwr>().flange_jacobian()).norm(), 1e-12);

    const auto& fa = a.kinematics<Iiwa>();
    const auto& fb = b.kinematics<Iiwa>();
    const CompensatedWrench wa = ca.compute(sensor.read(fa.flange(), fa.tool(), push), fa);
    const CompensatedWrench wb = cb.compute(moved_sensor.read(fb.flange(), fb.tool(), move.rotation * push), fb);
    EXPECT_LT((wa.wrench.force - push).norm(), kTolerance);
    EXPECT_LT((wb.wrench.force - move.rotation * wa.wrench.force).norm(), kTolerance);
    EXPECT_LT((wb.wrench.torque - move.rotation * wa.wrench.torque).norm(), kTolerance);
  }
}

TEST(WrenchCompensator, NoHeapInTheCycle) {
  ChainKinematics<7> k = iiwa();
  SimulatedSensor sensor;
  std::mt19937_64 rng(1606);
  WrenchCompensator c;
  ASSERT_EQ(c.configure(settings(2.0)), WrenchCompensationConfigStatus::kOk);
  double sum = 0.0;
  {
    test::CountingScope scope;
    for (int n = 0; n < 5000; ++n) {
      const Vector7 q = Vector7::Constant(0.0003 * n);
      k.update(q);
      if (n % 1000 == 0) c.request_tare();
      Wrench raw = sensor.read(k.flange(), k.tool());
      if (n % 97 == 0) raw.torque.y() = std::numeric_limits<double>::quiet_NaN();
      sum += c.compute(raw, k.frames()).wrench.force.z();
    }
    EXPECT_EQ(scope.allocations(), 0u);
  }
  EXPECT_TRUE(std::isfinite(sum));
  test::CountingScope control;
  auto* p = new int(4);
  test::escape(p);
  delete p;
  EXPECT_GT(control.allocations(), 0u) << "the counter does not count in this binary";
}

}  // namespace
}  // namespace concerto
