// The skills' control point with a tool set: by default each skill moves and holds the TCP
// (targets, start poses, twists and depths are the TCP's); configured to the flange it
// moves the flange, as the paper's cell specifies its tasks. The tool: 0.15 m along flange
// z, 0.02 m along flange x, turned 0.5 rad about an oblique axis, so that the TCP and the
// flange move differently under any rotation.
#include <cmath>

#include <gtest/gtest.h>

#include "concerto/skill/admittance.hpp"
#include "concerto/skill/cartesian_motion.hpp"
#include "concerto/skill/force_insertion.hpp"
#include "concerto/skill/guarded_motion.hpp"
#include "concerto/skill/parallel.hpp"
#include "skill_simulation.hpp"

namespace concerto::test {
namespace {

using Motion = skill::CartesianMotion<SimArm, SimChi>;
using Push = skill::Admittance<SimArm, kWrenchSlot>;
using Guarded = skill::GuardedMotion<SimArm, kWrenchSlot>;
using Insertion = skill::ForceInsertion<SimArm, kWrenchSlot>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

Frame test_tool() {
  Frame tool;
  tool.origin = Eigen::Vector3d(0.02, 0.0, 0.15);
  tool.rotation = Eigen::AngleAxisd(0.5, Eigen::Vector3d(1.0, 1.0, 0.0).normalized()).toRotationMatrix();
  return tool;
}

// The simple simulation with the tool on the iiwa.
struct ToolSimulation : SkillSimulation {
  ToolSimulation() { configured = configured && ctx.set_tool<SimArm>(test_tool()) == ChainStatus::kOk; }
  [[nodiscard]] const Frame& tcp() const { return ctx.kinematics<SimArm>().tool(); }
  [[nodiscard]] const Frame& flange() const { return ctx.kinematics<SimArm>().flange(); }
};

Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(r).normalized());
  return aa.angle() * aa.axis();
}

// A target 0.12 m and 0.3 rad from `start` (cell coordinates).
Frame moved(const Frame& start) {
  Frame target;
  target.origin = start.origin + Eigen::Vector3d(0.08, -0.06, 0.05);
  target.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, -1, 2).normalized()).toRotationMatrix() * start.rotation;
  return target;
}

// Runs the motion to its end plus 1 s (the task rows' error decays as exp(-K t), K = 4 1/s,
// after the profile): the tolerances are the library's Cartesian motion test's.
template <class Point>
void expect_reaches(ToolSimulation& sim, Motion& m, Point&& point) {
  m.parameters.limits = {0.1, 0.5, 0.5, 1.0};
  m.activate(sim.ctx);
  const int cycles = static_cast<int>((m.profile().duration() + 1.0) / sim.dt);
  for (int k = 0; k < cycles; ++k) ASSERT_TRUE(sim.cycle(m)) << k;
  EXPECT_TRUE(m.done());
  const Frame& end = point(sim);
  EXPECT_LE((end.origin - m.parameters.target.origin).norm(), 1e-4);
  EXPECT_LE(rotation_vector(m.parameters.target.rotation * end.rotation.transpose()).norm(), 1e-3);
}

TEST(ControlPoint, CartesianMotionTakesTheTcpToItsTarget) {
  ToolSimulation sim;
  ASSERT_TRUE(sim.configured);
  Motion m;  // the TCP by default
  m.parameters.target = moved(sim.tcp());
  expect_reaches(sim, m, [](const ToolSimulation& s) -> const Frame& { return s.tcp(); });
  // The path is the TCP's: the flange ended where the tool puts it, not at the target.
  EXPECT_GT((sim.flange().origin - m.parameters.target.origin).norm(), 0.1);
}

