// CartesianMotion (Type I): the control point (TCP or flange) from its pose at activation to
// a target pose, on a straight line with the orientation by slerp, timed by a trapezoid in chi.
#pragma once

#include <utility>

#include "concerto/expr.hpp"
#include "concerto/core/so3.hpp"
#include "concerto/skill/control_point.hpp"
#include "concerto/skill/skill_type.hpp"
#include "concerto/skill/profiled_motion.hpp"
#include "concerto/task/position_constraint.hpp"

namespace concerto::skill {

struct CartesianMotionParameters {
  Frame target;  // the control point's goal pose, base coordinates (m)
  CartesianLimits limits{0.1, 0.5, 0.5, 1.0};  // m/s, m/s^2, rad/s, rad/s^2 along the path
  double task_gain = 4.0;    // K of the task rows, 1/s
  int level = 1;              // of the task and the progress rows
  // Whose pose follows the path and reaches `target`: the TCP (ChainModel::set_tool; the
  // flange while no tool is set), or the flange for targets given as flange poses.
  ControlPoint control_point = ControlPoint::kTcp;
};

// Feature variable chi in [0, 1] (group F, one entry) parametrizes the path pose
//   P(chi) = (R0 exp(chi omega), p0 + chi (p1 - p0)),  omega = log(R0' R1) (R0's coordinates).
// Task constraint (6 rows, weight w_t): the control point c (parameters.control_point, read
// on activation) on P(chi), PositionConstraint with gain K:
//   J_c qdot - J_P chidot = K (P(chi) (-) c),  J_c the geometric Jacobian of c's origin.
// Progress (1 row, weight w_p, and the chidot bound): ProfiledProgress, scaled by the path
//   length in m (the angle in rad for a pure rotation), the profile timed by both the
//   linear and the angular limits. s = chi. Parameters set before activate().
template <class G, class F>
class CartesianMotion : public ProfiledMotion<CartesianMotion<G, F>, F> {
  static_assert(G::kIsRobot, "concerto: CartesianMotion moves a point of a JointGroup (its TCP or flange)");
  static_assert(!F::kIsRobot && F::size == 1, "concerto: CartesianMotion's chi is a FeatureGroup of one variable");

  using Chi = expr::GroupVariable<F>;
  using PathPose = decltype(expr::make_frame(
      expr::compose(expr::constant_rotation(std::declval<Eigen::Matrix3d>()),
                    expr::exp_map(Chi{0} * expr::constant(std::declval<Eigen::Vector3d>()))),
      expr::constant(std::declval<Eigen::Vector3d>()) + Chi{0} * expr::constant(std::declval<Eigen::Vector3d>())));
  using Task = task::PositionConstraint<expr::RobotFrame<G>, PathPose>;

 public:
  using Operands = expr::Operands<Task>;  // the progress row reads only chi
  static constexpr int kRows = Task::kRows + 1;

  CartesianMotionParameters parameters{};

  // Starts from the control point's present pose: the path, the profile, chi = 0.
  template <class Context>
  void activate(Context& ctx) noexcept {
    point_ = parameters.control_point;
    const Frame start = control_pose(ctx.template kinematics<G>(), point_);
    const Eigen::Vector3d d = parameters.target.origin - start.origin;
    const Eigen::Vector3d omega = so3::log(start.rotation.transpose() * parameters.target.rotation);
    task_ = make_task(point_, start, omega, d);
    task_.gain = parameters.task_gain;
    const double length = d.norm();
    const double angle = omega.norm();
    this->progress_.start(TrapezoidalProfile(length, angle, parameters.limits), length > 0.0 ? length : angle);
    ctx.template set_values<F>(Eigen::Matrix<double, 1, 1>::Zero().eval());
  }

  template <class Context, class Writer>
  [[nodiscard]] bool write_task_rows(const Context& ctx, Writer& writer, SkillWeights factors) noexcept {
    task_.level = parameters.level;
    this->progress_.bound_rate(writer, ctx.cycle_time());
    return task_.write(ctx, writer, factors.task * this->weights.task);
  }
  [[nodiscard]] const TrapezoidalProfile& profile() const noexcept { return this->progress_.profile(); }
  // The control point's error from the path pose at chi at the last write: [m; rad], base coordinates.
  [[nodiscard]] const task::KindRows<expr::FrameKind>& path_error() const noexcept { return task_.error; }
  // The point the path moves since the last activation.
  [[nodiscard]] ControlPoint control_point() const noexcept { return point_; }

 private:
  // The task of `point` on the path (R0 exp(chi omega), p0 + chi d) from start frame (R0, p0).
  [[nodiscard]] static Task make_task(ControlPoint point, const Frame& start, const Eigen::Vector3d& omega,
                                      const Eigen::Vector3d& d) noexcept {
    return Task{control_frame<G>(point),
                expr::make_frame(expr::compose(expr::constant_rotation(start.rotation),
                                               expr::exp_map(Chi{0} * expr::constant(omega))),
                                 expr::constant(start.origin) + Chi{0} * expr::constant(d))};
  }

  ControlPoint point_ = ControlPoint::kTcp;
  Task task_ = make_task(point_, Frame{}, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
};

}  // namespace concerto::skill
