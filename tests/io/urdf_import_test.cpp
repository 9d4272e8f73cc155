// URDF import against Orocos KDL built from the same URDF by Debian's kdl_parser (a live
// oracle): the refdata URDFs and URDFs written here, 1,000 seeded configurations each; the
// limits, the yaml accelerations, every error by status and name, and the chain-table round trip.
#include "concerto/io/urdf_import.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include "concerto/io/chain_file.hpp"
#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/task/joint_limits.hpp"
#include "support/hostile_input.hpp"
#include "support/kdl_compare.hpp"
#include "support/run_tool.hpp"
#include "support/shared_data.hpp"

namespace concerto::io {
namespace {

using test::all_near;
using test::to_matrix;

constexpr double kPoseTolerance = 1e-12;      // the brief's: rounding of ~1 m
constexpr double kJacobianTolerance = 1e-10;  // entries sum more products
constexpr int kRandomSamples = 1000;
constexpr int kMaxDof = 16;  // kinematics capacity of the suite (extra columns stay zero)
constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- URDF text written by the tests ------------------------------------------------------

std::string link(const std::string& name) { return "  <link name=\"" + name + "\"/>\n"; }

// One <joint>; `limit` is the <limit> element's attributes ("" for none).
std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& xyz, const std::string& rpy,
                  const std::string& axis = "", const std::string& limit = "", const std::string& extra = "") {
  std::string s = "  <joint name=\"" + name + "\" type=\"" + type + "\">\n    <parent link=\"" + parent +
                  "\"/><child link=\"" + child + "\"/>\n    <origin xyz=\"" + xyz + "\" rpy=\"" + rpy + "\"/>\n";
  if (!axis.empty()) s += "    <axis xyz=\"" + axis + "\"/>\n";
  if (!limit.empty()) s += "    <limit " + limit + "/>\n";
  s += extra;
  return s + "  </joint>\n";
}

std::string robot(const std::string& name, const std::string& body) {
  return "<?xml version=\"1.0\"?>\n<robot name=\"" + name + "\">\n" + body + "</robot>\n";
}

// A 6-DoF arm, base_link to flange, whose fourth joint is continuous (a velocity limit but no
// position limits), with a fixed tool0 below the flange.
std::string arm6_urdf() {
  std::string b;
  for (const char* l : {"base_link", "l1", "l2", "l3", "l4", "l5", "flange", "tool0"}) b += link(l);
  b += joint("j1", "revolute", "base_link", "l1", "0 0 0.089", "0 0 0", "0 0 1",
             "lower=\"-3.1\" upper=\"3.1\" velocity=\"3.15\" effort=\"150\"");
  b += joint("j2", "revolute", "l1", "l2", "0 0.135 0", "0 1.5707963267948966 0", "0 1 0",
             "lower=\"-2.5\" upper=\"2.0\" velocity=\"3.15\" effort=\"150\"");
  b += joint("j3", "revolute", "l2", "l3", "0 -0.12 0.425", "0 0 0", "0 1 0",
             "lower=\"-2.9\" upper=\"2.9\" velocity=\"3.15\" effort=\"150\"");
  b += joint("j4", "continuous", "l3", "l4", "0 0 0.392", "0 1.5707963267948966 0", "0 1 0",
             "velocity=\"3.2\" effort=\"28\"");
  b += joint("j5", "revolute", "l4", "l5", "0 0.093 0", "0 0 0", "0 0 1",
             "lower=\"-3.0\" upper=\"3.0\" velocity=\"3.2\" effort=\"28\"");
  b += joint("j6", "revolute", "l5", "flange", "0 0 0.09465", "0 0 0", "0 1 0",
             "lower=\"-6.2\" upper=\"6.2\" velocity=\"3.2\" effort=\"28\"");
  b += joint("flange_tool0", "fixed", "flange", "tool0", "0 0.0823 0", "-1.5707963267948966 0 0");
  return robot("arm6", b);
}

// A 7-DoF arm with non-trivial rpy on several joints, and a hand off the flange that branches:
// two fingers, the right one mimicking the left (ignored off the path).
std::string arm7_hand_urdf() {
  std::string b;
  for (const char* l : {"base", "a1", "a2", "a3", "a4", "a5", "a6", "a7", "flange", "hand", "finger_left",
                        "finger_right", "tcp"}) {
    b += link(l);
  }
  const std::string lim = "lower=\"-2.8\" upper=\"2.8\" velocity=\"1.7\" effort=\"80\"";
  b += joint("joint1", "revolute", "base", "a1", "0 0 0.333", "0.1 -0.2 0.3", "0 0 1", lim);
  b += joint("joint2", "revolute", "a1", "a2", "0 0 0", "-1.5707963267948966 0 0", "0 0 1", lim);
  b += joint("joint3", "revolute", "a2", "a3", "0 -0.316 0", "1.5707963267948966 0.05 -0.4", "0 0 1", lim);
  b += joint("joint4", "revolute", "a3", "a4", "0.0825 0 0", "1.2 0.7 -2.1", "0.3 -0.4 0.866", lim);
  b += joint("joint5", "revolute", "a4", "a5", "-0.0825 0.384 0", "-1.5707963267948966 0 0", "0 0 1", lim);
  b += joint("joint6", "revolute", "a5", "a6", "0 0 0", "1.5707963267948966 0 0", "0 0 -1", lim);
  b += joint("joint7", "revolute", "a6", "a7", "0.088 0 0", "1.5707963267948966 0.3 0.2", "0 0 1", lim);
  b += joint("joint8", "fixed", "a7", "flange", "0 0 0.107", "0 0 0");
  b += joint("hand_joint", "fixed", "flange", "hand", "0 0 0", "0 0 -0.7853981633974483");
  b += joint("finger_joint1", "prismatic", "hand", "finger_left", "0 0 0.0584", "0 0 0", "0 1 0",
             "lower=\"0\" upper=\"0.04\" velocity=\"0.2\" effort=\"20\"");
  b += joint("finger_joint2", "prismatic", "hand", "finger_right", "0 0 0.0584", "0 0 3.141592653589793", "0 1 0",
             "lower=\"0\" upper=\"0.04\" velocity=\"0.2\" effort=\"20\"",
             "    <mimic joint=\"finger_joint1\" multiplier=\"1\" offset=\"0\"/>\n");
  b += joint("tcp_joint", "fixed", "hand", "tcp", "0 0 0.1034", "0 0 0");
  return robot("arm7_hand", b);
}

// A prismatic rail whose axes are tilted (and not unit length) carrying a 6-DoF arm: a
// second, cross slide on the carriage, then the arm mounted with a tilt.
std::string rail_arm_urdf() {
  std::string b;
  for (const char* l : {"floor", "carriage", "slide", "mount", "r1", "r2", "r3", "r4", "r5", "r6"}) b += link(l);
  b += joint("rail", "prismatic", "floor", "carriage", "0.5 0.2 0.3", "0.02 0.1 -0.3", "1 2 0.5",
             "lower=\"-0.4\" upper=\"2.5\" velocity=\"1.0\" effort=\"500\"");
  b += joint("cross", "prismatic", "carriage", "slide", "0 0 0.15", "0 0.2 0", "-0.3 0.9 0.2",
             "lower=\"-0.3\" upper=\"0.3\" velocity=\"0.5\" effort=\"500\"");
  b += joint("mount_joint", "fixed", "slide", "mount", "0.05 0 0.1", "0.3 -0.25 1.1");
  const std::string lim = "lower=\"-3\" upper=\"3\" velocity=\"2\" effort=\"50\"";
  b += joint("q1", "revolute", "mount", "r1", "0 0 0.2", "0 0 0", "0 0 1", lim);
  b += joint("q2", "revolute", "r1", "r2", "0.1 0 0.1", "1.5707963267948966 0 0", "0 0 1", lim);
  b += joint("q3", "revolute", "r2", "r3", "0.5 0 0", "0 0 0.4", "0 0 1", lim);
  b += joint("q4", "revolute", "r3", "r4", "0.1 0.4 0", "-1.5707963267948966 0.2 0", "0 0 1", lim);
  b += joint("q5", "revolute", "r4", "r5", "0 0 0", "1.5707963267948966 0 0", "1 1 0", lim);
  b += joint("q6", "revolute", "r5", "r6", "0 0 0.08", "-1.5707963267948966 0 0", "0 0 1", lim);
  return robot("rail_arm", b);
}

// ---- the oracle --------------------------------------------------------------------------

KDL::Chain kdl_chain(const std::string& urdf, const std::string& base, const std::string& tip) {
  KDL::Tree tree;
  EXPECT_TRUE(kdl_parser::treeFromString(urdf, tree)) << "kdl_parser refused the URDF";
  KDL::Chain chain;
  EXPECT_TRUE(tree.getChain(base, tip, chain)) << "KDL has no chain " << base << " -> " << tip;
  return chain;
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string describe(const Eigen::VectorXd& q) {
  std::ostringstream s;
  s.precision(17);
  s << "q = " << q.transpose();
  return s.str();
}

// Joint positions uniform in the limits; a continuous joint over two turns each way.
std::vector<Eigen::VectorXd> random_configurations(const SerialChain<kUrdfMaxSegments>& chain, int count,
                                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(chain.joint_count());
    for (int j = 0; j < chain.joint_count(); ++j) {
      const ChainSegment& s = *chain.joint(j);
      const double lo = std::isinf(s.lower) ? -4.0 * M_PI : s.lower;
      const double hi = std::isinf(s.upper) ? 4.0 * M_PI : s.upper;
      q[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    out.push_back(q);
  }
  return out;
}

// The imported chain's tip pose and geometric Jacobian against KDL's solvers on the chain
// kdl_parser builds from the same URDF, at kRandomSamples seeded configurations.
void expect_matches_kdl(const std::string& urdf, const UrdfChainResult& imported, const std::string& base,
                        const std::string& tip, std::uint64_t seed) {
  ASSERT_TRUE(imported.ok()) << imported.error;
  ChainKinematics<kMaxDof> kin;
  ASSERT_EQ(kin.configure(*imported.chain), ChainStatus::kOk);
  const int n = imported.chain->joint_count();
  const KDL::Chain kdl = kdl_chain(urdf, base, tip);
  ASSERT_EQ(static_cast<int>(kdl.getNrOfJoints()), n);
  ASSERT_EQ(static_cast<int>(imported.joint_names.size()), n);
  // The joints in the same order as KDL's (its segments are named after their child links,
  // their joints after the URDF joints).
  std::vector<std::string> kdl_joints;
  for (const KDL::Segment& s : kdl.segments) {
    if (s.getJoint().getType() != KDL::Joint::None) kdl_joints.push_back(s.getJoint().getName());
  }
  ASSERT_EQ(kdl_joints, imported.joint_names);
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac_solver(kdl);
  KDL::JntArray q_kdl(static_cast<unsigned>(n));
  KDL::Jacobian jac(static_cast<unsigned>(n));
  KDL::Frame pose;
  for (const Eigen::VectorXd& q : random_configurations(*imported.chain, kRandomSamples, seed)) {
    q_kdl.data = q;
    ASSERT_GE(fk.JntToCart(q_kdl, pose), 0);
    ASSERT_EQ(jac_solver.JntToJac(q_kdl, jac), 0);
    kin.update(q);
    ASSERT_TRUE(all_near(to_matrix(kin.flange()), to_matrix(pose), kPoseTolerance)) << describe(q);
    ASSERT_TRUE(all_near(kin.flange_jacobian().leftCols(n), jac.data, kJacobianTolerance)) << describe(q);
  }
}

UrdfChainRequest kinematics_only(const std::string& base, const std::string& tip) {
  UrdfChainRequest r;
  r.base_link = base;
  r.tip_link = tip;
  r.limits = LimitsWanted::kNotWanted;
  return r;
}

// The oracle must be able to disagree: a chain with one origin moved by 1e-9 fails the pose.
TEST(UrdfImportKdl, ComparisonCanFail) {
  const std::string urdf = arm6_urdf();
  UrdfChainResult imported = parse_urdf_chain(urdf, kinematics_only("base_link", "tool0"));
  ASSERT_TRUE(imported.ok()) << imported.error;
  imported.chain->segments[2].xyz[2] += 1e-9;
  ChainKinematics<kMaxDof> kin;
  ASSERT_EQ(kin.configure(*imported.chain), ChainStatus::kOk);
  const KDL::Chain kdl = kdl_chain(urdf, "base_link", "tool0");
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::JntArray q(6);
  KDL::Frame pose;
  ASSERT_GE(fk.JntToCart(q, pose), 0);
  kin.update(Eigen::Matrix<double, 6, 1>::Zero());
  EXPECT_FALSE(all_near(to_matrix(kin.flange()), to_matrix(pose), kPoseTolerance));
  EXPECT_TRUE(all_near(to_matrix(kin.flange()), to_matrix(pose), 1e-8));
}

TEST(UrdfImportKdl, Arm6WithContinuousJoint) {
  const std::string urdf = arm6_urdf();
  const UrdfChainResult r = parse_urdf_chain(urdf, kinematics_only("base_link", "tool0"));
  expect_matches_kdl(urdf, r, "base_link", "tool0", 0x6a);
  expect_matches_kdl(urdf, parse_urdf_chain(urdf, kinematics_only("l2", "flange")), "l2", "flange", 0x6b);
}

TEST(UrdfImportKdl, Arm7WithRpyAndBranchingHand) {
  const std::string urdf = arm7_hand_urdf();
  expect_matches_kdl(urdf, parse_urdf_chain(urdf, kinematics_only("base", "tcp")), "base", "tcp", 0x7a);
  // Down one finger: the prismatic finger joint is the chain's eighth joint; the mimicking
  // finger is a branch off this path and ignored.
  const UrdfChainResult finger = parse_urdf_chain(urdf, kinematics_only("base", "finger_left"));
  expect_matches_kdl(urdf, finger, "base", "finger_left", 0x7b);
  ASSERT_TRUE(finger.ok());
  EXPECT_EQ(finger.joint_names.back(), "finger_joint1");
  EXPECT_EQ(finger.chain->joint(7)->type, JointType::kPrismatic);
}

TEST(UrdfImportKdl, PrismaticRailWithTiltedAxesCarryingAnArm) {
  const std::string urdf = rail_arm_urdf();
  const UrdfChainResult r = parse_urdf_chain(urdf, kinematics_only("floor", "r6"));
  expect_matches_kdl(urdf, r, "floor", "r6", 0x7a11);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.chain->joint(0)->type, JointType::kPrismatic);
  EXPECT_EQ(r.chain->joint(1)->type, JointType::kPrismatic);
  // The axis is stored as written (the kinematics normalises it, as the chain table's reader).
  EXPECT_EQ(r.chain->joint(0)->axis, (std::array<double, 3>{1, 2, 0.5}));
}

TEST(UrdfImportKdl, CheckedInGantryArm) {
  const std::filesystem::path file = std::filesystem::path(CONCERTO_URDF_TEST_DIR) / "gantry_arm.urdf";
  const UrdfChainResult r = read_urdf_chain(file, kinematics_only("world", "tool"));
  expect_matches_kdl(read_text(file), r, "world", "tool", 0x9a);
}

TEST(UrdfImportKdl, RefdataKukaExperimentalIiwa14) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/urdf/kuka_experimental__lbr_iiwa_14_r820.urdf");
  const UrdfChainResult r = read_urdf_chain(file, kinematics_only("base_link", "tool0"));
  expect_matches_kdl(read_text(file), r, "base_link", "tool0", 0x14);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.chain->joint_count(), 7);
  EXPECT_EQ(r.chain->joint(0)->upper, 2.9668);
  EXPECT_EQ(r.chain->joint(0)->velocity, 1.4834);
}

