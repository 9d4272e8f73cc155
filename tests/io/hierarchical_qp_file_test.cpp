// The prioritized-QP text reader and writer: the layout, exact write + read round trips
// (through a HierarchicalProblem too), and malformed input refused at its line and column.
#include "concerto/io/hierarchical_qp_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "support/same_bits.hpp"

namespace concerto::io {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::same_bits;

void expect_same_data(const HierarchicalQpData& a, const HierarchicalQpData& b) {
  EXPECT_TRUE(same_bits(a.lb, b.lb));
  EXPECT_TRUE(same_bits(a.ub, b.ub));
  EXPECT_TRUE(same_bits(a.A, b.A));
  EXPECT_TRUE(same_bits(a.lA, b.lA));
  EXPECT_TRUE(same_bits(a.uA, b.uA));
  EXPECT_TRUE(same_bits(a.J, b.J));
  EXPECT_TRUE(same_bits(a.lo, b.lo));
  EXPECT_TRUE(same_bits(a.hi, b.hi));
  EXPECT_TRUE(same_bits(a.weight, b.weight));
  EXPECT_EQ(a.level, b.level);
  EXPECT_EQ(a.row_id, b.row_id);
  EXPECT_EQ(std::memcmp(&a.regularization, &b.regularization, sizeof(double)), 0);
}

// 2 variables, 1 hard row, 3 task rows on 2 levels (an equality on level 1).
constexpr const char* kSmall =
    "2 1 3\n"
    "-1 -inf\n"
    "1 inf\n"
    "1 2\n"
    "-1\n"
    "1\n"
    "1 1 0.5 0.5 7 1 0\n"
    "2 0.25 -inf 3 9 0 1\n"
    "2 2 -1 1 4 1 1\n"
    "0.25\n";

TEST(HierarchicalQpFile, ReadsTheLayout) {
  const HierarchicalQpFileResult r = parse_hierarchical_qp_text(kSmall, "s.txt");
  ASSERT_TRUE(r.ok()) << r.error;
  const HierarchicalQpData& d = *r.data;
  EXPECT_EQ(d.variables(), 2);
  EXPECT_EQ(d.hard_rows(), 1);
  EXPECT_EQ(d.task_rows(), 3);
  EXPECT_EQ(d.lb[1], -kInf);
  EXPECT_EQ(d.ub[1], kInf);
  EXPECT_EQ(d.A(0, 1), 2.0);
  EXPECT_EQ(d.lA[0], -1.0);
  EXPECT_EQ(d.uA[0], 1.0);
  EXPECT_EQ(d.level, (std::vector<int>{1, 2, 2}));
  EXPECT_EQ(d.row_id, (std::vector<std::uint32_t>{7, 9, 4}));
  EXPECT_EQ(d.weight[1], 0.25);
  EXPECT_EQ(d.lo[1], -kInf);
  EXPECT_EQ(d.hi[1], 3.0);
  EXPECT_EQ(d.J(2, 0), 1.0);
  EXPECT_EQ(d.J(1, 1), 1.0);
  EXPECT_EQ(d.regularization, 0.25);
  // The writer gives back the same layout, line for line.
  EXPECT_EQ(format_hierarchical_qp(d), kSmall);
}

// A seeded problem with awkward numbers: every double back bit for bit, also through a
// HierarchicalProblem (copy_to_problem, to_hierarchical_qp_data).
TEST(HierarchicalQpFile, RoundTripIsExact) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const int n = 20;
  const int m = 2;
  const int t = 35;
  HierarchicalQpData d;
  d.lb = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  d.ub = d.lb.array() + 1.0 / 3.0;
  d.lb[3] = -kInf;
  d.ub[4] = kInf;
  d.lb[5] = -0.0;
  d.ub[5] = 5e-324;  // the smallest denormal
  d.A = Eigen::MatrixXd::NullaryExpr(m, n, [&] { return u(rng) * 1e-300; });
  d.lA = Eigen::VectorXd::Constant(m, -kInf);
  d.uA = Eigen::VectorXd::NullaryExpr(m, [&] { return u(rng); }).cwiseAbs();
  d.J = Eigen::MatrixXd::NullaryExpr(t, n, [&] { return u(rng); });
  d.lo = Eigen::VectorXd::NullaryExpr(t, [&] { return u(rng); });
  d.hi = d.lo.array() + 0.1;
  d.hi[0] = d.lo[0];  // an equality task
  d.hi[1] = kInf;
  d.lo[2] = -kInf;
  d.weight = Eigen::VectorXd::NullaryExpr(t, [&] { return std::exp(u(rng) * 5.0); });
  for (int i = 0; i < t; ++i) {
    d.level.push_back(1 + i % 3);
    d.row_id.push_back(static_cast<std::uint32_t>(i == 0 ? kHierarchicalRowIdLimit - 1 : 1000 + 3 * i));
  }
  d.regularization = 1.0 / 7.0;
  const std::string text = format_hierarchical_qp(d);
  ASSERT_FALSE(text.empty());
  const HierarchicalQpFileResult r = parse_hierarchical_qp_text(text);
  ASSERT_TRUE(r.ok()) << r.error;
  expect_same_data(d, *r.data);
  EXPECT_EQ(format_hierarchical_qp(*r.data), text);

