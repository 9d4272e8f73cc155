// PressAndHold (Type II): a user-defined skill, written to concerto's skill protocol
// (include/concerto/skill/README.md): press the tool along an axis to a force, hold it there.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "concerto/expr.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/task/position_constraint.hpp"
#include "concerto/task/velocity_constraint.hpp"

namespace press_and_hold {

namespace expr = concerto::expr;
namespace task = concerto::task;

struct PressAndHoldParameters {
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitZ();  // pressing direction n, cell coordinates (unit)
  double force = 15.0;        // F_d, N: the contact force to press with and hold
  double force_gain = 0.004;  // k_f, (m/s)/N: also the free-space approach speed k_f F_d
  double tolerance = 0.5;     // N: |F - F_d| within it counts as held
  double hold_time = 1.0;     // s the force must stay within the tolerance
  double task_gain = 4.0;     // K of the lateral and orientation rows, 1/s
  int level = 1;
};

// Rows (6, all task rows, weight w_t), with p the TCP origin (concerto::expr::tool<G>()),
// e1, e2 completing n and F the wrench's force on the robot at the TCP (input slot
// kWrenchSlot, base coordinates), so F_c = -n'F is the contact force:
//   lateral (2):      [e1'; e2'] p -> [e1'; e2'] p0 with gain K (p0: the TCP at activation);
//   orientation (3):  R_tcp -> R0 with gain K;
//   force (1):        n' v = k_f (F_d - F_c), written as the desired F_d + n'F times gain k_f:
//                     in free space the tool moves along n at k_f F_d; against a surface of
//                     stiffness k the force error decays at rate k k_f.
// Type II: it ends on an event (the force held for hold_time), which nothing can command;
// its progress is an estimate, the time held over hold_time; no progress rows.
template <class G, int kWrenchSlot>
class PressAndHold {
  static_assert(G::kIsRobot, "PressAndHold presses with the tool of a JointGroup");

  [[nodiscard]] static auto along(const Eigen::Vector3d& direction) noexcept {
    return expr::dot(expr::constant(direction), expr::origin(expr::tool<G>()));
  }
  [[nodiscard]] static auto make_lateral(const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                         const Eigen::Vector3d& p0) noexcept {
    return task::position_constraint(expr::stack(along(e1), along(e2)),
                                     expr::constant(Eigen::Vector2d(e1.dot(p0), e2.dot(p0))), 1.0);
  }
  [[nodiscard]] static auto make_orientation(const Eigen::Matrix3d& r0) noexcept {
    return task::position_constraint(expr::rotation(expr::tool<G>()), expr::constant_rotation(r0), 1.0);
  }
  // F_d - F_c = F_d + n'F, N.
  [[nodiscard]] static auto make_force_error(const Eigen::Vector3d& n, double f_d) noexcept {
    return expr::constant(f_d) + expr::dot(expr::constant(n), expr::input<expr::Vector3, kWrenchSlot>());
  }
  [[nodiscard]] static auto make_force(const Eigen::Vector3d& n, double f_d) noexcept {
    return task::velocity_constraint(along(n), make_force_error(n, f_d));
  }
  using Lateral = decltype(make_lateral(Eigen::Vector3d(), Eigen::Vector3d(), Eigen::Vector3d()));
  using Orientation = decltype(make_orientation(Eigen::Matrix3d()));
  using Force = decltype(make_force(Eigen::Vector3d(), 0.0));
  using ForceError = decltype(make_force_error(Eigen::Vector3d(), 0.0));

 public:
  static constexpr concerto::skill::SkillType kType = concerto::skill::SkillType::kII;
  // Everything it evaluates: the rows, and the force error its step() reads (an input).
  using Operands = expr::Operands<Lateral, Orientation, Force, ForceError>;
  static constexpr int kRows = Lateral::kRows + Orientation::kRows + Force::kRows;  // 6

  PressAndHoldParameters parameters{};
  concerto::skill::SkillWeights weights{};

  // From the measured pose: the TCP's lateral position and orientation stay as they are.
  template <class Context>
  void activate(Context& ctx) noexcept {
    const concerto::Frame start = ctx.template kinematics<G>().tool();
    n_ = parameters.axis.normalized();
    const Eigen::Vector3d helper = std::abs(n_.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = n_.cross(helper).normalized();
    lateral_ = make_lateral(e1, n_.cross(e1), start.origin);
    orientation_ = make_orientation(start.rotation);
    force_ = make_force(n_, parameters.force);
    force_error_ = make_force_error(n_, parameters.force);
    held_ = 0.0;
    estimate_ = 0.0;
    rate_ = 0.0;
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, concerto::skill::SkillWeights factors) noexcept {
    const double w = factors.task * weights.task;
    lateral_.gain = orientation_.gain = parameters.task_gain;
    force_.gain.setConstant(parameters.force_gain);
    lateral_.level = orientation_.level = force_.level = parameters.level;
    return lateral_.write(ctx, writer, w) && orientation_.write(ctx, writer, w) && force_.write(ctx, writer, w);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context&, Writer&, concerto::skill::SkillWeights) noexcept {
    return true;  // Type II: its progress is never controlled
  }
  // After the solve: the time held grows while the force is within the tolerance and starts
  // over when it leaves it.
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    error_ = force_error_.eval(ctx).value;
    held_ = std::abs(error_) <= parameters.tolerance ? held_ + dt : 0.0;
    const double previous = estimate_;
    estimate_ = parameters.hold_time > 0.0 ? std::min(1.0, held_ / parameters.hold_time) : 1.0;
    rate_ = dt > 0.0 ? (estimate_ - previous) / dt : 0.0;
  }

  [[nodiscard]] double progress() const noexcept { return estimate_; }
  [[nodiscard]] double progress_rate() const noexcept { return rate_; }
  // While it holds the estimate grows at 1 / hold_time; before, it has no nominal rate.
  [[nodiscard]] double nominal_progress_rate() const noexcept {
    return held_ > 0.0 && held_ < parameters.hold_time ? 1.0 / parameters.hold_time : 0.0;
  }
  [[nodiscard]] bool done() const noexcept { return held_ >= parameters.hold_time - 1e-9; }
  [[nodiscard]] double force_error() const noexcept { return error_; }  // F_d - F_c at the last step, N
  [[nodiscard]] double time_held() const noexcept { return held_; }     // s

 private:
  Eigen::Vector3d n_ = -Eigen::Vector3d::UnitZ();
  Lateral lateral_ = make_lateral(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero());
  Orientation orientation_ = make_orientation(Eigen::Matrix3d::Identity());
  Force force_ = make_force(-Eigen::Vector3d::UnitZ(), 0.0);
  ForceError force_error_ = make_force_error(-Eigen::Vector3d::UnitZ(), 0.0);
  double held_ = 0.0;
  double error_ = 0.0;
  double estimate_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace press_and_hold