TEST(UrdfImportKdl, RefdataBulletIiwa) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/urdf/bullet3__pybullet_data_kuka_iiwa_model.urdf");
  const UrdfChainResult r = read_urdf_chain(file, kinematics_only("lbr_iiwa_link_0", "lbr_iiwa_link_7"));
  expect_matches_kdl(read_text(file), r, "lbr_iiwa_link_0", "lbr_iiwa_link_7", 0xb3);
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r.chain->joint_count(), 7);
}

// ---- limits ------------------------------------------------------------------------------

TEST(UrdfImportLimits, PositionAndVelocityFromTheUrdfContinuousUnbounded) {
  UrdfChainRequest req;
  req.base_link = "base_link";
  req.tip_link = "tool0";
  for (const char* j : {"j1", "j2", "j3", "j4", "j5", "j6"}) req.acceleration_max.emplace_back(j, 7.5);
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), req);
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.chain->segment_count, 7);
  EXPECT_EQ(r.names.back(), "flange_tool0");
  EXPECT_EQ(r.robot_name, "arm6");
  EXPECT_EQ(r.chain->joint(1)->lower, -2.5);
  EXPECT_EQ(r.chain->joint(1)->upper, 2.0);
  EXPECT_EQ(r.chain->joint(1)->velocity, 3.15);
  EXPECT_EQ(r.chain->joint(3)->lower, -kInf);  // j4 is continuous
  EXPECT_EQ(r.chain->joint(3)->upper, kInf);
  EXPECT_EQ(r.chain->joint(3)->velocity, 3.2);
  EXPECT_EQ(r.continuous, (std::vector<bool>{false, false, false, true, false, false}));
  EXPECT_EQ(r.acceleration_max, std::vector<double>(6, 7.5));
  EXPECT_EQ(r.chain->segments[6].type, JointType::kFixed);
  // What task::JointLimits needs, in the shape of board/robots (board/cell/dual_arm_cell.cpp),
  // the continuous joint included.
  task::JointLimits<6> limits;
  for (int j = 0; j < 6; ++j) {
    limits.position_min[j] = r.chain->joint(j)->lower;
    limits.position_max[j] = r.chain->joint(j)->upper;
    limits.velocity_max[j] = r.chain->joint(j)->velocity;
    limits.acceleration_max[j] = r.acceleration_max[static_cast<std::size_t>(j)];
  }
  EXPECT_EQ(limits.check(), task::JointLimitsCheck::kOk);
}

