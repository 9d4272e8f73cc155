// A header generated in the build by `concerto-urdf --header` (tests/io/CMakeLists.txt, from
// tests/io/urdf/gantry_arm.urdf) compiles and is the chain the runtime import loads, exactly.
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

#include "concerto/io/urdf_import.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "gantry_arm.hpp"  // generated: concerto::robots::kGantryArm, kGantryArmAccelerationMax

namespace concerto::io {
namespace {

UrdfChainResult load_gantry_arm() {
  UrdfChainRequest req;
  req.base_link = "world";
  req.tip_link = "tool";
  req.joint_limits_file = std::filesystem::path(CONCERTO_URDF_TEST_DIR) / "gantry_arm_joint_limits.yaml";
  return read_urdf_chain(std::filesystem::path(CONCERTO_URDF_TEST_DIR) / "gantry_arm.urdf", req);
}

// The header is usable where a robot of board/robots is: a constant expression.
static_assert(robots::kGantryArm.segment_count == 9);
static_assert(robots::kGantryArm.joint_count() == 7);
static_assert(robots::kGantryArmAccelerationMax.size() == 7);

TEST(UrdfGeneratedHeader, EqualsTheRuntimeImportFieldByField) {
  const UrdfChainResult r = load_gantry_arm();
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.chain->segment_count, robots::kGantryArm.segment_count);
  for (int i = 0; i < robots::kGantryArm.segment_count; ++i) {
    SCOPED_TRACE(r.names[static_cast<std::size_t>(i)]);
    const ChainSegment& h = robots::kGantryArm.segments[static_cast<std::size_t>(i)];
    const ChainSegment& l = r.chain->segments[static_cast<std::size_t>(i)];
    EXPECT_EQ(h.type, l.type);
    EXPECT_EQ(h.xyz, l.xyz);
    EXPECT_EQ(h.rpy, l.rpy);
    EXPECT_EQ(h.axis, l.axis);
    EXPECT_EQ(h.lower, l.lower);
    EXPECT_EQ(h.upper, l.upper);
    EXPECT_EQ(h.velocity, l.velocity);
  }
  ASSERT_EQ(r.acceleration_max.size(), robots::kGantryArmAccelerationMax.size());
  for (std::size_t j = 0; j < r.acceleration_max.size(); ++j) {
    EXPECT_EQ(robots::kGantryArmAccelerationMax[j], r.acceleration_max[j]) << r.joint_names[j];
  }
  EXPECT_EQ(r.acceleration_max.front(), 1.5);  // the rail, from the yaml
  EXPECT_TRUE(r.continuous.back());            // wrist_3
}

TEST(UrdfGeneratedHeader, SameKinematicsAsTheRuntimeImportExactly) {
  const UrdfChainResult r = load_gantry_arm();
  ASSERT_TRUE(r.ok()) << r.error;
  ChainKinematics<7> from_header;
  ChainKinematics<7> from_urdf;
  ASSERT_EQ(from_header.configure(robots::kGantryArm), ChainStatus::kOk);
  ASSERT_EQ(from_urdf.configure(*r.chain), ChainStatus::kOk);
  std::mt19937_64 rng(0x9a7);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 1000; ++k) {
    Eigen::Matrix<double, 7, 1> q;
    for (int j = 0; j < 7; ++j) q[j] = u(rng);
    from_header.update(q);
    from_urdf.update(q);
    ASSERT_EQ(from_header.flange().origin, from_urdf.flange().origin);
    ASSERT_EQ(from_header.flange().rotation, from_urdf.flange().rotation);
    ASSERT_EQ(from_header.flange_jacobian(), from_urdf.flange_jacobian());
  }
}

}  // namespace
}  // namespace concerto::io
