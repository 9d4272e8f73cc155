// ChainKinematics against the KDL reference tables in refdata/kinematics and against Orocos
// KDL itself at test time on seeded random configurations; configure() errors.
#include "concerto/kinematics/chain_kinematics.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include "concerto/io/chain_file.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"
#include "support/kdl_chain.hpp"
#include "support/kdl_compare.hpp"
#include "support/kinematics_reference.hpp"
#include "support/shared_data.hpp"

namespace concerto {
namespace {

// Tolerances of the brief: KDL and concerto agree to rounding (a few ulp of ~1 m) on
// poses; Jacobian entries sum more products, so they get more room.
constexpr double kPoseTolerance = 1e-12;
constexpr double kJacobianTolerance = 1e-10;
constexpr int kRandomSamples = 1000;

using test::all_near;
using test::to_matrix;

// The comparison itself must be able to fail: beyond the tolerance, NaN, wrong size.
TEST(ChainKinematicsHelpers, AllNearCanFail) {
  const Eigen::Matrix4d a = Eigen::Matrix4d::Random();
  Eigen::Matrix4d b = a;
  EXPECT_TRUE(all_near(a, b, 0.0));
  b(2, 3) += 2e-12;
  EXPECT_FALSE(all_near(a, b, kPoseTolerance));
  b(2, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(all_near(a, b, 1.0));
  EXPECT_FALSE(all_near(Eigen::MatrixXd(a), Eigen::MatrixXd::Zero(3, 3), 1.0));
}

template <int kMaxSegments>
std::vector<Eigen::VectorXd> random_configurations(const SerialChain<kMaxSegments>& chain, int count,
                                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    Eigen::VectorXd q(chain.joint_count());
    for (int j = 0; j < chain.joint_count(); ++j) {
      const ChainSegment& s = *chain.joint(j);
      q[j] = std::uniform_real_distribution<double>(s.lower, s.upper)(rng);
    }
    out.push_back(q);
  }
  return out;
}

std::string describe(const Eigen::VectorXd& q) {
  std::ostringstream s;
  s.precision(17);
  s << "q = " << q.transpose();
  return s.str();
}

// Flange pose and Jacobian of concerto against KDL's recursive solvers on random
// configurations within the joint limits.
template <int kDof, int kMaxSegments>
void expect_matches_kdl(const SerialChain<kMaxSegments>& chain, std::uint64_t seed) {
  ChainKinematics<kDof> kin;
  ASSERT_EQ(kin.configure(chain), ChainStatus::kOk);
  const int n = chain.joint_count();
  ASSERT_EQ(kin.dof(), n);
  const KDL::Chain kdl = test::make_kdl_chain(chain);
  ASSERT_EQ(static_cast<int>(kdl.getNrOfJoints()), n);
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac_solver(kdl);
  KDL::JntArray q_kdl(static_cast<unsigned>(n));
  KDL::Jacobian jac(static_cast<unsigned>(n));
  KDL::Frame pose;
  for (const Eigen::VectorXd& q : random_configurations(chain, kRandomSamples, seed)) {
    q_kdl.data = q;
    ASSERT_GE(fk.JntToCart(q_kdl, pose), 0);
    ASSERT_EQ(jac_solver.JntToJac(q_kdl, jac), 0);
    kin.update(q);
    ASSERT_TRUE(all_near(to_matrix(kin.flange()), to_matrix(pose), kPoseTolerance)) << describe(q);
    ASSERT_TRUE(all_near(kin.flange_jacobian().leftCols(n), jac.data, kJacobianTolerance)) << describe(q);
  }
}

template <int kMaxSegments>
void expect_matches_reference(const SerialChain<kMaxSegments>& chain, const std::filesystem::path& file) {
  const std::vector<test::KinematicsSample> samples = test::read_kinematics_reference(file, 7);
  ASSERT_EQ(samples.size(), 20u) << file;
  ChainKinematics<7> kin;
  ASSERT_EQ(kin.configure(chain), ChainStatus::kOk);
  for (const test::KinematicsSample& s : samples) {
    kin.update(s.q);
    EXPECT_TRUE(all_near(to_matrix(kin.flange()), s.pose, kPoseTolerance)) << describe(s.q);
    EXPECT_TRUE(all_near(kin.flange_jacobian(), s.jacobian, kJacobianTolerance)) << describe(s.q);
  }
}

TEST(ChainKinematicsReference, Iiwa14MatchesKdlTable) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/iiwa14.txt");
  expect_matches_reference(robots::kKukaIiwa14, file);
}

TEST(ChainKinematicsReference, Lwr4MatchesKdlTable) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/lwr4.txt");
  expect_matches_reference(robots::kKukaLwr4, file);
}

