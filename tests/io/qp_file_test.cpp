// The QP text reader and writer: every refdata QP and both bench QPs read with their sizes
// and spot values, exact write + read round trips, and every error path with its message.
#include "concerto/io/qp_file.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <ostream>
#include <sstream>
#include <string>

#include "support/allocation_counter.hpp"
#include "support/hostile_input.hpp"
#include "support/same_bits.hpp"
#include "support/shared_data.hpp"

namespace concerto::io {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

using test::same_bits;

void expect_same_data(const QpData& a, const QpData& b) {
  EXPECT_TRUE(same_bits(a.P, b.P));
  EXPECT_TRUE(same_bits(a.q, b.q));
  EXPECT_TRUE(same_bits(a.A, b.A));
  EXPECT_TRUE(same_bits(a.l, b.l));
  EXPECT_TRUE(same_bits(a.u, b.u));
  EXPECT_TRUE(same_bits(a.lb, b.lb));
  EXPECT_TRUE(same_bits(a.ub, b.ub));
}

// A file's sizes, its equality-row count (from OPTIMA.txt or bench/README.md) and entries
// read off the file: P(1,1), P(1,n), P(n,n), q(1), q(n), A(m,1), A(1,n), l(1), u(m), lb(1), ub(n).
struct FileCase {
  const char* name;
  const char* path;  // under the shared folder
  int n;
  int m;
  int equalities;
  double p11, p1n, pnn, q1, qn, am1, a1n, l1, um, lb1, ubn;
};

// Test names in CTest show the file, not the bytes of the case.
void PrintTo(const FileCase& c, std::ostream* os) { *os << c.name; }

class QpFileRead : public ::testing::TestWithParam<FileCase> {};

TEST_P(QpFileRead, SizesAndSpotValues) {
  const FileCase& c = GetParam();
  CONCERTO_REQUIRE_SHARED_FILE(file, c.path);
  const QpFileResult r = read_qp_file(file);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_TRUE(r.error.empty());
  ASSERT_TRUE(r.data.has_value());
  const QpData& d = *r.data;
  ASSERT_TRUE(d.consistent());
  ASSERT_EQ(d.variables(), c.n);
  ASSERT_EQ(d.rows(), c.m);
  const int n = c.n - 1;
  const int m = c.m - 1;
  EXPECT_EQ(d.P(0, 0), c.p11);
  EXPECT_EQ(d.P(0, n), c.p1n);
  EXPECT_EQ(d.P(n, n), c.pnn);
  EXPECT_EQ(d.q[0], c.q1);
  EXPECT_EQ(d.q[n], c.qn);
  EXPECT_EQ(d.A(m, 0), c.am1);
  EXPECT_EQ(d.A(0, n), c.a1n);
  EXPECT_EQ(d.l[0], c.l1);
  EXPECT_EQ(d.u[m], c.um);
  EXPECT_EQ(d.lb[0], c.lb1);
  EXPECT_EQ(d.ub[n], c.ubn);
  EXPECT_EQ((d.l.array() == d.u.array()).count(), c.equalities);
  EXPECT_TRUE((d.l.array() <= d.u.array()).all());
  EXPECT_TRUE((d.lb.array() <= d.ub.array()).all());
  EXPECT_TRUE(d.P.allFinite() && d.q.allFinite() && d.A.allFinite());
  EXPECT_LE((d.P - d.P.transpose()).cwiseAbs().maxCoeff(), 1e-15 * std::max(1.0, d.P.cwiseAbs().maxCoeff()));
}

// Write + read gives back every double bit for bit, through a string and through a file.
TEST_P(QpFileRead, RoundTripIsExact) {
  const FileCase& c = GetParam();
  CONCERTO_REQUIRE_SHARED_FILE(file, c.path);
  const QpFileResult r = read_qp_file(file);
  ASSERT_TRUE(r.ok()) << r.error;
  const std::string text = format_qp(*r.data);
  ASSERT_FALSE(text.empty());
  const QpFileResult back = parse_qp_text(text, "round trip");
  ASSERT_TRUE(back.ok()) << back.error;
  expect_same_data(*r.data, *back.data);
  std::string copy_name = "concerto_qp_file_test_";
  copy_name += c.name;
  copy_name += ".txt";
  const std::filesystem::path copy = std::filesystem::path(::testing::TempDir()) / copy_name;
  std::string error;
  ASSERT_TRUE(write_qp_file(copy, *r.data, &error)) << error;
  const QpFileResult from_file = read_qp_file(copy);
  std::filesystem::remove(copy);
  ASSERT_TRUE(from_file.ok()) << from_file.error;
  expect_same_data(*r.data, *from_file.data);
}

INSTANTIATE_TEST_SUITE_P(
    SharedFiles, QpFileRead,
    ::testing::Values(
        FileCase{"DUALC1", "refdata/qp/DUALC1.txt", 9, 215, 1, 14882.0, 51785.0, 1390020.0, 0.0, 439696.0, -10.0, 1.0,
                 1.0, kInf, 0.0, 1.0},
        FileCase{"DUALC5", "refdata/qp/DUALC5.txt", 8, 278, 1, 13053.0, -1574.0, 22577.0, 546.8849999999984,
                 1585.0299999999997, 225.0, 1.0, 1.0, kInf, 0.0, 1.0},
        FileCase{"GENHS28", "refdata/qp/GENHS28.txt", 10, 8, 8, 2.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, -kInf,
                 kInf},
        FileCase{"HS118", "refdata/qp/HS118.txt", 15, 17, 0, 0.0002, 0.0, 0.0003, 2.3, 2.2, 0.0, 0.0, -7.0, kInf, 8.0,
                 60.0},
        FileCase{"HS21", "refdata/qp/HS21.txt", 2, 1, 0, 0.02, 0.0, 2.0, 0.0, 0.0, 10.0, -1.0, 10.0, kInf, 2.0, 50.0},
        FileCase{"HS268", "refdata/qp/HS268.txt", 5, 5, 0, 20394.0, 658.0, 54.0, 18340.0, 86.0, -4.0, -1.0, -5.0, kInf,
                 -kInf, kInf},
        FileCase{"HS35", "refdata/qp/HS35.txt", 3, 1, 0, 4.0, 2.0, 2.0, -8.0, -4.0, -1.0, -2.0, -3.0, kInf, 0.0, kInf},
        FileCase{"HS35MOD", "refdata/qp/HS35MOD.txt", 3, 1, 0, 4.0, 2.0, 2.0, -8.0, -4.0, -1.0, -2.0, -3.0, kInf, 0.0,
                 kInf},
        FileCase{"HS51", "refdata/qp/HS51.txt", 5, 3, 3, 2.0, 0.0, 2.0, 0.0, -2.0, 0.0, 0.0, 4.0, 0.0, -kInf, kInf},
        FileCase{"HS52", "refdata/qp/HS52.txt", 5, 3, 3, 32.0, 0.0, 2.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, -kInf, kInf},
        FileCase{"HS53", "refdata/qp/HS53.txt", 5, 3, 3, 2.0, 0.0, 2.0, 0.0, -2.0, 0.0, 0.0, 0.0, 0.0, -10.0, 10.0},
        FileCase{"HS76", "refdata/qp/HS76.txt", 4, 3, 0, 2.0, 0.0, 1.0, -1.0, -1.0, 0.0, 1.0, -kInf, kInf, 0.0, kInf},
        FileCase{"QPTEST", "refdata/qp/QPTEST.txt", 2, 2, 0, 8.0, 2.0, 10.0, 1.5, -2.0, -1.0, 1.0, 2.0, 6.0, 0.0, kInf},
        FileCase{"S268", "refdata/qp/S268.txt", 5, 5, 0, 20394.0, 658.0, 54.0, 18340.0, 86.0, -4.0, -1.0, -5.0, kInf,
                 -kInf, kInf},
        FileCase{"a_task16", "bench/a_task16.txt", 16, 10, 0, 3.8507007946236347, -2.8563375205547357,
                 11.457830339103893, 2.464726770873457, 0.47593135457132263, 0.808990072037372, 0.22782158949704498,
                 -kInf, -7.101156218200204, -1.5, kInf},
        FileCase{"b_rand30x60", "bench/b_rand30x60.txt", 30, 60, 0, 1.1129276884367434, -0.11579116870159432,
                 1.2454910820077503, -2.8076737644123098, -0.3638572881906727, 0.3079197090538407, -0.4368536553707516,
                 -kInf, -5.533521213120065, -10.0, 10.0}),
    [](const ::testing::TestParamInfo<FileCase>& param_info) { return std::string(param_info.param.name); });

// bench/a_task16.txt writes P's two halves with last-place differences: read, kept as written.
TEST(QpFile, TaskFileIsSymmetricOnlyWithinTolerance) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "bench/a_task16.txt");
  const QpFileResult r = read_qp_file(file);
  ASSERT_TRUE(r.ok()) << r.error;
  const QpData& d = *r.data;
  EXPECT_NE(d.P, d.P.transpose());
  EXPECT_EQ(d.P(0, 1), -0.4800905017222943);
  EXPECT_EQ(d.P(1, 0), -0.48009050172229434);
  EXPECT_TRUE((d.lb.head(14).array() == -1.5).all());
  EXPECT_TRUE((d.ub.head(14).array() == 1.5).all());
}

