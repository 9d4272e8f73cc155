// JointMotion (Type I): all joints of a robot from their positions at activation to a goal
// along a straight line in joint space, synchronized by one trapezoidal profile in chi.
#pragma once

#include <Eigen/Core>

#include "concerto/expr.hpp"
#include "concerto/skill/profiled_motion.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/skill/synchronized_joint_profile.hpp"

namespace concerto::skill {

template <int kDof>
struct JointMotionParameters {
  using Vector = Eigen::Matrix<double, kDof, 1>;
  Vector goal = Vector::Zero();                     // rad
  Vector velocity_max = Vector::Constant(0.5);      // rad/s, each joint's own
  Vector acceleration_max = Vector::Constant(1.0);  // rad/s^2
  double task_gain = 4.0;                           // K, 1/s
  int level = 1;
};

// Feature variable chi in [0, 1] (group F) parametrizes q(chi) = q0 + chi d, d = goal - q0.
// Task rows (kDof, weight w_t): qdot_j - d_j chidot = K (q0_j + chi d_j - q_j). Progress:
// ProfiledProgress scaled by |d| (rad), the profile of SynchronizedJointProfile (the
// slowest joint sets the duration, every joint within its own limits). s = chi.
template <class G, class F>
class JointMotion : public ProfiledMotion<JointMotion<G, F>, F> {
  static_assert(G::kIsRobot, "concerto: JointMotion moves the joints of a JointGroup");
  static constexpr int kDof = G::size;
  using Vector = Eigen::Matrix<double, kDof, 1>;
  using Cols = expr::Union<expr::Columns<typename G::BlockType>, expr::Columns<typename F::BlockType>>;
  using Rows = expr::Result<expr::Vector<kDof>, Cols>;

 public:
  using Operands = expr::Operands<>;  // its rows are the joint and chi columns themselves, no expression
  static constexpr int kRows = kDof + 1;

  JointMotionParameters<kDof> parameters{};

  template <class Context>
  void activate(Context& ctx) noexcept {
    Vector start;
    for (int j = 0; j < kDof; ++j) start[j] = ctx.template values<G>()[j];
    profile_ = SynchronizedJointProfile<kDof>(start, parameters.goal, parameters.velocity_max,
                                              parameters.acceleration_max);
    this->progress_.start(profile_.chi_profile(), profile_.displacement().norm());
    ctx.template set_values<F>(Eigen::Matrix<double, 1, 1>::Zero().eval());
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    this->progress_.bound_rate(writer, ctx.cycle_time());
    const int first = writer.template claim<kDof>(parameters.level, factors.task * this->weights.task);
    if (first < 0) return false;
    const Vector on_path = profile_.position_at(ctx.template values<F>()[0]);
    Rows rows;
    rows.jacobian.setZero();
    constexpr int kJoints = Cols::offset_of(G::id);
    constexpr int kChi = Cols::offset_of(F::id);
    for (int j = 0; j < kDof; ++j) {
      error_[j] = on_path[j] - ctx.template values<G>()[j];
      rows.jacobian(j, kJoints + j) = 1.0;
      rows.jacobian(j, kChi) = -profile_.displacement()[j];
    }
    rows.value = error_;
    writer.add_jacobian(first, rows, 1.0);
    for (int j = 0; j < kDof; ++j) writer.set_bounds(first + j, parameters.task_gain * error_[j], parameters.task_gain * error_[j]);
    return true;
  }
  [[nodiscard]] const SynchronizedJointProfile<kDof>& profile() const noexcept { return profile_; }
  [[nodiscard]] const Vector& path_error() const noexcept { return error_; }  // q(chi) - q, rad

 private:
  Vector error_ = Vector::Zero();
  SynchronizedJointProfile<kDof> profile_{};
};

}  // namespace concerto::skill