TEST(ChainKinematicsKdl, Iiwa14RandomConfigurations) { expect_matches_kdl<7>(robots::kKukaIiwa14, 0x11a14); }

TEST(ChainKinematicsKdl, Lwr4RandomConfigurations) { expect_matches_kdl<7>(robots::kKukaLwr4, 0x1a4); }

// The constexpr robot tables must be the refdata chain files, field by field and exactly.
template <int kMaxSegments>
void expect_same_chain(const SerialChain<kMaxSegments>& board, const std::filesystem::path& file) {
  const io::ChainFileResult parsed = io::read_chain_file(file);
  ASSERT_TRUE(parsed.ok()) << parsed.error;
  ASSERT_EQ(parsed.chain->segment_count, board.segment_count);
  for (int i = 0; i < board.segment_count; ++i) {
    const ChainSegment& a = board.segments[static_cast<std::size_t>(i)];
    const ChainSegment& b = parsed.chain->segments[static_cast<std::size_t>(i)];
    SCOPED_TRACE("segment " + parsed.names[static_cast<std::size_t>(i)]);
    EXPECT_EQ(a.type, b.type);
    EXPECT_EQ(a.xyz, b.xyz);
    EXPECT_EQ(a.rpy, b.rpy);
    EXPECT_EQ(a.axis, b.axis);
    EXPECT_EQ(a.lower, b.lower);
    EXPECT_EQ(a.upper, b.upper);
    EXPECT_EQ(a.velocity, b.velocity);
  }
}

TEST(RobotDescriptions, Iiwa14EqualsChainFile) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/iiwa14.chain");
  expect_same_chain(robots::kKukaIiwa14, file);
}

TEST(RobotDescriptions, Lwr4EqualsChainFile) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/lwr4.chain");
  expect_same_chain(robots::kKukaLwr4, file);
}

ChainSegment revolute(std::array<double, 3> xyz, std::array<double, 3> rpy, std::array<double, 3> axis) {
  return {JointType::kRevolute, xyz, rpy, axis, -3.0, 3.0, 1.0};
}
ChainSegment prismatic(std::array<double, 3> xyz, std::array<double, 3> rpy, std::array<double, 3> axis) {
  return {JointType::kPrismatic, xyz, rpy, axis, -0.25, 0.4, 0.5};
}
ChainSegment fixed(std::array<double, 3> xyz, std::array<double, 3> rpy) {
  return {JointType::kFixed, xyz, rpy, {1, 0, 0}, 0, 0, 0};
}

// Every code path of configure()/update(): principal axes both ways, general axes (not
// unit length), prismatic joints, nonzero rpy on moving and fixed segments, fixed segments
// in the middle (two in a row), at the start and at the tip.
constexpr int kMixedSegments = 12;
SerialChain<kMixedSegments> mixed_chain() {
  SerialChain<kMixedSegments> c;
  const std::vector<ChainSegment> s{
      fixed({0.02, -0.03, 0.05}, {0.0, 0.0, 0.4}),
      revolute({0.1, 0.0, 0.2}, {0.1, -0.2, 0.3}, {0, 0, 1}),
      fixed({0.05, 0.02, 0.1}, {0.3, 0.4, -0.5}),
      prismatic({0.0, 0.1, 0.0}, {0, 0, 0}, {0.3, -0.5, 0.8}),
      revolute({0.0, 0.0, 0.15}, {-0.7, 0.2, 1.1}, {1, 2, 3}),
      fixed({0.01, 0.0, 0.0}, {0, 0, 0}),
      fixed({0.0, 0.0, 0.07}, {0.0, 1.2, 0.0}),
      revolute({0.0, 0.05, 0.1}, {0, 0, 0}, {0, -1, 0}),
      prismatic({0.03, 0.0, 0.0}, {0.5, 0, 0}, {1, 0, 0}),
      revolute({0.0, 0.0, 0.12}, {0.2, -0.3, 0.1}, {-1, 0, 0}),
      revolute({0.0, 0.0, 0.0}, {0, 0, 0}, {0, 0, -1}),
      fixed({0.0, 0.01, 0.09}, {0.6, -0.1, 0.9}),
  };
  for (const ChainSegment& seg : s) c.segments[static_cast<std::size_t>(c.segment_count++)] = seg;
  return c;
}

