// Base and tool as configuration of a ChainModel: the frames with a base equal, bit for bit,
// those of the same chain with the base as a fixed first segment (what the cell did before);
// the tool frame and Jacobian against composition and central differences; frames that are
// not rigid transforms refused; a base or tool kept across configure().

#include "concerto/kinematics/chain_frames.hpp"
#include "concerto/kinematics/chain_model.hpp"

#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "concerto/core/so3.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace concerto {
namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;

Vector7 random_configuration(std::mt19937_64& rng) {
  Vector7 q;
  for (int j = 0; j < 7; ++j) {
    const ChainSegment* s = robots::kKukaLwr4.joint(j);
    q[j] = std::uniform_real_distribution<double>(s->lower, s->upper)(rng);
  }
  return q;
}

// The LWR4 with a fixed first segment at `xyz`, `rpy`: the pre-configuration way of placing it.
SerialChain<8> with_base_segment(const std::array<double, 3>& xyz, const std::array<double, 3>& rpy) {
  SerialChain<8> chain;
  chain.segments[0] = {JointType::kFixed, xyz, rpy, {1.0, 0.0, 0.0}, 0.0, 0.0, 0.0};
  for (int i = 0; i < 7; ++i) chain.segments[static_cast<std::size_t>(i + 1)] = robots::kKukaLwr4.segments[static_cast<std::size_t>(i)];
  chain.segment_count = 8;
  return chain;
}

TEST(ChainModel, BaseEqualsAFixedFirstSegmentExactly) {
  ChainModel<7> segment_model;
  ASSERT_EQ(segment_model.configure(with_base_segment({0.0, -0.9, 0.0}, {0.0, 0.0, 0.0})), ChainStatus::kOk);
  ChainModel<7> base_model;
  Frame base;
  base.origin = Eigen::Vector3d(0.0, -0.9, 0.0);
  ASSERT_EQ(base_model.set_base(base), ChainStatus::kOk);  // before configure(): kept
  ASSERT_EQ(base_model.configure(robots::kKukaLwr4), ChainStatus::kOk);
  ChainFrames<7> a;
  ChainFrames<7> b;
  std::mt19937_64 rng(16);
  for (int n = 0; n < 200; ++n) {
    const Vector7 q = random_configuration(rng);
    a.update(segment_model, q);
    b.update(base_model, q);
    for (int j = 0; j < 7; ++j) {
      ASSERT_EQ(a.link_frame(j).origin, b.link_frame(j).origin);
      ASSERT_EQ(a.link_frame(j).rotation, b.link_frame(j).rotation);
      ASSERT_EQ(a.joint_axis(j), b.joint_axis(j));
    }
    ASSERT_EQ(a.flange_jacobian(), b.flange_jacobian());
  }
}

TEST(ChainModel, RotatedBaseMatchesItsSegmentAndTheFramesTransform) {
  const std::array<double, 3> rpy{0.3, -0.4, 1.2};
  const std::array<double, 3> xyz{0.5, -0.2, 0.1};
  ChainModel<7> segment_model;
  ASSERT_EQ(segment_model.configure(with_base_segment(xyz, rpy)), ChainStatus::kOk);
  Frame base;
  base.origin = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
  base.rotation = so3::rotation_about(Eigen::Vector3d::UnitZ(), rpy[2]) * so3::rotation_about(Eigen::Vector3d::UnitY(), rpy[1]) *
                  so3::rotation_about(Eigen::Vector3d::UnitX(), rpy[0]);
  ChainModel<7> base_model;
  ChainModel<7> unplaced;
  ASSERT_EQ(base_model.configure(robots::kKukaLwr4), ChainStatus::kOk);
  ASSERT_EQ(unplaced.configure(robots::kKukaLwr4), ChainStatus::kOk);
  ASSERT_EQ(base_model.set_base(base), ChainStatus::kOk);  // after configure()
  ChainFrames<7> a;
  ChainFrames<7> b;
  ChainFrames<7> c;
  std::mt19937_64 rng(17);
  for (int n = 0; n < 200; ++n) {
    const Vector7 q = random_configuration(rng);
    a.update(segment_model, q);
    b.update(base_model, q);
    c.update(unplaced, q);
    const Frame expected = base * c.flange();
    EXPECT_LT((b.flange().origin - expected.origin).norm(), 1e-14);
    EXPECT_LT((b.flange().rotation - expected.rotation).norm(), 1e-14);
    EXPECT_LT((a.flange_jacobian() - b.flange_jacobian()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(ChainModel, ToolFrameAndJacobian) {
  ChainModel<7> model;
  ASSERT_EQ(model.configure(robots::kKukaLwr4), ChainStatus::kOk);
  EXPECT_FALSE(model.has_tool());
  Frame tool;
  tool.rotation = so3::exp(Eigen::Vector3d(0.2, 0.5, -0.3));
  tool.origin = Eigen::Vector3d(0.03, -0.01, 0.18);
  ASSERT_EQ(model.set_tool(tool), ChainStatus::kOk);
  EXPECT_TRUE(model.has_tool());
  ChainFrames<7> f;
  ChainFrames<7> plus;
  ChainFrames<7> minus;
  std::mt19937_64 rng(18);
  constexpr double kStep = 1e-6;
  for (int n = 0; n < 100; ++n) {
    const Vector7 q = random_configuration(rng);
    f.update(model, q);
    const Frame expected = f.flange() * tool;
    EXPECT_LT((f.tool().origin - expected.origin).norm(), 1e-15);
    EXPECT_LT((f.tool().rotation - expected.rotation).norm(), 1e-15);
    for (int j = 0; j < 7; ++j) {
      Vector7 dq = Vector7::Zero();
      dq[j] = kStep;
      plus.update(model, q + dq);
      minus.update(model, q - dq);
      const Eigen::Vector3d v = (plus.tool().origin - minus.tool().origin) / (2 * kStep);
      const Eigen::Vector3d w = so3::log(plus.tool().rotation * minus.tool().rotation.transpose()) / (2 * kStep);
      EXPECT_LT((f.tool_jacobian().col(j).head<3>() - v).norm(), 1e-8) << "joint " << j;
      EXPECT_LT((f.tool_jacobian().col(j).tail<3>() - w).norm(), 1e-8) << "joint " << j;
    }
  }
  ASSERT_EQ(model.set_tool(Frame::identity()), ChainStatus::kOk);
  f.update(model, Vector7::Constant(0.3));
  EXPECT_FALSE(model.has_tool());
  EXPECT_EQ(&f.tool_jacobian(), &f.flange_jacobian()) << "no tool: the TCP is the flange";
}

TEST(ChainModel, RefusesFramesThatAreNotRigid) {
  ChainModel<7> model;
  ASSERT_EQ(model.configure(robots::kKukaLwr4), ChainStatus::kOk);
  Frame f;
  f.origin.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(model.set_base(f), ChainStatus::kBadFrame);
  EXPECT_EQ(model.set_tool(f), ChainStatus::kBadFrame);
  f = Frame{};
  f.rotation(0, 0) = 1.0 + 1e-8;
  EXPECT_EQ(model.set_base(f), ChainStatus::kBadFrame);
  f = Frame{};
  f.rotation.col(0) *= -1.0;  // a reflection
  EXPECT_EQ(model.set_tool(f), ChainStatus::kBadFrame);
  EXPECT_TRUE(model.base().rotation.isIdentity(0.0)) << "a refused frame changes nothing";
  EXPECT_STRNE(to_string(ChainStatus::kBadFrame), "unknown");
}

}  // namespace
}  // namespace concerto