struct TempFile {
  explicit TempFile(const char* suffix, const std::string& text) : path(suffix) {
    std::ofstream(path.path()) << text;
  }
  test::TemporaryPath path;
};

UrdfChainRequest arm6_with_yaml(const std::filesystem::path& yaml) {
  UrdfChainRequest req;
  req.base_link = "base_link";
  req.tip_link = "flange";
  req.joint_limits_file = yaml;
  return req;
}

std::string ros2_control_yaml(const std::string& j6_entry) {
  std::string y = "joint_limits:\n";
  double a = 1.0;
  for (const char* j : {"j1", "j2", "j3", "j4", "j5"}) {
    y += std::string("  ") + j + ":\n    has_velocity_limits: true\n    max_velocity: 9.0\n"
         "    has_acceleration_limits: true\n    max_acceleration: " + std::to_string(a) + "\n";
    a += 0.5;
  }
  y += "  other_robot_joint:\n    has_acceleration_limits: true\n    max_acceleration: -5\n";
  return y + "  j6:\n" + j6_entry;
}

TEST(UrdfImportLimits, AccelerationsFromRos2ControlYaml) {
  const TempFile yaml(".yaml", ros2_control_yaml("    has_acceleration_limits: true\n    max_acceleration: 4.25\n"));
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(yaml.path.path()));
  ASSERT_TRUE(r.ok()) << r.error;
  // Velocities stay the URDF's (max_velocity 9 in the yaml is not taken); a joint not on the
  // path (other_robot_joint, even with a bad value) is ignored.
  EXPECT_EQ(r.chain->joint(0)->velocity, 3.15);
  EXPECT_EQ(r.acceleration_max, (std::vector<double>{1.0, 1.5, 2.0, 2.5, 3.0, 4.25}));
}