// The mixed chain without its tip segment, so the last segment is a moving joint.
SerialChain<kMixedSegments> mixed_chain_ending_in_joint() {
  SerialChain<kMixedSegments> c = mixed_chain();
  --c.segment_count;
  return c;
}

TEST(ChainKinematicsKdl, MixedChainRandomConfigurations) {
  expect_matches_kdl<8>(mixed_chain(), 0x5eed);
  expect_matches_kdl<8>(mixed_chain_ending_in_joint(), 0x5eee);
}

TEST(ChainKinematicsKdl, LargerCapacityLeavesExtraColumnsZero) {
  ChainKinematics<16> kin;
  ASSERT_EQ(kin.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  const Eigen::VectorXd q = random_configurations(robots::kKukaIiwa14, 1, 3)[0];
  kin.update(q);
  EXPECT_TRUE(kin.flange_jacobian().rightCols<9>().isZero(0.0));
  ChainKinematics<7> exact;
  ASSERT_EQ(exact.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  exact.update(q);
  EXPECT_TRUE(all_near(kin.flange_jacobian().leftCols<7>(), exact.flange_jacobian(), 0.0));
  EXPECT_TRUE(all_near(to_matrix(kin.flange()), to_matrix(exact.flange()), 0.0));
}

// Indices of the moving segments: joint j is KDL segment moving[j], whose tip (KDL
// segment number moving[j] + 1) is link_frame(j).
template <int kMaxSegments>
std::vector<int> moving_segments(const SerialChain<kMaxSegments>& chain) {
  std::vector<int> out;
  for (int i = 0; i < chain.segment_count; ++i)
    if (chain.segments[static_cast<std::size_t>(i)].type != JointType::kFixed) out.push_back(i);
  return out;
}

// Link frames, joint axes and origins, and point Jacobians against KDL's segment frames
// and KDL's Jacobian solver stopped at a segment (reference point: that segment's tip),
// moved to an offset point with changeRefPoint.
template <int kMaxSegments>
void expect_links_match_kdl(const SerialChain<kMaxSegments>& chain, std::uint64_t seed) {
  ChainKinematics<8> kin;
  ASSERT_EQ(kin.configure(chain), ChainStatus::kOk);
  const int n = chain.joint_count();
  const std::vector<int> moving = moving_segments(chain);
  const KDL::Chain kdl = test::make_kdl_chain(chain);
  KDL::ChainFkSolverPos_recursive fk(kdl);
  KDL::ChainJntToJacSolver jac_solver(kdl);
  KDL::JntArray q_kdl(static_cast<unsigned>(n));
  KDL::Jacobian jac(static_cast<unsigned>(n));
  std::vector<KDL::Frame> frames(kdl.getNrOfSegments());
  const Eigen::Vector3d offset(0.05, -0.02, 0.11);  // in link coordinates, m
  typename ChainKinematics<8>::Jacobian ours;
  for (const Eigen::VectorXd& q : random_configurations(chain, 200, seed)) {
    q_kdl.data = q;
    ASSERT_GE(fk.JntToCart(q_kdl, frames), 0);
    kin.update(q);
    for (int j = 0; j < n; ++j) {
      SCOPED_TRACE("joint " + std::to_string(j) + ", " + describe(q));
      const int seg = moving[static_cast<std::size_t>(j)];
      const KDL::Frame& link = frames[static_cast<std::size_t>(seg)];
      ASSERT_TRUE(all_near(to_matrix(kin.link_frame(j)), to_matrix(link), kPoseTolerance));

      // The joint's axis and a point on it, from the frame before the segment.
      const KDL::Frame before = seg == 0 ? KDL::Frame::Identity() : frames[static_cast<std::size_t>(seg - 1)];
      const KDL::Joint& joint = kdl.getSegment(static_cast<unsigned>(seg)).getJoint();
      const KDL::Vector axis = before.M * joint.JointAxis();
      const KDL::Vector point = before * joint.JointOrigin();
      ASSERT_TRUE(all_near(kin.joint_axis(j), Eigen::Vector3d(axis.x(), axis.y(), axis.z()), kPoseTolerance));
      const Eigen::Vector3d off_axis = kin.joint_origin(j) - Eigen::Vector3d(point.x(), point.y(), point.z());
      ASSERT_LE(off_axis.cross(kin.joint_axis(j)).norm(), kPoseTolerance);
      EXPECT_EQ(kin.prismatic(j), chain.segments[static_cast<std::size_t>(seg)].type == JointType::kPrismatic);

      KDL::SetToZero(jac);
      ASSERT_EQ(jac_solver.JntToJac(q_kdl, jac, seg + 1), 0);
      kin.point_jacobian(j, kin.link_frame(j).origin, ours);
      ASSERT_TRUE(all_near(ours.leftCols(n), jac.data, kJacobianTolerance));
      ASSERT_TRUE(ours.rightCols(8 - n).isZero(0.0));

      const Eigen::Vector3d p = kin.link_frame(j).apply(offset);
      const Eigen::Vector3d shift = p - kin.link_frame(j).origin;
      jac.changeRefPoint(KDL::Vector(shift.x(), shift.y(), shift.z()));
      kin.point_jacobian(j, p, ours);
      ASSERT_TRUE(all_near(ours.leftCols(n), jac.data, kJacobianTolerance));
    }
  }
}

TEST(ChainKinematicsKdl, LinkFramesAndPointJacobiansMixedChain) { expect_links_match_kdl(mixed_chain(), 0x11); }

TEST(ChainKinematicsKdl, LinkFramesAndPointJacobiansIiwa14) { expect_links_match_kdl(robots::kKukaIiwa14, 0x12); }

// The point Jacobian of the last link at the flange origin is the flange Jacobian.
TEST(ChainKinematics, PointJacobianAtFlangeIsFlangeJacobian) {
  ChainKinematics<7> kin;
  ASSERT_EQ(kin.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  const Eigen::VectorXd q = random_configurations(robots::kKukaIiwa14, 1, 9)[0];
  kin.update(q);
  ChainKinematics<7>::Jacobian j;
  kin.point_jacobian(6, kin.flange().origin, j);
  EXPECT_TRUE(all_near(j, kin.flange_jacobian(), 1e-15));
}

TEST(ChainKinematicsConfigure, NoMovingJoint) {
  SerialChain<3> c;
  c.segments[0] = fixed({0, 0, 0.1}, {0, 0, 0});
  c.segments[1] = fixed({0, 0.1, 0}, {0.2, 0, 0});
  c.segment_count = 2;
  ChainKinematics<7> kin;
  EXPECT_EQ(kin.configure(c), ChainStatus::kEmpty);
  EXPECT_EQ(kin.dof(), 0);
  c.segment_count = 0;
  EXPECT_EQ(kin.configure(c), ChainStatus::kEmpty);
}

TEST(ChainKinematicsConfigure, ZeroAxis) {
  SerialChain<7> c = robots::kKukaLwr4;
  c.segments[3].axis = {0, 0, 0};
  ChainKinematics<7> kin;
  EXPECT_EQ(kin.configure(c), ChainStatus::kBadAxis);
  c.segments[3].axis = {1e-13, 0, 0};
  EXPECT_EQ(kin.configure(c), ChainStatus::kBadAxis);
  c.segments[3].type = JointType::kPrismatic;
  EXPECT_EQ(kin.configure(c), ChainStatus::kBadAxis);
  // A fixed segment's axis is unused.
  c.segments[3] = fixed({0, 0, 0.2}, {0, 0, 0});
  c.segments[3].axis = {0, 0, 0};
  EXPECT_EQ(kin.configure(c), ChainStatus::kOk);
  EXPECT_EQ(kin.dof(), 6);
}

// Issue 15 A: an axis is a direction whatever its length. Huge axes, whose plain norm
// overflows (1e154^2 * 3 > DBL_MAX: normalize() then gave zero and the joint turned about
// -x), give the same kinematics as the axis written small; revolute and prismatic alike.
TEST(ChainKinematicsConfigure, HugeAxesGiveTheirDirection) {
  constexpr double kMax = std::numeric_limits<double>::max();
  struct Case {
    std::array<double, 3> huge;
    std::array<double, 3> small;  // the same direction
  };
  const Case cases[] = {
      {{1e154, 1e154, 1e154}, {1.0, 1.0, 1.0}},
      {{kMax, 0.0, 0.0}, {1.0, 0.0, 0.0}},
      {{0.0, -kMax, 0.0}, {0.0, -1.0, 0.0}},
      {{-kMax, -kMax, -kMax}, {-1.0, -1.0, -1.0}},
      {{0.0, 1e300, -1e300}, {0.0, 1.0, -1.0}},
      {{3e200, 4e200, 0.0}, {3.0, 4.0, 0.0}},
  };
  const Eigen::VectorXd q = random_configurations(robots::kKukaLwr4, 1, 0x15a)[0];
  for (const JointType type : {JointType::kRevolute, JointType::kPrismatic}) {
    for (const Case& c : cases) {
      SerialChain<7> huge = robots::kKukaLwr4;
      huge.segments[3].type = type;
      huge.segments[3].axis = c.huge;
      SerialChain<7> small = huge;
      small.segments[3].axis = c.small;
      ChainKinematics<7> a;
      ChainKinematics<7> b;
      ASSERT_EQ(a.configure(huge), ChainStatus::kOk);
      ASSERT_EQ(b.configure(small), ChainStatus::kOk);
      EXPECT_EQ(a.failed_segment(), -1);
      a.update(q);
      b.update(q);
      EXPECT_TRUE(all_near(a.joint_axis(3), b.joint_axis(3), 1e-15)) << c.huge[0] << " " << c.huge[1];
      EXPECT_NEAR(a.joint_axis(3).norm(), 1.0, 1e-15);
      EXPECT_TRUE(all_near(to_matrix(a.flange()), to_matrix(b.flange()), 1e-15));
      EXPECT_TRUE(all_near(a.flange_jacobian(), b.flange_jacobian(), 1e-15));
    }
  }
}

// Axes too short to give a direction (zero, below 1e-12, denormal) and non-finite ones are
// refused, and failed_segment() names the segment; fixed segments' axes are never read.
TEST(ChainKinematicsConfigure, ShortAndNonFiniteAxesAreRefusedNamingTheSegment) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const double denormal = std::numeric_limits<double>::denorm_min();
  struct Case {
    std::array<double, 3> axis;
    ChainStatus status;
  };
  const Case cases[] = {
      {{0.0, 0.0, 0.0}, ChainStatus::kBadAxis},
      {{-0.0, 0.0, -0.0}, ChainStatus::kBadAxis},
      {{9.9e-13, 0.0, 0.0}, ChainStatus::kBadAxis},
      {{5e-13, 5e-13, 5e-13}, ChainStatus::kBadAxis},  // 8.7e-13 long
      {{denormal, 0.0, 0.0}, ChainStatus::kBadAxis},
      {{1e-310, -1e-310, 1e-310}, ChainStatus::kBadAxis},
      {{1e-200, 1e-200, 0.0}, ChainStatus::kBadAxis},  // squares underflow to 0
      {{nan, 0.0, 1.0}, ChainStatus::kNotFinite},
      {{0.0, inf, 0.0}, ChainStatus::kNotFinite},
      {{-inf, 0.0, 0.0}, ChainStatus::kNotFinite},
  };
  for (const Case& c : cases) {
    SerialChain<8> chain = robots::kKukaIiwa14;
    chain.segments[5].axis = c.axis;
    ChainKinematics<7> kin;
    EXPECT_EQ(kin.configure(chain), c.status) << c.axis[0] << " " << c.axis[1] << " " << c.axis[2];
    EXPECT_EQ(kin.failed_segment(), 5);
    EXPECT_EQ(kin.dof(), 0);
  }
  // Just long enough: kept, as its direction.
  SerialChain<8> chain = robots::kKukaIiwa14;
  chain.segments[5].axis = {1e-12, 0.0, 1e-12};
  ChainKinematics<7> kin;
  ASSERT_EQ(kin.configure(chain), ChainStatus::kOk);
  EXPECT_EQ(kin.failed_segment(), -1);
  chain.segments[5].axis = {1.0, 0.0, 1.0};
  ChainKinematics<7> reference;
  ASSERT_EQ(reference.configure(chain), ChainStatus::kOk);
  EXPECT_TRUE(all_near(kin.joint_axis(5), reference.joint_axis(5), 1e-16));
}

// Every failure names its segment: the geometry, the capacity; none for an empty chain.
TEST(ChainKinematicsConfigure, FailedSegmentOfEachFailure) {
  ChainKinematics<7> kin;
  SerialChain<8> c = robots::kKukaIiwa14;
  c.segments[7].xyz[0] = std::numeric_limits<double>::infinity();  // the fixed tip
  EXPECT_EQ(kin.configure(c), ChainStatus::kNotFinite);
  EXPECT_EQ(kin.failed_segment(), 7);
  ChainKinematics<6> six;
  EXPECT_EQ(six.configure(robots::kKukaIiwa14), ChainStatus::kTooManyJoints);
  EXPECT_EQ(six.failed_segment(), 6);  // the seventh moving joint
  SerialChain<3> empty;
  EXPECT_EQ(kin.configure(empty), ChainStatus::kEmpty);
  EXPECT_EQ(kin.failed_segment(), -1);
  EXPECT_EQ(kin.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  EXPECT_EQ(kin.failed_segment(), -1);
}

TEST(ChainKinematicsConfigure, TooManyJoints) {
  ChainKinematics<6> six;
  EXPECT_EQ(six.configure(robots::kKukaIiwa14), ChainStatus::kTooManyJoints);
  ChainKinematics<7> seven;
  EXPECT_EQ(seven.configure(robots::kKukaIiwa14), ChainStatus::kOk);
  EXPECT_EQ(seven.dof(), 7);
}

TEST(ChainKinematicsConfigure, NotFiniteGeometry) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  ChainKinematics<7> kin;
  SerialChain<8> c = robots::kKukaIiwa14;
  c.segments[2].xyz[1] = nan;
  EXPECT_EQ(kin.configure(c), ChainStatus::kNotFinite);
  c = robots::kKukaIiwa14;
  c.segments[7].rpy[0] = inf;  // the fixed tip
  EXPECT_EQ(kin.configure(c), ChainStatus::kNotFinite);
  c = robots::kKukaIiwa14;
  c.segments[4].axis[2] = nan;
  EXPECT_EQ(kin.configure(c), ChainStatus::kNotFinite);
  c = robots::kKukaIiwa14;
  c.segments[0].rpy[2] = -inf;
  EXPECT_EQ(kin.configure(c), ChainStatus::kNotFinite);
}

// A failed configure() leaves no stale chain behind: dof() is 0 until a good one.
TEST(ChainKinematicsConfigure, FailureAfterSuccessResets) {
  ChainKinematics<7> kin;
  ASSERT_EQ(kin.configure(robots::kKukaLwr4), ChainStatus::kOk);
  SerialChain<7> c = robots::kKukaLwr4;
  c.segments[6].axis = {0, 0, 0};
  EXPECT_EQ(kin.configure(c), ChainStatus::kBadAxis);
  EXPECT_EQ(kin.dof(), 0);
}

}  // namespace
}  // namespace concerto
