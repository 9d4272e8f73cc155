// The setting the task-layer tests share: an iiwa14 and one feature variable in one
// variable space, their QP columns, and a prioritized problem to write rows into.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "concerto/expr.hpp"
#include "concerto/qp/hierarchical_problem.hpp"
#include "concerto/task/task_row_writer.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"

namespace concerto::test {

using Arm = expr::JointGroup<0, 7>;
using Path = expr::FeatureGroup<5, 1>;
using ArmSpace = expr::VariableSpace<Arm, Path>;
using ArmContext = expr::EvalContext<ArmSpace, 16, 16>;
using ArmLayout = expr::ColumnLayout<ArmSpace>;
constexpr int kColumns = 8;  // 7 joints, then chi
using ArmProblem = qp::HierarchicalProblem<kColumns, 0, 32>;
using ArmWriter = task::TaskRowWriter<ArmProblem, ArmLayout>;
using Vector7 = Eigen::Matrix<double, 7, 1>;

// A configuration away from singularities and limits (rad).
inline Vector7 arm_home() {
  Vector7 q;
  q << 0.3, 0.6, -0.2, -1.2, 0.4, 0.8, 0.1;
  return q;
}

inline ArmContext make_arm_context(const Vector7& q) {
  ArmContext ctx;
  EXPECT_EQ(ctx.set_chain<Arm>(robots::kKukaIiwa14), ChainStatus::kOk);
  ctx.set_values<Arm>(q);
  return ctx;
}

inline ArmLayout make_arm_layout() {
  ArmLayout layout;
  layout.place<Arm>(0);
  layout.place<Path>(7);
  return layout;
}

// The rotation vector of R by Eigen's AngleAxis, independent of so3::log.
inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(r).normalized());
  return aa.angle() * aa.axis();
}

}  // namespace concerto::test