TEST(UrdfImportLimits, AccelerationsFromRosParameterFileAndExplicitOnesWin) {
  std::string y = "controller_manager:\n  ros__parameters:\n    joint_limits:\n";
  for (const char* j : {"j1", "j2", "j3", "j4", "j5", "j6"}) {
    y += std::string("      ") + j + ":\n        has_acceleration_limits: true\n        max_acceleration: 6.0\n";
  }
  const TempFile yaml(".yaml", y);
  UrdfChainRequest req = arm6_with_yaml(yaml.path.path());
  req.acceleration_max = {{"j3", 2.5}};
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), req);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.acceleration_max, (std::vector<double>{6.0, 6.0, 2.5, 6.0, 6.0, 6.0}));
}

TEST(UrdfImportLimits, NoAccelerationIsAnErrorNamingTheJoint) {
  UrdfChainRequest req;
  req.base_link = "base_link";
  req.tip_link = "flange";
  req.acceleration_max = {{"j1", 1.0}, {"j2", 1.0}};
  UrdfChainResult r = parse_urdf_chain(arm6_urdf(), req, "arm6.urdf");
  EXPECT_EQ(r.status, UrdfStatus::kMissingLimit);
  EXPECT_NE(r.error.find("arm6.urdf: moving joint 'j3' has no acceleration limit"), std::string::npos) << r.error;
  EXPECT_FALSE(r.chain.has_value());
  // Unless the caller says limits are not wanted.
  req.limits = LimitsWanted::kNotWanted;
  r = parse_urdf_chain(arm6_urdf(), req);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.acceleration_max.empty());
}

TEST(UrdfImportLimits, YamlWithoutAccelerationForAJointNamesIt) {
  const TempFile yaml(".yaml", ros2_control_yaml("    has_acceleration_limits: false\n    max_acceleration: 4.0\n"));
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(yaml.path.path()));
  EXPECT_EQ(r.status, UrdfStatus::kMissingLimit);
  EXPECT_NE(r.error.find("'j6' has no acceleration limit (has_acceleration_limits is not true"), std::string::npos)
      << r.error;
}

