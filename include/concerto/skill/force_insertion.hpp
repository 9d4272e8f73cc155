// ForceInsertion (Type I): task-frame-formalism insertion of the control point (TCP or
// flange) along an axis: a velocity-level force row presses with a desired force, position
// control holds the other axes, and a progress row at a nominal speed, weighted below the
// force row, drives the depth.
#pragma once

#include <utility>

#include "concerto/expr.hpp"
#include "concerto/skill/control_point.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/task/position_constraint.hpp"
#include "concerto/task/velocity_constraint.hpp"

namespace concerto::skill {

struct ForceInsertionParameters {
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitZ();  // insertion direction n, base coordinates (unit)
  double depth = 0.02;           // m to insert from the pose at activation
  double desired_force = 15.0;   // F_d, N: the contact force to press with
  double force_gain = 0.005;     // k_f, (m/s)/N
  double nominal_speed = 0.01;   // m/s of the progress row
  double force_weight = 10.0;    // the force row's weight over w_t (the progress row has w_p)
  double task_gain = 4.0;        // K of the lateral and orientation rows, 1/s
  int level = 1;
  // The point that is inserted, whose depth is s: the TCP (the flange while no tool is set),
  // or the flange.
  ControlPoint control_point = ControlPoint::kTcp;
};

// Rows (7): with p the control point's origin (parameters.control_point, read on activation;
// R its rotation), n the axis, e1, e2 completing it, F the wrench's force
// on the robot (input slot kWrenchSlot, base coordinates), so -n'F is the contact force:
//   lateral (2, weight w_t):       [e1'; e2'] p -> [e1'; e2'] p0 with gain K;
//   orientation (3, weight w_t):   R -> R0 with gain K;
//   force (1, w_t force_weight):   n' v = k_f (F_d - (-n'F)) = k_f F_d + k_f n'F;
//   progress (1, weight w_p):      n' v = nominal speed.
// In free space the row balance gives n'v = (w_f k_f F_d + w_p v_nom) / (w_f + w_p); held
// by an obstacle the contact force settles at F_d + w_p v_nom / (w_f k_f).
// s = n'(p - p0) / depth, observable from q; done() at s >= 1. As a slave its progress row
// becomes n'v = depth (rate + K (target - s)).
template <class G, int kWrenchSlot>
class ForceInsertion {
  static_assert(G::kIsRobot, "concerto: ForceInsertion moves a point of a JointGroup (its TCP or flange)");

  [[nodiscard]] static auto depth_coordinate(ControlPoint point, const Eigen::Vector3d& n) noexcept {
    return expr::dot(expr::constant(n), expr::origin(control_frame<G>(point)));
  }
  [[nodiscard]] static auto make_lateral(ControlPoint point, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                         const Eigen::Vector3d& p0) noexcept {
    const auto p = expr::origin(control_frame<G>(point));
    return task::position_constraint(expr::stack(expr::dot(expr::constant(e1), p), expr::dot(expr::constant(e2), p)),
                                     expr::constant(Eigen::Vector2d(e1.dot(p0), e2.dot(p0))), 1.0);
  }
  [[nodiscard]] static auto make_orientation(ControlPoint point, const Eigen::Matrix3d& r0) noexcept {
    return task::position_constraint(expr::rotation(control_frame<G>(point)), expr::constant_rotation(r0), 1.0);
  }
  [[nodiscard]] static auto make_force(ControlPoint point, const Eigen::Vector3d& n, double k_f, double f_d) noexcept {
    return task::velocity_constraint(
        depth_coordinate(point, n),
        expr::constant(k_f * f_d) + expr::dot(expr::constant(Eigen::Vector3d(k_f * n)), expr::input<expr::Vector3, kWrenchSlot>()));
  }
  [[nodiscard]] static auto make_progress(ControlPoint point, const Eigen::Vector3d& n, double speed) noexcept {
    return task::velocity_constraint(depth_coordinate(point, n), expr::constant(speed));
  }
  using Lateral = decltype(make_lateral(ControlPoint::kTcp, std::declval<Eigen::Vector3d>(),
                                        std::declval<Eigen::Vector3d>(), std::declval<Eigen::Vector3d>()));
  using Orientation = decltype(make_orientation(ControlPoint::kTcp, std::declval<Eigen::Matrix3d>()));
  using Force = decltype(make_force(ControlPoint::kTcp, std::declval<Eigen::Vector3d>(), 0.0, 0.0));
  using Progress = decltype(make_progress(ControlPoint::kTcp, std::declval<Eigen::Vector3d>(), 0.0));

