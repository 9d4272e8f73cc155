// The variable space of the expression tests (two robots, two feature groups, time) and
// random operands of every kind, each with an independent reference model of its value.
#pragma once

#include <cmath>
#include <optional>
#include <random>
#include <tuple>
#include <type_traits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "concerto/expr.hpp"
#include "finite_difference.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace concerto::test {

// Ids chosen so that the robots come first and the feature groups after them; G's id is
// above F's so that a union puts F's columns first whatever the operand order.
using Iiwa = expr::JointGroup<0, 7>;
using Lwr = expr::JointGroup<1, 7>;
using Features = expr::FeatureGroup<2, 3>;
using MoreFeatures = expr::FeatureGroup<3, 2>;
using TestSpace = expr::VariableSpace<Iiwa, Lwr, Features, MoreFeatures>;
using TestContext = expr::EvalContext<TestSpace>;
using Points = SpacePoint<TestSpace>;
using Point = Points::Point;
template <class T>
using PointOf = Points::Of<T>;
using Rng = std::mt19937_64;

inline double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
inline int uniform_index(Rng& rng, int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); }

// A context with both robots' chains attached.
inline TestContext make_context() {
  TestContext ctx;
  const ChainStatus a = ctx.set_chain<Iiwa>(robots::kKukaIiwa14);
  const ChainStatus b = ctx.set_chain<Lwr>(robots::kKukaLwr4);
  EXPECT_EQ(a, ChainStatus::kOk);
  EXPECT_EQ(b, ChainStatus::kOk);
  return ctx;
}

// Joints 0.1 rad inside their limits, feature variables and time in [-1.5, 1.5].
template <int kSegments>
void draw_joints(Rng& rng, const SerialChain<kSegments>& chain, Point& x, int at) {
  for (int j = 0; j < chain.joint_count(); ++j) {
    const ChainSegment* s = chain.joint(j);
    x(at + j) = uniform(rng, s->lower + 0.1, s->upper - 0.1);
  }
}
inline Point random_point(Rng& rng) {
  Point x;
  draw_joints(rng, robots::kKukaIiwa14, x, Points::index_of<Iiwa>(0));
  draw_joints(rng, robots::kKukaLwr4, x, Points::index_of<Lwr>(0));
  for (int i = Points::index_of<Features>(0); i < Points::kSize; ++i) x(i) = uniform(rng, -1.5, 1.5);
  return x;
}

template <class T>
Eigen::Matrix<T, 3, 3> principal_rotation(int axis, T angle) {
  return Eigen::AngleAxis<T>(angle, Eigen::Matrix<T, 3, 1>::Unit(axis)).toRotationMatrix();
}

// k0 + k1 u + k2 sin(v) + k3 t, with u an entry of group GU and v one of GV.
template <class GU, class GV>
struct ScalarOperand {
  double k0, k1, k2, k3;
  int u, v;

  static ScalarOperand random(Rng& rng) {
    return {uniform(rng, -1.0, 1.0), uniform(rng, -1.5, 1.5),        uniform(rng, -1.5, 1.5),
            uniform(rng, -1.0, 1.0), uniform_index(rng, GU::size), uniform_index(rng, GV::size)};
  }
  [[nodiscard]] auto expression() const {
    using expr::sin;
    return k0 + k1 * expr::GroupVariable<GU>{u} + k2 * sin(expr::GroupVariable<GV>{v}) + k3 * expr::time();
  }
  template <class T>
  [[nodiscard]] T value(const PointOf<T>& x) const {
    using std::sin;
    return T(k0) + T(k1) * x(Points::index_of<GU>(u)) + T(k2) * sin(x(Points::index_of<GV>(v))) +
           T(k3) * x(Points::kTimeIndex);
  }
};

// make_vector of three scalar operands.
template <class GU, class GV>
struct VectorOperand {
  ScalarOperand<GU, GU> a;
  ScalarOperand<GU, GV> b;
  ScalarOperand<GV, GU> c;

  static VectorOperand random(Rng& rng) {
    return {ScalarOperand<GU, GU>::random(rng), ScalarOperand<GU, GV>::random(rng),
            ScalarOperand<GV, GU>::random(rng)};
  }
  [[nodiscard]] auto expression() const { return expr::make_vector(a.expression(), b.expression(), c.expression()); }
  template <class T>
  [[nodiscard]] Eigen::Matrix<T, 3, 1> value(const PointOf<T>& x) const {
    return {a.template value<T>(x), b.template value<T>(x), c.template value<T>(x)};
  }
};

// rot_z(a) * rot_y(b) * rot_x(c) of three scalar operands.
template <class GU, class GV>
struct RotationOperand {
  ScalarOperand<GU, GV> a;
  ScalarOperand<GV, GU> b;
  ScalarOperand<GU, GU> c;

  static RotationOperand random(Rng& rng) {
    return {ScalarOperand<GU, GV>::random(rng), ScalarOperand<GV, GU>::random(rng),
            ScalarOperand<GU, GU>::random(rng)};
  }
  [[nodiscard]] auto expression() const {
    return expr::rot_z(a.expression()) * expr::rot_y(b.expression()) * expr::rot_x(c.expression());
  }
  template <class T>
  [[nodiscard]] Eigen::Matrix<T, 3, 3> value(const PointOf<T>& x) const {
    return principal_rotation<T>(2, a.template value<T>(x)) * principal_rotation<T>(1, b.template value<T>(x)) *
           principal_rotation<T>(0, c.template value<T>(x));
  }
};