TEST(UrdfImportLimits, BadAccelerationInYamlNamesJointAndLine) {
  const TempFile yaml(".yaml", ros2_control_yaml("    has_acceleration_limits: true\n    max_acceleration: fast\n"));
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(yaml.path.path()));
  EXPECT_EQ(r.status, UrdfStatus::kBadLimit);
  // j6's max_acceleration is the file's last line: 1 + 5 joints x 5 + 3 (other_robot_joint) + 3.
  EXPECT_NE(r.error.find(yaml.path.path().string() + ":32: max_acceleration of joint 'j6' is 'fast'"),
            std::string::npos)
      << r.error;
  const TempFile negative(".neg.yaml", ros2_control_yaml("    has_acceleration_limits: true\n    max_acceleration: 0\n"));
  EXPECT_EQ(parse_urdf_chain(arm6_urdf(), arm6_with_yaml(negative.path.path())).status, UrdfStatus::kBadLimit);
  const TempFile missing(".missing.yaml", ros2_control_yaml("    has_acceleration_limits: true\n"));
  EXPECT_EQ(parse_urdf_chain(arm6_urdf(), arm6_with_yaml(missing.path.path())).status, UrdfStatus::kBadLimit);
}

TEST(UrdfImportLimits, YamlThatDoesNotParseOrIsNotRos2Control) {
  const TempFile broken(".yaml", "joint_limits:\n  j1: {has_acceleration_limits: true\n  j2: [\n");
  UrdfChainResult r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(broken.path.path()));
  EXPECT_EQ(r.status, UrdfStatus::kLimitsParseError);
  EXPECT_NE(r.error.find("does not parse as YAML"), std::string::npos) << r.error;
  const TempFile other(".other.yaml", "robot:\n  speed: 3\n");
  r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(other.path.path()));
  EXPECT_EQ(r.status, UrdfStatus::kLimitsParseError);
  EXPECT_NE(r.error.find("no `joint_limits` map"), std::string::npos) << r.error;
  r = parse_urdf_chain(arm6_urdf(), arm6_with_yaml(std::filesystem::path(::testing::TempDir()) / "none.yaml"));
  EXPECT_EQ(r.status, UrdfStatus::kFileNotFound);
}

// The refdata yaml is lbr_fri_ros2_stack's own form (degrees, keys A1..A7, no accelerations),
// not ros2_control's: it is refused, saying what was found.
TEST(UrdfImportLimits, RefdataLbrYamlIsNotRos2ControlForm) {
  CONCERTO_REQUIRE_SHARED_FILE(urdf, "refdata/urdf/kuka_experimental__lbr_iiwa_14_r820.urdf");
  CONCERTO_REQUIRE_SHARED_FILE(yaml, "refdata/urdf/lbr_fri_ros2_stack__iiwa14_joint_limits.yaml");
  UrdfChainRequest req;
  req.base_link = "base_link";
  req.tip_link = "tool0";
  req.joint_limits_file = yaml;
  const UrdfChainResult r = read_urdf_chain(urdf, req);
  EXPECT_EQ(r.status, UrdfStatus::kLimitsParseError);
  EXPECT_NE(r.error.find("found top-level key 'A1'"), std::string::npos) << r.error;
}

TEST(UrdfImportLimits, ExplicitAccelerationsAreChecked) {
  UrdfChainRequest req;
  req.base_link = "base_link";
  req.tip_link = "flange";
  req.acceleration_max = {{"j7", 1.0}};
  UrdfChainResult r = parse_urdf_chain(arm6_urdf(), req);
  EXPECT_EQ(r.status, UrdfStatus::kUnknownJoint);
  EXPECT_NE(r.error.find("'j7'"), std::string::npos) << r.error;
  for (const double bad : {0.0, -1.0, kInf, std::nan("")}) {
    req.acceleration_max = {{"j2", bad}};
    r = parse_urdf_chain(arm6_urdf(), req);
    EXPECT_EQ(r.status, UrdfStatus::kBadLimit) << bad;
    EXPECT_NE(r.error.find("'j2'"), std::string::npos) << r.error;
  }
}

TEST(UrdfImportLimits, ContinuousJointWithoutVelocityLimit) {
  std::string b = link("a") + link("b");
  b += joint("spin", "continuous", "a", "b", "0 0 0.1", "0 0 0", "0 0 1");
  UrdfChainRequest req;
  req.base_link = "a";
  req.tip_link = "b";
  req.acceleration_max = {{"spin", 1.0}};
  UrdfChainResult r = parse_urdf_chain(robot("spinner", b), req);
  EXPECT_EQ(r.status, UrdfStatus::kMissingLimit);
  EXPECT_NE(r.error.find("continuous joint 'spin' has no <limit velocity=...>"), std::string::npos) << r.error;
  r = parse_urdf_chain(robot("spinner", b), kinematics_only("a", "b"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.chain->joint(0)->velocity, kInf);
}

// ---- errors ------------------------------------------------------------------------------

void expect_error(const UrdfChainResult& r, UrdfStatus status, const std::string& text) {
  EXPECT_EQ(r.status, status) << to_string(r.status) << ": " << r.error;
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.chain.has_value());
  EXPECT_NE(r.error.find(text), std::string::npos) << r.error;
}

TEST(UrdfImportErrors, FileThatDoesNotParse) {
  expect_error(parse_urdf_chain("<robot name=\"x\"><link name=\"a\">", kinematics_only("a", "b"), "broken.urdf"),
               UrdfStatus::kParseError, "broken.urdf: does not parse as a URDF");
  // Well-formed XML, but a joint names a link that does not exist: urdfdom's reason is kept.
  const std::string dangling = robot("r", link("a") + joint("j", "fixed", "a", "ghost", "0 0 0", "0 0 0"));
  expect_error(parse_urdf_chain(dangling, kinematics_only("a", "ghost")), UrdfStatus::kParseError,
               "(urdfdom: Failed to build tree: child link [ghost] of joint [j] not found)");
  expect_error(parse_urdf_chain("not xml at all", kinematics_only("a", "b")), UrdfStatus::kParseError, "urdfdom");

}