// The HS21 file as it stands in refdata, lines 1..9: n m, P (2 lines), q, A, l, u, lb, ub.
constexpr const char* kHs21 = "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n";

TEST(QpFile, WriterLayoutAndSeventeenDigits) {
  const QpFileResult r = parse_qp_text(kHs21);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(format_qp(*r.data), "2 1\n0.02 0\n0 2\n0 0\n10 -1\n10\ninf\n2 -50\n50 50\n");
  QpData d = *r.data;
  d.q << 0.1, 1.0 / 3.0;
  d.l[0] = -kInf;
  EXPECT_EQ(format_qp(d),
            "2 1\n0.02 0\n0 2\n0.10000000000000001 0.33333333333333331\n10 -1\n-inf\ninf\n2 -50\n50 50\n");
}

TEST(QpFile, RoundTripOfAwkwardNumbers) {
  QpData d;
  d.P.resize(3, 3);
  d.P << 1e308, -0.0, 5e-324, -0.0, std::numeric_limits<double>::max(), std::numbers::pi, 5e-324, std::numbers::pi, 0.1;
  d.q.resize(3);
  d.q << std::numeric_limits<double>::min(), -1.0 / 3.0, 123456789012345678.0;
  d.A.resize(2, 3);
  d.A << 1e-300, -2.5e-17, 7.0, std::nextafter(1.0, 2.0), -std::nextafter(1.0, 0.0), 0.0;
  d.l.resize(2);
  d.l << -kInf, 0.3;
  d.u.resize(2);
  d.u << 1e-5, 0.30000000000000004;
  d.lb.resize(3);
  d.lb << -kInf, -kInf, -1e-310;
  d.ub.resize(3);
  d.ub << kInf, -1e300, -0.0;
  const std::string text = format_qp(d);
  const QpFileResult r = parse_qp_text(text);
  ASSERT_TRUE(r.ok()) << r.error << "\n" << text;
  expect_same_data(d, *r.data);
  EXPECT_TRUE(std::signbit(r.data->P(0, 1)));
  EXPECT_TRUE(std::signbit(r.data->ub[2]));
}