// Admittance: the TCP's twist is [a_lin F; a_ang tau] for the wrench about the TCP. A pure
// rotation about the flange would move the TCP by omega x (p_tcp - p_flange), 3.7 mm/s
// here, far above the 1e-6 m/s tolerance (the second-order term of one cycle's finite
// difference, |omega|^2 |r| dt / 2, is below 1e-9 m/s).
struct TwistRun {
  Eigen::Vector3d tcp_velocity = Eigen::Vector3d::Zero();     // m/s, over the last cycle
  Eigen::Vector3d flange_velocity = Eigen::Vector3d::Zero();  // m/s
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // rad/s
};
const Eigen::Vector3d kPushForce(2.0, 0.0, -1.0);   // N, cell coordinates
const Eigen::Vector3d kPushTorque(0.0, 0.4, 0.3);   // N m
constexpr double kLinearGain = 0.0025;              // (m/s)/N
constexpr double kAngularGain = 0.05;               // (rad/s)/(N m)

TwistRun run_admittance(Push& push) {
  ToolSimulation sim;
  EXPECT_TRUE(sim.configured);
  push.parameters.linear_gain = kLinearGain;
  push.parameters.angular_gain = kAngularGain;
  push.activate(sim.ctx);
  Vector6 w;
  w << kPushForce, kPushTorque;
  sim.set_wrench(w);
  TwistRun r;
  // 0.3 s: the joints reach the twist's velocity (10 rad/s^2 from rest: a few ms).
  for (int k = 0; k < 300; ++k) {
    const Frame tcp = sim.tcp();
    const Frame flange = sim.flange();
    EXPECT_TRUE(sim.cycle(push)) << k;
    r.tcp_velocity = (sim.tcp().origin - tcp.origin) / sim.dt;
    r.flange_velocity = (sim.flange().origin - flange.origin) / sim.dt;
    r.angular_velocity = rotation_vector(sim.tcp().rotation * tcp.rotation.transpose()) / sim.dt;
  }
  return r;
}

TEST(ControlPoint, AdmittanceCompliesAboutTheTcp) {
  Push push;  // the TCP by default
  const TwistRun r = run_admittance(push);
  EXPECT_LE((r.tcp_velocity - kLinearGain * kPushForce).norm(), 1e-6);
  EXPECT_LE((r.angular_velocity - kAngularGain * kPushTorque).norm(), 1e-6);
  EXPECT_GT((r.flange_velocity - kLinearGain * kPushForce).norm(), 1e-3);  // the flange swings about the TCP
}

TEST(ControlPoint, CartesianMotionOnTheFlangeTakesTheFlangeToItsTarget) {
  ToolSimulation sim;
  ASSERT_TRUE(sim.configured);
  Motion m;
  m.parameters.control_point = skill::ControlPoint::kFlange;
  m.parameters.target = moved(sim.flange());
  expect_reaches(sim, m, [](const ToolSimulation& s) -> const Frame& { return s.flange(); });
  EXPECT_EQ(m.control_point(), skill::ControlPoint::kFlange);
  EXPECT_GT((sim.tcp().origin - m.parameters.target.origin).norm(), 0.1);
}

TEST(ControlPoint, AdmittanceOnTheFlangeCompliesAboutTheFlange) {
  Push push;
  push.parameters.control_point = skill::ControlPoint::kFlange;
  const TwistRun r = run_admittance(push);
  EXPECT_LE((r.flange_velocity - kLinearGain * kPushForce).norm(), 1e-6);
  EXPECT_LE((r.angular_velocity - kAngularGain * kPushTorque).norm(), 1e-6);
  EXPECT_GT((r.tcp_velocity - kLinearGain * kPushForce).norm(), 1e-3);
}

// GuardedMotion: the control point travels along the direction at the speed, its
// orientation held, and stops on contact with a surface 3 cm ahead of it (10 kN/m, 10 N
// threshold: the numbers of guarded_motion_test.cpp, so the contact comes at 1.55 s).
struct GuardedRun {
  double mean_speed = 0.0;      // along n over [0.5 s, 1 s], m/s
  double worst_lateral = 0.0;   // |(I - n n')(p - p0)|, m
  double worst_turn = 0.0;      // rad from the start orientation
  double event_time = -1.0;     // s
};
const Eigen::Vector3d kDown(0.0, 0.0, -1.0);
// From rest the joints' acceleration bounds (10 rad/s^2) hold the rows back for the first
// cycles: the joints need about v / (L a_max) to reach the rates of a point speed v at a
// lever L of about 0.5 m, travelling v^2 / (L a_max) meanwhile; the hard bounds share that
// lag among all six task rows, so the lateral and angular errors of the start stay below it
// (in m, and in rad over L).
constexpr double kLever = 0.5;           // m
constexpr double kJointAcceleration = 10.0;  // rad/s^2, SkillSimulation's limits
constexpr double start_lag(double speed) { return speed * speed / (kLever * kJointAcceleration); }