TEST(UrdfImportErrors, FileNotFoundOrNotAFile) {
  const std::filesystem::path none = std::filesystem::path(::testing::TempDir()) / "no_such.urdf";
  expect_error(read_urdf_chain(none, kinematics_only("a", "b")), UrdfStatus::kFileNotFound, none.string());
  expect_error(read_urdf_chain(::testing::TempDir(), kinematics_only("a", "b")), UrdfStatus::kFileUnreadable,
               "directory");
}

// Both files are opened as the other readers open theirs: a FIFO, /dev/zero or a file above
// the cap is refused without blocking or reading it.
TEST(UrdfImportErrors, HostileFilesAreRefusedWithoutReading) {
  const test::TemporaryFifo fifo;
  ASSERT_TRUE(fifo.created());
  const auto [in_time, r] =
      fifo.run_with_deadline([&] { return read_urdf_chain(fifo.path(), kinematics_only("a", "b")); }, std::chrono::seconds(5));
  EXPECT_TRUE(in_time) << "read_urdf_chain blocked on a FIFO";
  EXPECT_EQ(r.status, UrdfStatus::kFileUnreadable);
  EXPECT_EQ(r.error, fifo.path().string() + ": is not a regular file (a FIFO)");
  expect_error(read_urdf_chain("/dev/zero", kinematics_only("a", "b")), UrdfStatus::kFileUnreadable,
               "/dev/zero: is not a regular file");
  const test::SparseFile huge(static_cast<std::uintmax_t>(kUrdfMaxBytes) + 1);
  ASSERT_TRUE(huge.created());
  expect_error(read_urdf_chain(huge.path(), kinematics_only("a", "b")), UrdfStatus::kFileUnreadable, "above the reader's cap");
  const TempFile urdf(".urdf", arm6_urdf());
  UrdfChainRequest req = arm6_with_yaml("/dev/zero");
  expect_error(read_urdf_chain(urdf.path.path(), req), UrdfStatus::kFileUnreadable, "/dev/zero: is not a regular file");
}

TEST(UrdfImportErrors, MissingLink) {
  expect_error(parse_urdf_chain(arm6_urdf(), kinematics_only("base_link", "tool9")), UrdfStatus::kLinkNotFound,
               "no link 'tool9' in robot 'arm6' (the tip)");
  expect_error(parse_urdf_chain(arm6_urdf(), kinematics_only("world", "tool0")), UrdfStatus::kLinkNotFound,
               "no link 'world' in robot 'arm6' (the base)");
}

TEST(UrdfImportErrors, TipNotBelowBase) {
  expect_error(parse_urdf_chain(arm6_urdf(), kinematics_only("flange", "base_link")), UrdfStatus::kTipNotBelowBase,
               "the tip 'base_link' is not below the base 'flange'");
  // Two fingers are siblings: neither is below the other.
  expect_error(parse_urdf_chain(arm7_hand_urdf(), kinematics_only("finger_left", "finger_right")),
               UrdfStatus::kTipNotBelowBase, "is not below the base 'finger_left'");
  expect_error(parse_urdf_chain(arm6_urdf(), kinematics_only("l3", "l3")), UrdfStatus::kTipNotBelowBase,
               "is the base");
}

// prefix followed by i, appended: GCC 12's -Wrestrict misfires at -O3 on "l" + std::string&&.
std::string numbered(const char* prefix, int i) {
  std::string name(prefix);
  name.append(std::to_string(i));
  return name;
}