  qp::HierarchicalProblem<20, 4, 40> problem;
  ASSERT_TRUE(copy_to_problem(*r.data, problem));
  EXPECT_EQ(problem.variables(), n);
  EXPECT_EQ(problem.hard.rows(), m);
  EXPECT_EQ(problem.task_rows(), t);
  EXPECT_EQ(problem.level_count(), 3);
  expect_same_data(d, to_hierarchical_qp_data(problem));
  // A problem too small for the data is refused.
  qp::HierarchicalProblem<20, 4, 30> small;
  EXPECT_FALSE(copy_to_problem(*r.data, small));
  HierarchicalQpData inconsistent = d;
  inconsistent.level.pop_back();
  EXPECT_FALSE(copy_to_problem(inconsistent, problem));
  EXPECT_TRUE(format_hierarchical_qp(inconsistent).empty());
}

TEST(HierarchicalQpFile, FileRoundTripAndErrorsNameTheFile) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / "hierarchical_qp_file_test";
  std::filesystem::create_directories(dir);
  const std::filesystem::path good = dir / "good.txt";
  std::ofstream(good) << kSmall;
  const HierarchicalQpFileResult r = read_hierarchical_qp_file(good);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.data->task_rows(), 3);
  const std::filesystem::path bad = dir / "bad.txt";
  std::ofstream(bad) << "2 1 3\n-1 -inf\n1 inf\n1 2\n-1\n1\n0 1 0.5 0.5 7 1 0\n";
  const HierarchicalQpFileResult b = read_hierarchical_qp_file(bad);
  EXPECT_EQ(b.status, HierarchicalQpFileStatus::kBadLevel);
  EXPECT_THAT(b.error, HasSubstr(bad.string() + ":7:1: level(1) must be an integer from 1"));
  const HierarchicalQpFileResult missing = read_hierarchical_qp_file(dir / "none.txt");
  EXPECT_EQ(missing.status, HierarchicalQpFileStatus::kFileNotFound);
  EXPECT_EQ(read_hierarchical_qp_file(dir).status, HierarchicalQpFileStatus::kFileUnreadable);
  std::filesystem::remove_all(dir);
}

struct ErrorCase {
  const char* name;
  const char* text;
  HierarchicalQpFileStatus status;
  int line;
  int column;
  const char* message;  // the whole error string, source "h.txt"
};

void PrintTo(const ErrorCase& e, std::ostream* os) { *os << e.name; }

class HierarchicalQpFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(HierarchicalQpFileError, StatusPositionAndMessage) {
  const ErrorCase& e = GetParam();
  const HierarchicalQpFileResult r = parse_hierarchical_qp_text(e.text, "h.txt");
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.data.has_value());
  EXPECT_EQ(r.status, e.status) << to_string(r.status);
  EXPECT_EQ(r.line, e.line);
  EXPECT_EQ(r.column, e.column);
  EXPECT_EQ(r.error, e.message);
}

// The head of kSmall up to its task rows (lines 1-6).
#define HEAD "2 1 3\n-1 -inf\n1 inf\n1 2\n-1\n1\n"
#define ROWS "1 1 0.5 0.5 7 1 0\n2 0.25 -inf 3 9 0 1\n2 2 -1 1 4 1 1\n"

