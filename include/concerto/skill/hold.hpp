// Hold: keep a robot's joints where they were at activation (Type III, no progress), e.g.
// while a gripper closes or the other arm works.
#pragma once

#include <Eigen/Core>

#include "concerto/expr.hpp"
#include "concerto/skill/reactive_skill.hpp"

namespace concerto::skill {

struct HoldParameters {
  double gain = 4.0;  // K, 1/s
  int level = 1;
};

// Task rows (one per joint, weight w_t): qdot_j = K (q_hold_j - q_j).
template <class G>
class Hold : public ReactiveSkill {
  static_assert(G::kIsRobot, "concerto: Hold keeps the joints of a JointGroup");
  static constexpr int kDof = G::size;
  using Vector = Eigen::Matrix<double, kDof, 1>;

 public:
  using Operands = expr::Operands<>;  // its rows are the joint columns themselves, no expression
  static constexpr int kRows = kDof;

  HoldParameters parameters{};

  template <class Context>
  void activate(Context& ctx) noexcept {
    for (int j = 0; j < kDof; ++j) hold_[j] = ctx.template values<G>()[j];
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const int first = writer.template claim<kDof>(parameters.level, factors.task * weights.task);
    if (first < 0) return false;
    expr::Result<expr::Vector<kDof>, expr::Columns<typename G::BlockType>> rows;
    rows.jacobian.setIdentity();
    for (int j = 0; j < kDof; ++j) error_[j] = hold_[j] - ctx.template values<G>()[j];
    rows.value = error_;
    writer.add_jacobian(first, rows, 1.0);
    for (int j = 0; j < kDof; ++j) writer.set_bounds(first + j, parameters.gain * error_[j], parameters.gain * error_[j]);
    return true;
  }
  [[nodiscard]] const Vector& error() const noexcept { return error_; }  // q_hold - q, rad

 private:
  Vector hold_ = Vector::Zero();
  Vector error_ = Vector::Zero();
};

}  // namespace concerto::skill