GuardedRun run_guarded(skill::ControlPoint point) {
  ToolSimulation sim;
  EXPECT_TRUE(sim.configured);
  const auto pose = [&]() -> const Frame& { return point == skill::ControlPoint::kTcp ? sim.tcp() : sim.flange(); };
  const Frame start = pose();
  Guarded g;
  g.parameters.control_point = point;
  g.parameters.direction = kDown;
  g.parameters.speed = 0.02;
  g.parameters.force_threshold = 10.0;
  g.parameters.expected_distance = 0.03;
  g.activate(sim.ctx);
  GuardedRun r;
  double depth_at_half = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double depth = kDown.dot(pose().origin - start.origin);
    Vector6 w = Vector6::Zero();
    w.head<3>() = -1e4 * std::max(depth - 0.03, 0.0) * kDown;  // the surface pushes back
    sim.set_wrench(w);
    EXPECT_TRUE(sim.cycle(g)) << k;
    const Eigen::Vector3d moved_by = pose().origin - start.origin;
    if (k + 1 == 500) depth_at_half = kDown.dot(moved_by);
    if (k + 1 == 1000) r.mean_speed = (kDown.dot(moved_by) - depth_at_half) / 0.5;
    r.worst_lateral = std::max(r.worst_lateral, (moved_by - kDown.dot(moved_by) * kDown).norm());
    r.worst_turn = std::max(r.worst_turn, rotation_vector(pose().rotation * start.rotation.transpose()).norm());
    if (g.contact_event()) r.event_time = sim.ctx.time();
  }
  return r;
}

void expect_guarded(const GuardedRun& r) {
  // The target's rate is fed forward: after the few cycles of acceleration from rest, whose
  // lag decays as exp(-K t), the point moves at the speed (1 %), straight, without turning.
  EXPECT_NEAR(r.mean_speed, 0.02, 0.01 * 0.02);
  EXPECT_LE(r.worst_lateral, start_lag(0.02));
  EXPECT_LE(r.worst_turn, start_lag(0.02) / kLever);
  EXPECT_NEAR(r.event_time, 1.55, 0.005);
}

TEST(ControlPoint, GuardedMotionMovesTheTcp) { expect_guarded(run_guarded(skill::ControlPoint::kTcp)); }
TEST(ControlPoint, GuardedMotionOnTheFlangeMovesTheFlange) {
  expect_guarded(run_guarded(skill::ControlPoint::kFlange));
}

// A guarded motion and an admittance on one control point, equal weights, a pure torque
// about that point: the rows ask the same linear velocity of that point twice (the
// guarded target's, the admittance's zero), so it keeps to its line exactly while the
// orientation settles at e_R = a_ang tau / K between the two rows' demands (6 mrad); the
// other point swings off the line by about e_R |tool| (0.9 mm). The line is kept within the
// start's lag (start_lag(0.02 m/s) = 0.08 mm).
struct TurnedRun {
  double tcp_lateral = 0.0;     // m, largest
  double flange_lateral = 0.0;  // m, largest
};
TurnedRun run_turned_guarded(skill::ControlPoint point) {
  ToolSimulation sim;
  EXPECT_TRUE(sim.configured);
  auto both = skill::parallel(Guarded{}, Push{});
  both.first.parameters.control_point = both.second.parameters.control_point = point;
  both.first.parameters.direction = kDown;
  both.first.parameters.force_threshold = 1e9;  // no contact
  both.second.parameters.angular_gain = kAngularGain;
  const Frame tcp0 = sim.tcp();
  const Frame flange0 = sim.flange();
  both.activate(sim.ctx);
  Vector6 w = Vector6::Zero();
  w.tail<3>() = Eigen::Vector3d(0.5, 0.0, 0.0);  // N m about the control point
  sim.set_wrench(w);
  TurnedRun r;
  const auto lateral = [](const Eigen::Vector3d& d) { return (d - kDown.dot(d) * kDown).norm(); };
  for (int k = 0; k < 1500; ++k) {
    EXPECT_TRUE(sim.cycle(both)) << k;
    r.tcp_lateral = std::max(r.tcp_lateral, lateral(sim.tcp().origin - tcp0.origin));
    r.flange_lateral = std::max(r.flange_lateral, lateral(sim.flange().origin - flange0.origin));
  }
  return r;
}