TEST(QpFile, NoGeneralRows) {
  const QpFileResult r = parse_qp_text("1 0\n2\n-1\n\n\n-inf\ninf\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.data->variables(), 1);
  EXPECT_EQ(r.data->rows(), 0);
  EXPECT_EQ(r.data->A.rows(), 0);
  EXPECT_EQ(r.data->A.cols(), 1);
  EXPECT_EQ(format_qp(*r.data), "1 0\n2\n-1\n\n\n-inf\ninf\n");
}

// Whitespace of any kind separates numbers; rows need not be lines; '+' and `Infinity` read.
TEST(QpFile, AnyWhitespaceSignsAndInfinitySpellings) {
  const QpFileResult r = parse_qp_text("  2\t1 +0.02 0 0\r\n2.0 0 0 10 -1 +10 +Infinity\n\n2\v-50 \f 50 +50\r\n\n");
  ASSERT_TRUE(r.ok()) << r.error;
  const QpFileResult hs21 = parse_qp_text(kHs21);
  ASSERT_TRUE(hs21.ok()) << hs21.error;
  expect_same_data(*r.data, *hs21.data);
}

TEST(QpFile, SymmetryWithinToleranceIsKeptAsWritten) {
  const QpFileResult r = parse_qp_text("2 0\n1 1e6\n1000000.00001 1\n0 0\n-1 -1\n1 1\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.data->P(0, 1), 1e6);
  EXPECT_EQ(r.data->P(1, 0), 1000000.00001);
}

struct ErrorCase {
  const char* name;  // the test's name suffix
  const char* text;
  QpFileStatus status;
  int line;
  int column;
  const char* message;  // the whole error string, source "t.qp"
};

void PrintTo(const ErrorCase& e, std::ostream* os) { *os << e.name; }

class QpFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(QpFileError, StatusPositionAndMessage) {
  const ErrorCase& e = GetParam();
  const QpFileResult r = parse_qp_text(e.text, "t.qp");
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.data.has_value());
  EXPECT_EQ(r.status, e.status) << to_string(r.status);
  EXPECT_EQ(r.line, e.line);
  EXPECT_EQ(r.column, e.column);
  EXPECT_EQ(r.error, e.message);
}

INSTANTIATE_TEST_SUITE_P(
    AllPaths, QpFileError,
    ::testing::Values(
        ErrorCase{"EmptyText", "", QpFileStatus::kMissingNumber, 0, 0, "t.qp: the file ends where n should be"},
        ErrorCase{"OnlyBlanks", "\n  \n", QpFileStatus::kMissingNumber, 2, 0,
                  "t.qp:2: the file ends where n should be"},
        ErrorCase{"MissingM", "2\n", QpFileStatus::kMissingNumber, 1, 0, "t.qp:1: the file ends where m should be"},
        ErrorCase{"SizeNotANumber", "two 1\n", QpFileStatus::kBadNumber, 1, 1, "t.qp:1:1: n is not an integer: 'two'"},
        ErrorCase{"SizeNotAnInteger", "2 1.0\n", QpFileStatus::kBadNumber, 1, 3,
                  "t.qp:1:3: m is not an integer: '1.0'"},
        ErrorCase{"NoVariables", "0 1\n", QpFileStatus::kBadSize, 1, 1, "t.qp:1:1: n must be at least 1, found 0"},
        ErrorCase{"NegativeVariables", "-3 1\n", QpFileStatus::kBadSize, 1, 1,
                  "t.qp:1:1: n must be at least 1, found -3"},
        ErrorCase{"NegativeRows", "2  -1\n", QpFileStatus::kBadSize, 1, 4,
                  "t.qp:1:4: m must not be negative, found -1"},
        ErrorCase{"SizeOutOfRange", "2 99999999999999999999\n", QpFileStatus::kBadSize, 1, 3,
                  "t.qp:1:3: m is out of range: '99999999999999999999'"},
        ErrorCase{"AbsurdRows", "1 16777216\n", QpFileStatus::kBadSize, 1, 1,
                  "t.qp:1:1: n = 1, m = 16777216: P and A would hold more than 16777216 numbers (the reader's limit)"},
        ErrorCase{"AbsurdProduct", "4096 1\n", QpFileStatus::kBadSize, 1, 1,
                  "t.qp:1:1: n = 4096, m = 1: P and A would hold more than 16777216 numbers (the reader's limit)"},
        ErrorCase{"AbsurdVariables", "9000000000000000000 0\n", QpFileStatus::kBadSize, 1, 1,
                  "t.qp:1:1: n = 9000000000000000000, m = 0: P and A would hold more than 16777216 numbers (the "
                  "reader's limit)"},
        ErrorCase{"MissingInP", "2 1\n0.02 0.0\n0.0\n", QpFileStatus::kMissingNumber, 3, 0,
                  "t.qp:3: the file ends where P(2,2) should be"},
        ErrorCase{"MissingLastUpperBound", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0\n",
                  QpFileStatus::kMissingNumber, 9, 0, "t.qp:9: the file ends where ub(2) should be"},
        ErrorCase{"MissingRowBound", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\n", QpFileStatus::kMissingNumber,
                  6, 0, "t.qp:6: the file ends where u(1) should be"},
        ErrorCase{"BadNumberInP", "2 1\n0.02 0.0x\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kBadNumber, 2, 6, "t.qp:2:6: P(1,2) is not a number: '0.0x'"},
        ErrorCase{"DoubleSignInQ", "2 1\n0.02 0.0\n0.0 2.0\n0.0 ++1\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kBadNumber, 4, 5, "t.qp:4:5: q(2) is not a number: '++1'"},
        ErrorCase{"OutOfRangeInA", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n1e999 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kBadNumber, 5, 1, "t.qp:5:1: A(1,1) is not a number: '1e999'"},
        ErrorCase{"CommaSeparated", "2 1\n0.02, 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kBadNumber, 2, 1, "t.qp:2:1: P(1,1) is not a number: '0.02,'"},
        ErrorCase{"NanInA", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 nan\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kNan, 5, 6, "t.qp:5:6: A(1,2) is NaN: 'nan'"},
        ErrorCase{"NanInLowerBound", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n-NaN -50.0\n50.0 50.0\n",
                  QpFileStatus::kNan, 8, 1, "t.qp:8:1: lb(1) is NaN: '-NaN'"},
        ErrorCase{"InfinityInP", "2 1\n0.02 0.0\n0.0 inf\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kNotFinite, 3, 5, "t.qp:3:5: P(2,2) must be finite, found 'inf'"},
        ErrorCase{"InfinityInQ", "2 1\n0.02 0.0\n0.0 2.0\n-inf 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kNotFinite, 4, 1, "t.qp:4:1: q(1) must be finite, found '-inf'"},
        ErrorCase{"PlusInfinityAsLowerRowBound",
                  "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\ninf\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kNotFinite, 6, 1, "t.qp:6:1: l(1) is a lower bound: finite or -inf, found 'inf'"},
        ErrorCase{"MinusInfinityAsUpperBound",
                  "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 -inf\n",
                  QpFileStatus::kNotFinite, 9, 6, "t.qp:9:6: ub(2) is an upper bound: finite or +inf, found '-inf'"},
        ErrorCase{"RowBoundsReversed", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\n5\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kBoundsReversed, 7, 1, "t.qp:7:1: l(1) = 10 is above u(1) = 5"},
        ErrorCase{"VariableBoundsReversed",
                  "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 -50.5\n",
                  QpFileStatus::kBoundsReversed, 9, 6, "t.qp:9:6: lb(2) = -50 is above ub(2) = -50.5"},
        ErrorCase{"NotSymmetric", "2 1\n0.02 0.25\n0.5 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n",
                  QpFileStatus::kNotSymmetric, 3, 1,
                  "t.qp:3:1: P(2,1) = 0.5 differs from P(1,2) = 0.25: P must be symmetric (relative tolerance "
                  "1e-10)"},
        ErrorCase{"NotSymmetricJustBeyondTolerance", "2 0\n1 1e6\n1000000.0002 1\n0 0\n-1 -1\n1 1\n",
                  QpFileStatus::kNotSymmetric, 3, 1,
                  "t.qp:3:1: P(2,1) = 1000000.0002 differs from P(1,2) = 1000000: P must be symmetric (relative "
                  "tolerance 1e-10)"},
        ErrorCase{"TrailingNumber", "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0 7\n",
                  QpFileStatus::kTrailingGarbage, 9, 11, "t.qp:9:11: unexpected '7' after the last number (ub(2))"},
        ErrorCase{"TrailingComment",
                  "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 50.0\n\n  # end\n",
                  QpFileStatus::kTrailingGarbage, 11, 3, "t.qp:11:3: unexpected '#' after the last number (ub(2))"}),
    [](const ::testing::TestParamInfo<ErrorCase>& param_info) { return std::string(param_info.param.name); });

TEST(QpFile, FileNotFound) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "no_such_dir" / "none.txt";
  const QpFileResult r = read_qp_file(p);
  EXPECT_EQ(r.status, QpFileStatus::kFileNotFound);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.column, 0);
  EXPECT_EQ(r.error, p.string() + ": no such file");
  EXPECT_FALSE(r.data.has_value());
}

TEST(QpFile, DirectoryIsUnreadable) {
  const std::filesystem::path p = ::testing::TempDir();
  const QpFileResult r = read_qp_file(p);
  EXPECT_EQ(r.status, QpFileStatus::kFileUnreadable);
  EXPECT_EQ(r.error, p.string() + ": is a directory");
}

TEST(QpFile, ErrorsNameTheFileRead) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "concerto_qp_file_test_bad.txt";
  {
    std::ofstream out(p);
    out << "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 nan\n";
  }
  const QpFileResult r = read_qp_file(p);
  std::filesystem::remove(p);
  EXPECT_EQ(r.status, QpFileStatus::kNan);
  EXPECT_EQ(r.error, p.string() + ":9:6: ub(2) is NaN: 'nan'");
}

TEST(QpFile, WriterRefusesInconsistentData) {
  const QpFileResult r = parse_qp_text(kHs21);
  ASSERT_TRUE(r.ok()) << r.error;
  QpData d = *r.data;
  d.u.resize(2);
  EXPECT_FALSE(d.consistent());
  EXPECT_EQ(format_qp(d), "");
  std::ostringstream out;
  EXPECT_FALSE(write_qp(out, d));
  EXPECT_TRUE(out.str().empty());
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "concerto_qp_file_test_never.txt";
  std::string error;
  EXPECT_FALSE(write_qp_file(p, d, &error));
  EXPECT_EQ(error, p.string() + ": the QP's matrices and vectors do not have matching sizes");
  EXPECT_FALSE(std::filesystem::exists(p));
  EXPECT_FALSE(write_qp_file(p, QpData{}));  // n = 0
}

TEST(QpFile, WriteToUnwritablePath) {
  const QpFileResult r = parse_qp_text(kHs21);
  ASSERT_TRUE(r.ok()) << r.error;
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "no_such_dir" / "out.txt";
  std::string error;
  EXPECT_FALSE(write_qp_file(p, *r.data, &error));
  EXPECT_EQ(error, p.string() + ": cannot open the file for writing");
}

TEST(QpFile, CopyToProblem) {
  const QpFileResult r = parse_qp_text(kHs21);
  ASSERT_TRUE(r.ok()) << r.error;
  qp::QpProblem<3, 2> problem;
  ASSERT_TRUE(copy_to_problem(*r.data, problem));
  EXPECT_EQ(problem.variables(), 2);
  EXPECT_EQ(problem.rows(), 1);
  EXPECT_EQ(problem.H, r.data->P);
  EXPECT_EQ(problem.f, r.data->q);
  EXPECT_EQ(problem.A, r.data->A);
  EXPECT_EQ(problem.lA[0], 10.0);
  EXPECT_EQ(problem.uA[0], kInf);
  EXPECT_EQ(problem.lb, r.data->lb);
  EXPECT_EQ(problem.ub, r.data->ub);
  EXPECT_EQ(problem.row_id[0], 0u);
  // Exactly the capacity fits; one variable or one row more does not.
  qp::QpProblem<2, 1> exact;
  EXPECT_TRUE(copy_to_problem(*r.data, exact));
  qp::QpProblem<1, 1> narrow;
  EXPECT_FALSE(copy_to_problem(*r.data, narrow));
  qp::QpProblem<2, 0> no_rows;
  EXPECT_FALSE(copy_to_problem(*r.data, no_rows));
  QpData broken = *r.data;
  broken.lb.resize(1);
  EXPECT_FALSE(copy_to_problem(broken, problem));
}

// ---------------------------------------------------------------------------------------
// Issue 15 B: what the reader takes in is bounded. Regular files only, refused without
// blocking or reading otherwise; kQpFileMaxBytes and kQpFileMaxLineBytes; errors quote a
// short excerpt of a field.

TEST(QpFileLimits, DevZeroIsRefusedWithoutReading) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  const QpFileResult r = read_qp_file("/dev/zero");
  EXPECT_EQ(r.status, QpFileStatus::kFileUnreadable);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.column, 0);
  EXPECT_EQ(r.error, "/dev/zero: is not a regular file (a character device)");
}

TEST(QpFileLimits, FifoReturnsAtOnce) {
  const test::TemporaryFifo fifo;
  ASSERT_TRUE(fifo.created());
  const auto [in_time, r] = fifo.run_with_deadline([&] { return read_qp_file(fifo.path()); }, std::chrono::seconds(5));
  EXPECT_TRUE(in_time) << "read_qp_file blocked on a FIFO";
  EXPECT_EQ(r.status, QpFileStatus::kFileUnreadable);
  EXPECT_EQ(r.error, fifo.path().string() + ": is not a regular file (a FIFO)");
}

TEST(QpFileLimits, FileAboveTheSizeCapIsRefusedBeforeReading) {
  const test::SparseFile big(kQpFileMaxBytes + 1);
  ASSERT_TRUE(big.created());
  const QpFileResult r = read_qp_file(big.path());
  EXPECT_EQ(r.status, QpFileStatus::kFileTooLarge);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.error, big.path().string() + ": the file is 67108865 bytes, above the reader's cap of 67108864 bytes");
}

// A line of exactly kQpFileMaxLineBytes reads; one byte more stops at the column past the cap.
TEST(QpFileLimits, LineAtAndAboveTheLineCap) {
  std::string first = "1 0";
  first.resize(static_cast<std::size_t>(kQpFileMaxLineBytes), ' ');
  const QpFileResult at = parse_qp_text(first + "\n2\n1\n-inf\ninf\n", "t.qp");
  ASSERT_TRUE(at.ok()) << at.error.substr(0, 200);
  EXPECT_EQ(at.data->P(0, 0), 2.0);
  const QpFileResult above = parse_qp_text(first + " \n2\n1\n-inf\ninf\n", "t.qp");
  EXPECT_EQ(above.status, QpFileStatus::kLineTooLong);
  EXPECT_EQ(above.line, 1);
  EXPECT_EQ(above.column, 1048577);
  EXPECT_EQ(above.error, "t.qp:1:1048577: the line is longer than the reader's cap of 1048576 bytes");
}

// A stream has no size to check first: reading stops at the cap (blank lines that would go
// on for 128 MiB; 1001 bytes a line, so line 67042 passes 64 MiB).
TEST(QpFileLimits, EndlessStreamStopsAtTheSizeCap) {
  test::RepeatingText endless(std::string(1000, ' ') + "\n", 2 * static_cast<std::uint64_t>(kQpFileMaxBytes));
  std::istream in(&endless);
  const QpFileResult r = parse_qp(in, "t.qp");
  EXPECT_EQ(r.status, QpFileStatus::kFileTooLarge);
  EXPECT_EQ(r.line, 67042);
  EXPECT_EQ(r.column, 0);
  EXPECT_EQ(r.error, "t.qp:67042: the text passes the reader's cap of 67108864 bytes at this line");
}

TEST(QpFileLimits, LongFieldsAreQuotedAsAShortExcerpt) {
  const QpFileResult p = parse_qp_text("1 0\n" + std::string(5000, 'x') + "\n", "t.qp");
  EXPECT_EQ(p.status, QpFileStatus::kBadNumber);
  EXPECT_EQ(p.error, "t.qp:2:1: P(1,1) is not a number: 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (5000 bytes)");
  const QpFileResult n = parse_qp_text(std::string(40, '9') + " 1\n", "t.qp");
  EXPECT_EQ(n.status, QpFileStatus::kBadSize);
  EXPECT_EQ(n.error, "t.qp:1:1: n is out of range: '99999999999999999999999999999999...' (40 bytes)");
  const QpFileResult tail = parse_qp_text(std::string(kHs21) + std::string(3000, '#') + "\n", "t.qp");
  EXPECT_EQ(tail.status, QpFileStatus::kTrailingGarbage);
  EXPECT_EQ(tail.error,
            "t.qp:10:1: unexpected '################################...' (3000 bytes) after the last number (ub(2))");
  // Bytes a terminal would act on are shown escaped.
  const QpFileResult control = parse_qp_text("1 0\n2\x07\x7f\n", "t.qp");
  EXPECT_EQ(control.error, "t.qp:2:1: P(1,1) is not a number: '2\\x07\\x7f'");
  // A field as long as a line may be is still quoted short.
  const QpFileResult widest =
      parse_qp_text("1 0\n" + std::string(static_cast<std::size_t>(kQpFileMaxLineBytes), 'x') + "\n", "t.qp");
  EXPECT_EQ(widest.error, "t.qp:2:1: P(1,1) is not a number: 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (1048576 bytes)");
}

// The 50 MB field, in a file (below the file cap, above the line cap): the error
// names the place and stays short.
TEST(QpFileLimits, FiftyMegabyteFieldGivesAShortError) {
  const test::TemporaryPath file(".qp");
  std::ofstream(file.path(), std::ios::binary) << "1 0\n" << std::string(50'000'000, 'x') << "\n1\n-1\n1\n";
  const QpFileResult r = read_qp_file(file.path());
  EXPECT_EQ(r.status, QpFileStatus::kLineTooLong);
  EXPECT_EQ(r.line, 2);
  EXPECT_EQ(r.column, 1048577);
  EXPECT_EQ(r.error, file.path().string() + ":2:1048577: the line is longer than the reader's cap of 1048576 bytes");
}

// The 40 MB line of 20 M fields: the reader holds one line of at most the cap and
// a file buffer, whatever the line (the whole line was held before, and grown to it).
TEST(QpFileLimits, LineOfManyFieldsCostsBoundedMemory) {
  const test::TemporaryPath file(".qp");
  {
    std::string line;
    line.reserve(40'000'001);
    for (int i = 0; i < 20'000'000; ++i) line += "0 ";
    line += '\n';
    std::ofstream(file.path(), std::ios::binary) << line;
  }
  QpFileResult r;
  std::uint64_t bytes = 0;
  {
    test::CountingScope scope;
    r = read_qp_file(file.path());
    bytes = scope.bytes_requested();
  }
  EXPECT_EQ(r.status, QpFileStatus::kLineTooLong);
  EXPECT_EQ(r.line, 1);
  // The line buffer (the cap plus its terminator), the 16 KiB file buffer, the message.
  EXPECT_LE(bytes, static_cast<std::uint64_t>(kQpFileMaxLineBytes) + 32u * 1024u);
}

TEST(QpFile, StatusStrings) {
  EXPECT_STREQ(to_string(QpFileStatus::kOk), "ok");
  EXPECT_STREQ(to_string(QpFileStatus::kNotSymmetric), "P is not symmetric");
  EXPECT_STREQ(to_string(QpFileStatus::kFileTooLarge), "the file is larger than the reader's cap");
  EXPECT_STREQ(to_string(QpFileStatus::kLineTooLong), "a line is longer than the reader's cap");
  EXPECT_THAT(to_string(QpFileStatus::kTrailingGarbage), HasSubstr("after the last number"));
}

}  // namespace
}  // namespace concerto::io