TEST(UrdfImportErrors, MoreJointsThanTheCapacity) {
  UrdfChainRequest req = kinematics_only("base", "tcp");
  req.max_joints = 6;
  expect_error(parse_urdf_chain(arm7_hand_urdf(), req), UrdfStatus::kTooManyJoints,
               "more than 6 moving joints on the path from 'base' to 'tcp' (the capacity asked for); the first beyond "
               "it is 'joint7'");
  req.max_joints = 7;
  EXPECT_TRUE(parse_urdf_chain(arm7_hand_urdf(), req).ok());
  // More URDF joints on the path than a chain holds (kUrdfMaxSegments).
  std::string b = link("l0");
  for (int i = 1; i <= kUrdfMaxSegments + 1; ++i) {
    b += link(numbered("l", i));
    b += joint(numbered("j", i), i == 1 ? "revolute" : "fixed", numbered("l", i - 1), numbered("l", i), "0 0 0.01", "0 0 0", "0 0 1", i == 1 ? "lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"" : "");
  }
  expect_error(parse_urdf_chain(robot("long", b), kinematics_only("l0", "l33")), UrdfStatus::kTooManySegments,
               "33 joints on the path from 'l0' to 'l33', more than the capacity of 32 segments");
  EXPECT_TRUE(parse_urdf_chain(robot("long", b), kinematics_only("l0", "l32")).ok());
}

std::string arm_with(const std::string& type, const std::string& extra_links = "", const std::string& extra = "") {
  std::string b = link("base") + link("l1") + link("l2") + extra_links;
  b += joint("j1", "revolute", "base", "l1", "0 0 0.1", "0 0 0", "0 0 1",
             "lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"");
  b += joint("odd_joint", type, "l1", "l2", "0 0 0.2", "0 0 0", "0 0 1",
             "lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"", extra);
  return robot("odd", b);
}

TEST(UrdfImportErrors, UnsupportedJointOnThePathIsNamed) {
  expect_error(parse_urdf_chain(arm_with("floating"), kinematics_only("base", "l2")), UrdfStatus::kUnsupportedJoint,
               "joint 'odd_joint' on the path is floating");
  expect_error(parse_urdf_chain(arm_with("planar"), kinematics_only("base", "l2")), UrdfStatus::kUnsupportedJoint,
               "joint 'odd_joint' on the path is planar");
  expect_error(parse_urdf_chain(arm_with("revolute", "", "    <mimic joint=\"j1\"/>\n"), kinematics_only("base", "l2")),
               UrdfStatus::kUnsupportedJoint, "joint 'odd_joint' on the path mimics joint 'j1'");
  // Off the path they are ignored: the chain to l1 holds j1 only.
  const UrdfChainResult r = parse_urdf_chain(arm_with("floating"), kinematics_only("base", "l1"));
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.names, std::vector<std::string>{"j1"});
}

TEST(UrdfImportErrors, NoMovingJointOrZeroAxisNamesIt) {
  const std::string fixed_only = robot("f", link("a") + link("b") + joint("weld", "fixed", "a", "b", "0 0 1", "0 0 0"));
  expect_error(parse_urdf_chain(fixed_only, kinematics_only("a", "b")), UrdfStatus::kNoMovingJoint,
               "no moving joint on the path from 'a' to 'b' (1 fixed joints)");
  std::string b = link("a") + link("b");
  b += joint("limp", "revolute", "a", "b", "0 0 0", "0 0 0", "0 0 0", "lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"");
  expect_error(parse_urdf_chain(robot("z", b), kinematics_only("a", "b")), UrdfStatus::kBadJoint,
               "the axis of moving joint 'limp' is zero (length below 1e-12)");
}

TEST(UrdfImportErrors, ReversedLimitsAreRefused) {
  std::string b = link("a") + link("b");
  b += joint("twisted", "revolute", "a", "b", "0 0 0", "0 0 0", "0 0 1", "lower=\"1\" upper=\"-1\" velocity=\"1\" effort=\"1\"");
  expect_error(parse_urdf_chain(robot("z", b), kinematics_only("a", "b")), UrdfStatus::kBadJoint,
               "joint 'twisted': lower limit 1 is above upper limit -1");
}

TEST(UrdfImport, StatusNames) {
  EXPECT_STREQ(to_string(UrdfStatus::kOk), "ok");
  EXPECT_STREQ(to_string(UrdfStatus::kTipNotBelowBase), "the tip is not below the base");
  EXPECT_STREQ(to_string(UrdfStatus::kMissingLimit), "missing limit");
  EXPECT_STREQ(to_string(static_cast<UrdfStatus>(200)), "unknown");
}

// ---- the chain table: written, read back ---------------------------------------------------

void expect_same_chain(const SerialChain<kUrdfMaxSegments>& a, const SerialChain<kChainFileMaxSegments>& b) {
  ASSERT_EQ(a.segment_count, b.segment_count);
  for (int i = 0; i < a.segment_count; ++i) {
    SCOPED_TRACE("segment " + std::to_string(i));
    const ChainSegment& x = a.segments[static_cast<std::size_t>(i)];
    const ChainSegment& y = b.segments[static_cast<std::size_t>(i)];
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.xyz, y.xyz);
    EXPECT_EQ(x.rpy, y.rpy);
    EXPECT_EQ(x.axis, y.axis);
    if (x.type == JointType::kFixed) continue;  // a table's fixed row stores 0 limits
    EXPECT_EQ(x.lower, y.lower);
    EXPECT_EQ(x.upper, y.upper);
    EXPECT_EQ(x.velocity, y.velocity);
  }
}

TEST(UrdfChainTable, WriteChainReadsBackExactly) {
  for (const auto& [urdf, tip] : std::vector<std::pair<std::string, std::string>>{
           {arm6_urdf(), "tool0"}, {arm7_hand_urdf(), "finger_left"}, {rail_arm_urdf(), "r6"}}) {
    const std::string base = urdf.find("base_link") != std::string::npos ? "base_link"
                             : urdf.find("floor") != std::string::npos ? "floor"
                                                                       : "base";
    const UrdfChainResult r = parse_urdf_chain(urdf, kinematics_only(base, tip));
    ASSERT_TRUE(r.ok()) << r.error;
    std::ostringstream text;
    std::string error;
    ASSERT_EQ(write_chain(text, *r.chain, r.names, error), ChainFileStatus::kOk) << error;
    const ChainFileResult back = parse_chain_text(text.str());
    ASSERT_TRUE(back.ok()) << back.error << "\n" << text.str();
    EXPECT_EQ(back.names, r.names);
    expect_same_chain(*r.chain, *back.chain);
  }
}

TEST(UrdfChainTable, WriteChainRefusesNamesARowCannotHold) {
  const UrdfChainResult r = parse_urdf_chain(arm6_urdf(), kinematics_only("base_link", "flange"));
  ASSERT_TRUE(r.ok());
  for (const std::string bad : {"has blank", "#comment", "", "tab\there"}) {
    std::vector<std::string> names = r.names;
    names[2] = bad;
    std::ostringstream out;
    std::string error;
    EXPECT_EQ(write_chain(out, *r.chain, names, error), ChainFileStatus::kUnwritableName) << bad;
    EXPECT_NE(error.find("segment 3"), std::string::npos) << error;
    EXPECT_TRUE(out.str().empty());
  }
  std::vector<std::string> names = r.names;
  names[3] = names[1];
  std::ostringstream out;
  std::string error;
  EXPECT_EQ(write_chain(out, *r.chain, names, error), ChainFileStatus::kDuplicateName);
}

// ---- the tool ----------------------------------------------------------------------------

const std::string kTool = CONCERTO_URDF_PATH;

TEST(ConcertoUrdfTool, ChainPrintsATableThatReadsBackToTheSameChain) {
  const TempFile urdf(".urdf", arm6_urdf());
  const test::ToolRun run = test::run_tool(
      kTool, {urdf.path.path().string(), "--base", "base_link", "--tip", "tool0", "--chain", "--acceleration", "j1=1",
              "--acceleration", "j2=2", "--acceleration", "j3=3", "--acceleration", "j4=4", "--acceleration", "j5=5",
              "--acceleration", "j6=6.5"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("#   j6 6.5\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\nj4 continuous "), std::string::npos) << run.out;
  const TempFile table(".chain", run.out);
  const ChainFileResult back = read_chain_file(table.path.path());
  ASSERT_TRUE(back.ok()) << back.error;
  const UrdfChainResult direct = parse_urdf_chain(arm6_urdf(), kinematics_only("base_link", "tool0"));
  ASSERT_TRUE(direct.ok());
  EXPECT_EQ(back.names, direct.names);
  expect_same_chain(*direct.chain, *back.chain);
}

TEST(ConcertoUrdfTool, RefdataChainReadsBack) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/urdf/bullet3__pybullet_data_kuka_iiwa_model.urdf");
  const test::ToolRun run =
      test::run_tool(kTool, {file.string(), "--base", "lbr_iiwa_link_0", "--tip", "lbr_iiwa_link_7", "--chain", "--no-limits"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const ChainFileResult back = parse_chain_text(run.out);
  ASSERT_TRUE(back.ok()) << back.error;
  const UrdfChainResult direct = read_urdf_chain(file, kinematics_only("lbr_iiwa_link_0", "lbr_iiwa_link_7"));
  ASSERT_TRUE(direct.ok());
  expect_same_chain(*direct.chain, *back.chain);
}

TEST(ConcertoUrdfTool, BadInputExitsNonZeroWithTheReason) {
  const TempFile urdf(".urdf", arm6_urdf());
  const std::string f = urdf.path.path().string();
  struct Case {
    std::vector<std::string> args;
    int exit_code;
    std::string reason;
  };
  const std::vector<Case> cases{
      {{f, "--base", "base_link", "--tip", "nowhere", "--chain", "--no-limits"}, 1, "no link 'nowhere'"},
      {{f, "--base", "base_link", "--tip", "tool0", "--chain"}, 1, "moving joint 'j1' has no acceleration limit"},
      {{f, "--base", "base_link", "--tip", "tool0", "--header", "kArm", "--limits", f}, 1,
       "not a ros2_control joint_limits file: no `joint_limits` map at the top or under <node>: ros__parameters: (found "
       "a scalar)"},
      {{f, "--base", "flange", "--tip", "l1", "--header", "kArm", "--no-limits"}, 1, "is not below the base"},
      {{f + ".none", "--base", "a", "--tip", "b", "--chain", "--no-limits"}, 1, "no such file"},
      {{f, "--tip", "tool0", "--chain"}, 2, "--base LINK and --tip LINK are required"},
      {{f, "--base", "base_link", "--tip", "tool0"}, 2, "give exactly one of --chain and --header NAME"},
      {{f, "--base", "base_link", "--tip", "tool0", "--header", "3rd-arm", "--no-limits"}, 2, "C++ identifier"},
      {{f, "--base", "base_link", "--tip", "tool0", "--chain", "--acceleration", "j1"}, 2, "JOINT=VALUE"},
      {{f, "--base", "base_link", "--tip", "tool0", "--chain", "--no-limits", "--acceleration", "j1=2"}, 2,
       "--no-limits excludes"},
      {{f, "--base", "base_link", "--tip", "tool0", "--chain", "--frobnicate"}, 2, "unknown option '--frobnicate'"},
      {{"--base", "base_link"}, 2, "missing FILE"},
  };
  for (const Case& c : cases) {
    const test::ToolRun run = test::run_tool(kTool, c.args);
    EXPECT_EQ(run.exit_code, c.exit_code) << run.err;
    EXPECT_NE(run.err.find(c.reason), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
}

TEST(ConcertoUrdfTool, HeaderNamesTheConstantsAndCarriesTheAccelerations) {
  const TempFile urdf(".urdf", arm6_urdf());
  const test::ToolRun run = test::run_tool(
      kTool, {urdf.path.path().string(), "--base", "base_link", "--tip", "flange", "--header", "kArm6", "--acceleration",
              "j1=1", "--acceleration", "j2=2", "--acceleration", "j3=3", "--acceleration", "j4=4", "--acceleration",
              "j5=5", "--acceleration", "j6=6"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("inline constexpr SerialChain<6> kArm6{"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("inline constexpr std::array<double, 6> kArm6AccelerationMax{1, 2, 3, 4, 5, 6};"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(), 3.2},  // j4"),
            std::string::npos)
      << run.out;
}

// A joint name is only ever a comment in the header: one ending in a backslash (which would
// splice the next row into the comment) or holding control bytes is written harmless.
TEST(ConcertoUrdfTool, HeaderCommentsCannotSwallowCode) {
  std::string b = link("a") + link("b");
  b += joint("evil\\", "revolute", "a", "b", "0 0 0.1", "0 0 0", "0 0 1",
             "lower=\"-1\" upper=\"1\" velocity=\"1\" effort=\"1\"");
  const TempFile urdf(".urdf", robot("r", b));
  const test::ToolRun run =
      test::run_tool(kTool, {urdf.path.path().string(), "--base", "a", "--tip", "b", "--header", "kEvil", "--no-limits"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.out.find('\\'), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("},  // evil?\n"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace concerto::io
