// The concerto-kin host tool run as a process: its printed pose and Jacobian against the KDL
// reference tables, its error exits and its --help.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "support/kinematics_reference.hpp"
#include "support/run_tool.hpp"
#include "support/shared_data.hpp"

namespace concerto {
namespace {

using ::testing::HasSubstr;

constexpr double kPoseTolerance = 1e-12;
constexpr double kJacobianTolerance = 1e-10;

using RunResult = test::ToolRun;

RunResult run_tool(const std::vector<std::string>& args) { return test::run_tool(CONCERTO_KIN_PATH, args); }

std::vector<std::string> to_args(const std::filesystem::path& chain, const Eigen::VectorXd& q) {
  std::vector<std::string> args{chain.string()};
  for (int i = 0; i < q.size(); ++i) {
    char text[32];
    std::snprintf(text, sizeof text, "%.17g", q[i]);
    args.emplace_back(text);
  }
  return args;
}

// The tool's 10 lines: 4 of 4 numbers, then 6 of n; false when the layout differs.
bool parse_output(const std::string& out, int n, Eigen::Matrix4d& pose, Eigen::MatrixXd& jacobian) {
  std::istringstream in(out);
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> row;
    double v = 0.0;
    while (fields >> v) row.push_back(v);
    if (!fields.eof()) return false;  // a field that is not a number
    rows.push_back(row);
  }
  if (rows.size() != 10) return false;
  jacobian.resize(6, n);
  for (int r = 0; r < 10; ++r) {
    const std::vector<double>& row = rows[static_cast<std::size_t>(r)];
    if (static_cast<int>(row.size()) != (r < 4 ? 4 : n)) return false;
    for (int c = 0; c < static_cast<int>(row.size()); ++c) {
      if (r < 4) {
        pose(r, c) = row[static_cast<std::size_t>(c)];
      } else {
        jacobian(r - 4, c) = row[static_cast<std::size_t>(c)];
      }
    }
  }
  return true;
}

// `chain_args` select the chain: {path} or {"--robot", name}.
void expect_tool_matches_reference(const std::vector<std::string>& chain_args, const std::filesystem::path& table) {
  const std::vector<test::KinematicsSample> samples = test::read_kinematics_reference(table, 7);
  ASSERT_EQ(samples.size(), 20u);
  for (const test::KinematicsSample& s : samples) {
    std::vector<std::string> args = to_args(chain_args.back(), s.q);
    if (chain_args.size() == 2) args.insert(args.begin(), chain_args.front());
    const RunResult r = run_tool(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    Eigen::Matrix4d pose;
    Eigen::MatrixXd jacobian;
    ASSERT_TRUE(parse_output(r.out, 7, pose, jacobian)) << r.out;
    EXPECT_LE((pose - s.pose).cwiseAbs().maxCoeff(), kPoseTolerance) << "q = " << s.q.transpose() << "\n" << r.out;
    EXPECT_EQ(pose.row(3), Eigen::RowVector4d(0, 0, 0, 1));
    EXPECT_LE((jacobian - s.jacobian).cwiseAbs().maxCoeff(), kJacobianTolerance) << "q = " << s.q.transpose() << "\n"
                                                                                 << r.out;
  }
}

TEST(ConcertoKin, Iiwa14MatchesKdlTable) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/iiwa14.chain");
  CONCERTO_REQUIRE_SHARED_FILE(table, "refdata/kinematics/iiwa14.txt");
  expect_tool_matches_reference({chain.string()}, table);
}

TEST(ConcertoKin, Lwr4MatchesKdlTable) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/lwr4.chain");
  CONCERTO_REQUIRE_SHARED_FILE(table, "refdata/kinematics/lwr4.txt");
  expect_tool_matches_reference({chain.string()}, table);
}

TEST(ConcertoKin, BuiltInRobotsMatchKdlTables) {
  CONCERTO_REQUIRE_SHARED_FILE(iiwa, "refdata/kinematics/iiwa14.txt");
  CONCERTO_REQUIRE_SHARED_FILE(lwr, "refdata/kinematics/lwr4.txt");
  expect_tool_matches_reference({"--robot", "iiwa14"}, iiwa);
  expect_tool_matches_reference({"--robot", "lwr4"}, lwr);
}

TEST(ConcertoKin, UnknownOrMissingBuiltInRobot) {
  const RunResult unknown = run_tool({"--robot", "ur5", "0", "0", "0", "0", "0", "0"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown robot 'ur5'"));
  const RunResult missing = run_tool({"--robot"});
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("--robot needs a NAME"));
  const RunResult short_q = run_tool({"--robot", "lwr4", "0.1", "0.2"});
  EXPECT_EQ(short_q.exit_code, 2);
  EXPECT_THAT(short_q.err, HasSubstr("lwr4 has 7 moving joints but 2 joint positions were given"));
}

// 17 significant digits: the printed text reads back to the exact double.
TEST(ConcertoKin, PrintsSeventeenDigits) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/lwr4.chain");
  const RunResult r = run_tool({chain.string(), "0", "0", "0", "0", "0", "0", "0"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Stretched LWR4 at zero: the flange is straight up at 0.11 + 0.2005 + 0.2 * 3 + 0.19 + 0.078 m,
  // summed in the kinematics' order.
  const double z = (((((0.11 + 0.2005) + 0.2) + 0.2) + 0.2) + 0.19) + 0.078;
  char expected[64];
  std::snprintf(expected, sizeof expected, "0 0 1 %.17g\n", z);
  EXPECT_THAT(r.out, HasSubstr(std::string("1 0 0 0\n0 1 0 0\n") + expected + "0 0 0 1\n"));
}

TEST(ConcertoKin, WrongJointCount) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/iiwa14.chain");
  const RunResult r = run_tool({chain.string(), "0", "0", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr("has 7 moving joints but 3 joint positions were given"));
  const RunResult none = run_tool({chain.string()});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("but 0 joint positions"));
}

TEST(ConcertoKin, UnreadableFile) {
  const std::string missing = (std::filesystem::path(::testing::TempDir()) / "no_such.chain").string();
  const RunResult r = run_tool({missing, "0"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr(missing + ": no such file"));
}

TEST(ConcertoKin, MalformedChainFileNamesTheLine) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "concerto_kin_bad.chain";
  {
    std::ofstream out(p);
    out << "# bad\nj1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\nj2 hinge 0 0 0.1 0 0 0 0 0 1 -1 1 2\n";
  }
  const RunResult r = run_tool({p.string(), "0", "0"});
  std::filesystem::remove(p);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(p.string() + ":3: unknown joint type 'hinge'"));
}