INSTANTIATE_TEST_SUITE_P(
    AllPaths, HierarchicalQpFileError,
    ::testing::Values(
        ErrorCase{"Empty", "", HierarchicalQpFileStatus::kMissingNumber, 0, 0, "h.txt: the file ends where n should be"},
        ErrorCase{"MissingT", "2 1\n", HierarchicalQpFileStatus::kMissingNumber, 1, 0,
                  "h.txt:1: the file ends where t should be"},
        ErrorCase{"NoTaskRows", "2 1 0\n", HierarchicalQpFileStatus::kBadSize, 1, 5,
                  "h.txt:1:5: t must be at least 1, found 0"},
        ErrorCase{"NoVariables", "0 1 1\n", HierarchicalQpFileStatus::kBadSize, 1, 1,
                  "h.txt:1:1: n must be at least 1, found 0"},
        ErrorCase{"NegativeHardRows", "2 -1 1\n", HierarchicalQpFileStatus::kBadSize, 1, 3,
                  "h.txt:1:3: m must not be negative, found -1"},
        ErrorCase{"TooLarge", "4096 4096 4096\n", HierarchicalQpFileStatus::kBadSize, 1, 1,
                  "h.txt:1:1: n = 4096, m = 4096, t = 4096: the rows would hold more than 16777216 numbers (the "
                  "reader's limit)"},
        ErrorCase{"SizeNotAnInteger", "2 1 3.0\n", HierarchicalQpFileStatus::kBadNumber, 1, 5,
                  "h.txt:1:5: t is not an integer: '3.0'"},
        ErrorCase{"UpperBoundMinusInfinity", "2 1 3\n-1 -inf\n1 -inf\n", HierarchicalQpFileStatus::kNotFinite, 3, 3,
                  "h.txt:3:3: ub(2) is an upper bound: finite or +inf, found '-inf'"},
        ErrorCase{"BoundsReversed", "2 1 3\n-1 -inf\n-2 inf\n", HierarchicalQpFileStatus::kBoundsReversed, 3, 1,
                  "h.txt:3:1: lb(1) = -1 is above ub(1) = -2"},
        ErrorCase{"HardRowInfinite", "2 1 3\n-1 -inf\n1 inf\n1 inf\n", HierarchicalQpFileStatus::kNotFinite, 4, 3,
                  "h.txt:4:3: A(1,2) must be finite, found 'inf'"},
        ErrorCase{"HardRowBoundsReversed", "2 1 3\n-1 -inf\n1 inf\n1 2\n1\n0\n", HierarchicalQpFileStatus::kBoundsReversed,
                  6, 1, "h.txt:6:1: lA(1) = 1 is above uA(1) = 0"},
        ErrorCase{"LevelZero", HEAD "0 1 0.5 0.5 7 1 0\n", HierarchicalQpFileStatus::kBadLevel, 7, 1,
                  "h.txt:7:1: level(1) must be an integer from 1 (the highest priority), found 0"},
        ErrorCase{"LevelNotAnInteger", HEAD "1.5 1 0.5 0.5 7 1 0\n", HierarchicalQpFileStatus::kBadNumber, 7, 1,
                  "h.txt:7:1: level(1) is not an integer: '1.5'"},
        ErrorCase{"WeightZero", HEAD "1 0 0.5 0.5 7 1 0\n", HierarchicalQpFileStatus::kBadWeight, 7, 3,
                  "h.txt:7:3: weight(1) must be above 0, found 0"},
        ErrorCase{"WeightNan", HEAD "1 nan 0.5 0.5 7 1 0\n", HierarchicalQpFileStatus::kNan, 7, 3,
                  "h.txt:7:3: weight(1) is NaN: 'nan'"},
        ErrorCase{"TaskBoundsReversed", HEAD "1 1 0.5 0.25 7 1 0\n", HierarchicalQpFileStatus::kBoundsReversed, 7, 9,
                  "h.txt:7:9: lo(1) = 0.5 is above hi(1) = 0.25"},
        ErrorCase{"LowerTaskBoundPlusInfinity", HEAD "1 1 inf inf 7 1 0\n", HierarchicalQpFileStatus::kNotFinite, 7, 5,
                  "h.txt:7:5: lo(1) is a lower bound: finite or -inf, found 'inf'"},
        ErrorCase{"RowIdNegative", HEAD "1 1 0.5 0.5 -7 1 0\n", HierarchicalQpFileStatus::kBadRowId, 7, 13,
                  "h.txt:7:13: row_id(1) must be from 0 to 2147483647, found -7"},
        ErrorCase{"RowIdTooLarge", HEAD "1 1 0.5 0.5 2147483648 1 0\n", HierarchicalQpFileStatus::kBadRowId, 7, 13,
                  "h.txt:7:13: row_id(1) must be from 0 to 2147483647, found 2147483648"},
        ErrorCase{"JacobianNotANumber", HEAD "1 1 0.5 0.5 7 1 x\n", HierarchicalQpFileStatus::kBadNumber, 7, 17,
                  "h.txt:7:17: J(1,2) is not a number: 'x'"},
        ErrorCase{"MissingRegularization", HEAD ROWS, HierarchicalQpFileStatus::kMissingNumber, 9, 0,
                  "h.txt:9: the file ends where regularization should be"},
        ErrorCase{"NegativeRegularization", HEAD ROWS "-1e-6\n", HierarchicalQpFileStatus::kBadRegularization, 10, 1,
                  "h.txt:10:1: the regularization must not be negative, found -9.9999999999999995e-07"},
        ErrorCase{"TrailingGarbage", HEAD ROWS "1e-6 # comment\n", HierarchicalQpFileStatus::kTrailingGarbage, 10, 6,
                  "h.txt:10:6: unexpected '#' after the last number (regularization)"}),
    [](const ::testing::TestParamInfo<ErrorCase>& p) { return std::string(p.param.name); });

#undef HEAD
#undef ROWS

TEST(HierarchicalQpFile, StatusStrings) {
  EXPECT_STREQ(to_string(HierarchicalQpFileStatus::kOk), "ok");
  EXPECT_STREQ(to_string(HierarchicalQpFileStatus::kBadLevel), "a task row's level is below 1");
  EXPECT_STREQ(to_string(HierarchicalQpFileStatus::kTrailingGarbage), "text after the last number");
}

}  // namespace
}  // namespace concerto::io