 public:
  static constexpr SkillType kType = SkillType::kI;
  using Operands = expr::Operands<Lateral, Orientation, Force, Progress>;
  static constexpr int kRows = Lateral::kRows + Orientation::kRows + Force::kRows + Progress::kRows;

  ForceInsertionParameters parameters{};
  SkillWeights weights{};

  template <class Context>
  void activate(Context& ctx) noexcept {
    point_ = parameters.control_point;
    const Frame start = control_pose(ctx.template kinematics<G>(), point_);
    n_ = parameters.axis.normalized();
    const Eigen::Vector3d helper = std::abs(n_.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d e1 = n_.cross(helper).normalized();
    const Eigen::Vector3d e2 = n_.cross(e1);
    start_depth_ = n_.dot(start.origin);
    lateral_ = make_lateral(point_, e1, e2, start.origin);
    orientation_ = make_orientation(point_, start.rotation);
    force_ = make_force(point_, n_, parameters.force_gain, parameters.desired_force);
    lateral_.gain = orientation_.gain = parameters.task_gain;
    s_ = 0.0;
    rate_ = 0.0;
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    const double w = factors.task * weights.task;
    lateral_.level = orientation_.level = force_.level = parameters.level;
    return lateral_.write(ctx, writer, w) && orientation_.write(ctx, writer, w) &&
           force_.write(ctx, writer, w * parameters.force_weight);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    return write_depth_rate_row(ctx, writer, parameters.nominal_speed, factors.progress * weights.progress);
  }
  template <class Context, class Writer>
  [[nodiscard]] bool write_progress_tracking(const Context& ctx, Writer& writer, double target, double target_rate,
                                             double gain, double weight) noexcept {
    return write_depth_rate_row(ctx, writer, parameters.depth * (target_rate + gain * (target - s_)), weight);
  }
  template <class Context>
  void step(const Context& ctx, double dt) noexcept {
    const Eigen::Vector3d& p = control_pose(ctx.template kinematics<G>(), point_).origin;
    const double s = (n_.dot(p) - start_depth_) / parameters.depth;
    rate_ = dt > 0.0 ? (s - s_) / dt : 0.0;
    s_ = s;
  }

  [[nodiscard]] double progress() const noexcept { return s_; }
  [[nodiscard]] double progress_rate() const noexcept { return rate_; }
  [[nodiscard]] double nominal_progress_rate() const noexcept { return parameters.nominal_speed / parameters.depth; }
  [[nodiscard]] bool done() const noexcept { return s_ >= 1.0; }
  // The lateral error [e1; e2] of the last write, m.
  [[nodiscard]] const Eigen::Vector2d& lateral_error() const noexcept { return lateral_.error; }
  // The point inserted since the last activation.
  [[nodiscard]] ControlPoint control_point() const noexcept { return point_; }

 private:
  template <class Context, class Writer>
  [[nodiscard]] bool write_depth_rate_row(const Context& ctx, Writer& writer, double speed, double weight) noexcept {
    Progress row = make_progress(point_, n_, speed);
    row.level = parameters.level;
    return row.write(ctx, writer, weight);
  }

  ControlPoint point_ = ControlPoint::kTcp;
  Eigen::Vector3d n_ = -Eigen::Vector3d::UnitZ();
  double start_depth_ = 0.0;  // n'p0, m
  Lateral lateral_ =
      make_lateral(point_, Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero());
  Orientation orientation_ = make_orientation(point_, Eigen::Matrix3d::Identity());
  Force force_ = make_force(point_, -Eigen::Vector3d::UnitZ(), 0.0, 0.0);
  double s_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace concerto::skill