// make_frame of a rotation operand and a vector operand.
template <class GU, class GV>
struct FrameOperand {
  RotationOperand<GU, GV> rotation;
  VectorOperand<GU, GV> origin;

  static FrameOperand random(Rng& rng) {
    return {RotationOperand<GU, GV>::random(rng), VectorOperand<GU, GV>::random(rng)};
  }
  [[nodiscard]] auto expression() const { return expr::make_frame(rotation.expression(), origin.expression()); }
  template <class T>
  [[nodiscard]] Frame value(const PointOf<T>& x) const {
    static_assert(std::is_same_v<T, double>, "frames are double");
    return Frame{rotation.template value<double>(x), origin.template value<double>(x)};
  }
};

// The two operand families of two-operand tests: the left reads Features and time, the
// right MoreFeatures, Features and time, so their union interleaves blocks.
using LeftScalar = ScalarOperand<Features, Features>;
using RightScalar = ScalarOperand<MoreFeatures, Features>;
using LeftVector = VectorOperand<Features, Features>;
using RightVector = VectorOperand<MoreFeatures, Features>;
using LeftRotation = RotationOperand<Features, Features>;
using RightRotation = RotationOperand<MoreFeatures, Features>;
using LeftFrame = FrameOperand<Features, Features>;
using RightFrame = FrameOperand<MoreFeatures, Features>;

// Forward kinematics straight from the URDF joint table, Trans(xyz) Rz Ry Rx Rot(axis, q)
// per segment with Eigen's AngleAxis, independent of ChainKinematics: the frame of the
// child link of joint `link` (0-based), or of the chain's end when link < 0.
template <int kSegments>
Frame reference_link_frame(const SerialChain<kSegments>& chain, const double* q, int link) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  int j = 0;
  for (int i = 0; i < chain.segment_count; ++i) {
    const ChainSegment& s = chain.segments[static_cast<std::size_t>(i)];
    t = t * Eigen::Translation3d(s.xyz[0], s.xyz[1], s.xyz[2]) *
        Eigen::AngleAxisd(s.rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(s.rpy[1], Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(s.rpy[0], Eigen::Vector3d::UnitX());
    if (s.type == JointType::kFixed) continue;
    const Eigen::Vector3d axis = Eigen::Vector3d(s.axis[0], s.axis[1], s.axis[2]).normalized();
    if (s.type == JointType::kRevolute) {
      t = t * Eigen::AngleAxisd(q[j], axis);
    } else {
      t = t * Eigen::Translation3d(q[j] * axis);
    }
    if (j++ == link) break;
  }
  return Frame{t.linear(), t.translation()};
}

// The flange of robot G, or the frame of a random link of it.
template <class G, int kSegments, const SerialChain<kSegments>& kChain, bool kFlange>
struct RobotFrameOperand {
  int link = -1;

  static RobotFrameOperand random(Rng& rng) { return {kFlange ? -1 : uniform_index(rng, G::size)}; }
  [[nodiscard]] auto expression() const {
    if constexpr (kFlange) {
      return expr::flange<G>();
    } else {
      return expr::link_frame<G>(link);
    }
  }
  template <class T>
  [[nodiscard]] Frame value(const PointOf<T>& x) const {
    static_assert(std::is_same_v<T, double>, "frames are double");
    const Eigen::Matrix<double, G::size, 1> q = x.template segment<G::size>(Points::index_of<G>(0));
    return reference_link_frame(kChain, q.data(), link);
  }
};
using IiwaFlange = RobotFrameOperand<Iiwa, 8, robots::kKukaIiwa14, true>;
using IiwaLink = RobotFrameOperand<Iiwa, 8, robots::kKukaIiwa14, false>;
using LwrFlange = RobotFrameOperand<Lwr, 7, robots::kKukaLwr4, true>;
using LwrLink = RobotFrameOperand<Lwr, 7, robots::kKukaLwr4, false>;

// A case drawer for check_cases: draws one of each operand and a point, and makes the
// case op(expressions...) with expected value ref(values...); accept(values...) rejects
// points too close to a singularity or kink.
template <class... Operands, class Op, class Ref, class Accept>
auto cases_of(Op op, Ref ref, Accept accept) {
  return [=](Rng& rng) {
    const std::tuple<Operands...> operands{Operands::random(rng)...};  // drawn left to right
    const Point x = random_point(rng);
    return std::apply(
        [&](const auto&... o) {
          using E = decltype(op(o.expression()...));
          using C = Case<E, Point>;
          if (!accept(o.template value<double>(x)...)) return std::optional<C>{};
          return std::optional<C>{C{op(o.expression()...), x, ref(o.template value<double>(x)...)}};
        },
        operands);
  };
}
inline constexpr auto kAnywhere = [](const auto&...) { return true; };

}  // namespace concerto::test