TEST(ControlPoint, GuardedMotionKeepsTheTcpOnItsLineWhileAPushTurnsIt) {
  const TurnedRun r = run_turned_guarded(skill::ControlPoint::kTcp);
  EXPECT_LE(r.tcp_lateral, start_lag(0.02));
  EXPECT_GT(r.flange_lateral, 0.5e-3);
}
TEST(ControlPoint, GuardedMotionOnTheFlangeKeepsTheFlangeOnItsLine) {
  const TurnedRun r = run_turned_guarded(skill::ControlPoint::kFlange);
  EXPECT_LE(r.flange_lateral, start_lag(0.02));
  EXPECT_GT(r.tcp_lateral, 0.5e-3);
}

// ForceInsertion in free space (no wrench): the control point's depth rate is the row
// balance (w_f k_f F_d + w_p v_nom) / (w_f + w_p) = (10 0.005 15 + 0.01) / 11 = 0.0691 m/s
// (weights 1, force weight 10), s is its depth over the insertion depth, the lateral axes
// and the orientation hold.
struct InsertionRun {
  double speed = 0.0;           // along n at 0.2 s, m/s
  double worst_progress_gap = 0.0;  // |s - n'(p - p0) / depth|
  double worst_lateral = 0.0;   // m
};
InsertionRun run_insertion(skill::ControlPoint point) {
  ToolSimulation sim;
  EXPECT_TRUE(sim.configured);
  const auto pose = [&]() -> const Frame& { return point == skill::ControlPoint::kTcp ? sim.tcp() : sim.flange(); };
  const Eigen::Vector3d p0 = pose().origin;
  Insertion ins;
  ins.parameters.control_point = point;
  ins.parameters.axis = kDown;
  ins.parameters.depth = 0.02;
  ins.activate(sim.ctx);
  sim.set_wrench(Vector6::Zero());
  InsertionRun r;
  double previous = 0.0;
  for (int k = 0; k < 250; ++k) {
    EXPECT_TRUE(sim.cycle(ins)) << k;
    const Eigen::Vector3d d = pose().origin - p0;
    if (k + 1 == 200) r.speed = (kDown.dot(d) - previous) / sim.dt;
    previous = kDown.dot(d);
    r.worst_progress_gap = std::max(r.worst_progress_gap, std::abs(ins.progress() - previous / 0.02));
    r.worst_lateral = std::max(r.worst_lateral, (d - previous * kDown).norm());
  }
  return r;
}

void expect_insertion(const InsertionRun& r) {
  // The depth rate is commanded directly (no position feedback along n): once the joints
  // have accelerated (10 rad/s^2, about 10 ms) it holds to the solver's precision; the
  // tolerance is the one-cycle finite difference's, as for the admittance.
  const double speed = (10.0 * 0.005 * 15.0 + 0.01) / 11.0;
  EXPECT_NEAR(r.speed, speed, 1e-6);
  EXPECT_LE(r.worst_progress_gap, 1e-12);
  EXPECT_LE(r.worst_lateral, start_lag(speed));
}

TEST(ControlPoint, ForceInsertionInsertsTheTcp) { expect_insertion(run_insertion(skill::ControlPoint::kTcp)); }
TEST(ControlPoint, ForceInsertionOnTheFlangeInsertsTheFlange) {
  expect_insertion(run_insertion(skill::ControlPoint::kFlange));
}

}  // namespace
}  // namespace concerto::test