// A chain the reader accepts but the tool's kinematics refuses (17 moving joints, above its
// 16): the message names the refused segment, counted from 1, with its name from the file.
TEST(ConcertoKin, RefusedSegmentIsNamed) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "concerto_kin_17.chain";
  std::vector<std::string> args{p.string()};
  {
    std::ofstream out(p);
    for (int i = 1; i <= 17; ++i) {
      out << "j" << i << " revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\n";
      args.emplace_back("0");
    }
  }
  const RunResult r = run_tool(args);
  std::filesystem::remove(p);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr(p.string() + ": segment 17 'j17': the chain has more moving joints than the kinematics' "
                               "capacity"));
}

// The row: axis 1e154 1e154 1e154 turns about (1, 1, 1) / sqrt 3, as axis 1 1 1 does.
TEST(ConcertoKin, HugeAxisIsItsDirection) {
  const std::filesystem::path dir = ::testing::TempDir();
  const std::filesystem::path huge = dir / "concerto_kin_huge.chain";
  const std::filesystem::path unit = dir / "concerto_kin_unit.chain";
  std::ofstream(huge) << "j1 revolute 0.1 0 0.2 0 0 0 1e154 1e154 1e154 -1 1 2\ntip fixed 0.3 0 0 0 0 0 1 0 0 0 0 0\n";
  std::ofstream(unit) << "j1 revolute 0.1 0 0.2 0 0 0 1 1 1 -1 1 2\ntip fixed 0.3 0 0 0 0 0 1 0 0 0 0 0\n";
  const RunResult a = run_tool({huge.string(), "0.7"});
  const RunResult b = run_tool({unit.string(), "0.7"});
  std::filesystem::remove(huge);
  std::filesystem::remove(unit);
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  Eigen::Matrix4d pose_a;
  Eigen::Matrix4d pose_b;
  Eigen::MatrixXd jacobian_a;
  Eigen::MatrixXd jacobian_b;
  ASSERT_TRUE(parse_output(a.out, 1, pose_a, jacobian_a)) << a.out;
  ASSERT_TRUE(parse_output(b.out, 1, pose_b, jacobian_b)) << b.out;
  EXPECT_LE((pose_a - pose_b).cwiseAbs().maxCoeff(), 1e-15) << a.out << "\nvs\n" << b.out;
  EXPECT_LE((jacobian_a - jacobian_b).cwiseAbs().maxCoeff(), 1e-15) << a.out << "\nvs\n" << b.out;
  // the angular part of the one column is the unit axis
  EXPECT_NEAR(jacobian_a(3, 0), 1.0 / std::sqrt(3.0), 1e-15);
}

TEST(ConcertoKin, MalformedNumber) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/iiwa14.chain");
  const RunResult r = run_tool({chain.string(), "0", "0", "0.5rad", "0", "0", "0", "0"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr("q3 is not a finite number: '0.5rad'"));
  const RunResult nan = run_tool({chain.string(), "0", "0", "0", "0", "0", "0", "nan"});
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_THAT(nan.err, HasSubstr("q7 is not a finite number: 'nan'"));
}

TEST(ConcertoKin, NegativeAndSignedNumbersAreJointPositions) {
  CONCERTO_REQUIRE_SHARED_FILE(chain, "refdata/kinematics/iiwa14.chain");
  const RunResult r = run_tool({chain.string(), "-0.5", "+0.25", "-1e-1", ".3", "0", "0", "-2"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Eigen::Matrix4d pose;
  Eigen::MatrixXd jacobian;
  EXPECT_TRUE(parse_output(r.out, 7, pose, jacobian)) << r.out;
}

TEST(ConcertoKin, UnknownOptionAndNoArguments) {
  const RunResult r = run_tool({"--frobnicate"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("unknown option '--frobnicate'"));
  const RunResult none = run_tool({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("missing CHAIN_FILE"));
  EXPECT_THAT(none.err, HasSubstr("usage: concerto-kin CHAIN_FILE q1 ... qn"));
}

TEST(ConcertoKin, Help) {
  const RunResult r = run_tool({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty());
  EXPECT_THAT(r.out, HasSubstr("usage: concerto-kin CHAIN_FILE q1 ... qn"));
  EXPECT_THAT(r.out, HasSubstr("%.17g"));
  EXPECT_THAT(r.out, HasSubstr("vx vy vz wx wy wz"));
  EXPECT_THAT(r.out, HasSubstr("base coordinates"));
  EXPECT_EQ(run_tool({"-h"}).out, r.out);
}

}  // namespace
}  // namespace concerto
