// The chain-table reader: both refdata chain files read as written, and every error path
// with its status, line number and message.
#include "concerto/io/chain_file.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "concerto/kinematics/chain_kinematics.hpp"
#include "support/allocation_counter.hpp"
#include "support/hostile_input.hpp"
#include "support/shared_data.hpp"

namespace concerto::io {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(ChainFile, ReadsIiwa14) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/iiwa14.chain");
  const ChainFileResult r = read_chain_file(file);
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.status, ChainFileStatus::kOk);
  EXPECT_TRUE(r.error.empty());
  ASSERT_TRUE(r.chain.has_value());
  const SerialChain<kChainFileMaxSegments>& c = *r.chain;
  ASSERT_EQ(c.segment_count, 8);
  EXPECT_EQ(c.joint_count(), 7);
  ASSERT_EQ(r.names.size(), 8u);
  EXPECT_EQ(r.names[0], "lbr_A1");
  EXPECT_EQ(r.names[6], "lbr_A7");
  EXPECT_EQ(r.names[7], "lbr_joint_ee");
  // Row lbr_A4: xyz 0 0.010500000000000001 0.192, axis 0 -1 0, limits -+2.0943951023931953,
  // velocity 1.3089969389957472.
  const ChainSegment& a4 = c.segments[3];
  EXPECT_EQ(a4.type, JointType::kRevolute);
  EXPECT_EQ(a4.xyz, (std::array<double, 3>{0.0, 0.010500000000000001, 0.192}));
  EXPECT_EQ(a4.rpy, (std::array<double, 3>{0.0, 0.0, 0.0}));
  EXPECT_EQ(a4.axis, (std::array<double, 3>{0.0, -1.0, 0.0}));
  EXPECT_EQ(a4.lower, -2.0943951023931953);
  EXPECT_EQ(a4.upper, 2.0943951023931953);
  EXPECT_EQ(a4.velocity, 1.3089969389957472);
  EXPECT_EQ(c.segments[6].upper, 3.0543261909900763);
  EXPECT_EQ(c.segments[6].velocity, 2.3561944901923448);
  // The fixed flange row, limits `nan nan nan`, stored as unused zeros.
  const ChainSegment& ee = c.segments[7];
  EXPECT_EQ(ee.type, JointType::kFixed);
  EXPECT_EQ(ee.xyz, (std::array<double, 3>{0.0, 0.0, 0.035000000000000003}));
  EXPECT_EQ(ee.axis, (std::array<double, 3>{1.0, 0.0, 0.0}));
  EXPECT_EQ(ee.lower, 0.0);
  EXPECT_EQ(ee.upper, 0.0);
  EXPECT_EQ(ee.velocity, 0.0);
}

TEST(ChainFile, ReadsLwr4) {
  CONCERTO_REQUIRE_SHARED_FILE(file, "refdata/kinematics/lwr4.chain");
  const ChainFileResult r = read_chain_file(file);
  ASSERT_TRUE(r.ok()) << r.error;
  const SerialChain<kChainFileMaxSegments>& c = *r.chain;
  ASSERT_EQ(c.segment_count, 7);
  EXPECT_EQ(c.joint_count(), 7);
  EXPECT_EQ(r.names[0], "lwr_a1_joint");
  EXPECT_EQ(r.names[6], "lwr_a6_joint");
  EXPECT_EQ(c.segments[1].xyz[2], 0.20050000000000001);
  EXPECT_EQ(c.segments[1].axis, (std::array<double, 3>{0.0, -1.0, 0.0}));
  EXPECT_EQ(c.segments[5].axis, (std::array<double, 3>{0.0, -1.0, 0.0}));
  EXPECT_EQ(c.segments[3].axis, (std::array<double, 3>{0.0, 1.0, 0.0}));
  EXPECT_EQ(c.segments[5].velocity, 3.211405823669566);
  EXPECT_EQ(c.segments[6].xyz[2], 0.078);
  EXPECT_EQ(c.segments[6].lower, -2.9670597283903604);
}

constexpr const char* kGoodRow = "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\n";

TEST(ChainFile, CommentsBlankLinesTabsAndCarriageReturns) {
  const ChainFileResult r = parse_chain_text(
      "# header\n"
      "\n"
      "   \t\n"
      "  # indented comment\n"
      "j1\trevolute  0 0 0.1   0 0 0 0 0 1 -1 1 2\r\n"
      "tip fixed 0 0 +0.05 0.1 -0.2 0.3 1 0 0 nan nan nan\n");
  ASSERT_TRUE(r.ok()) << r.error;
  ASSERT_EQ(r.chain->segment_count, 2);
  EXPECT_EQ(r.names[0], "j1");
  EXPECT_EQ(r.names[1], "tip");
  EXPECT_EQ(r.chain->segments[0].velocity, 2.0);
  EXPECT_EQ(r.chain->segments[1].xyz[2], 0.05);
  EXPECT_EQ(r.chain->segments[1].rpy, (std::array<double, 3>{0.1, -0.2, 0.3}));
}

TEST(ChainFile, ContinuousIsRevoluteWithInfiniteLimits) {
  const ChainFileResult r = parse_chain_text(
      "wheel continuous 0 0 0 0 0 0 0 1 0 nan nan 4.5\n"
      "j2 continuous 0 0 0 0 0 0 0 0 1 -1 1 3\n");
  ASSERT_TRUE(r.ok()) << r.error;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(r.chain->segments[static_cast<std::size_t>(i)].type, JointType::kRevolute);
    EXPECT_EQ(r.chain->segments[static_cast<std::size_t>(i)].lower, -kInf);
    EXPECT_EQ(r.chain->segments[static_cast<std::size_t>(i)].upper, kInf);
  }
  EXPECT_EQ(r.chain->segments[0].velocity, 4.5);
}

TEST(ChainFile, PrismaticAndInfiniteLimits) {
  const ChainFileResult r = parse_chain_text("slide prismatic 0.1 0 0 0 0 0 0.6 0 0.8 -inf 0.3 inf\n");
  ASSERT_TRUE(r.ok()) << r.error;
  const ChainSegment& s = r.chain->segments[0];
  EXPECT_EQ(s.type, JointType::kPrismatic);
  EXPECT_EQ(s.axis, (std::array<double, 3>{0.6, 0.0, 0.8}));  // as written, not normalised
  EXPECT_EQ(s.lower, -kInf);
  EXPECT_EQ(s.upper, 0.3);
  EXPECT_EQ(s.velocity, kInf);
}

// Issue 15 A: a row's axis is kept as written and configures as its direction at any
// length, also where its plain norm overflows (1e154 three times; DBL_MAX).
TEST(ChainFile, HugeAxisConfiguresAsItsDirection) {
  const ChainFileResult r = parse_chain_text(
      "j1 revolute 0 0 0.1 0 0 0 1e154 1e154 1e154 -1 1 2\n"
      "j2 prismatic 0 0.2 0 0 0 0 1.7976931348623157e308 0 0 -1 1 2\n"
      "j3 revolute 0 0 0.1 0.3 0 0 0 -1e300 1e300 -1 1 2\n");
  ASSERT_TRUE(r.ok()) << r.error;
  EXPECT_EQ(r.chain->segments[0].axis, (std::array<double, 3>{1e154, 1e154, 1e154}));
  ChainKinematics<3> kin;
  ASSERT_EQ(kin.configure(*r.chain), ChainStatus::kOk);
  kin.update(Eigen::Vector3d::Zero());
  // At q = 0 the base-frame axes are the rows' axes turned by the rows' rpy (j3: roll 0.3).
  const Eigen::Vector3d j3 = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()) * Eigen::Vector3d(0, -1, 1).normalized();
  EXPECT_LE((kin.joint_axis(0) - Eigen::Vector3d(1, 1, 1).normalized()).cwiseAbs().maxCoeff(), 1e-16);
  EXPECT_EQ(kin.joint_axis(1), Eigen::Vector3d(1, 0, 0));
  EXPECT_LE((kin.joint_axis(2) - j3).cwiseAbs().maxCoeff(), 1e-16);
}

struct ErrorCase {
  const char* name;  // the test's name suffix
  const char* text;
  ChainFileStatus status;
  int line;
  const char* message;  // the whole error string, source "t.chain"
};

class ChainFileError : public ::testing::TestWithParam<ErrorCase> {};

TEST_P(ChainFileError, StatusLineAndMessage) {
  const ErrorCase& e = GetParam();
  const ChainFileResult r = parse_chain_text(e.text, "t.chain");
  EXPECT_FALSE(r.ok());
  EXPECT_FALSE(r.chain.has_value());
  EXPECT_EQ(r.status, e.status) << to_string(r.status);
  EXPECT_EQ(r.line, e.line);
  EXPECT_EQ(r.error, e.message);
}

INSTANTIATE_TEST_SUITE_P(
    AllPaths, ChainFileError,
    ::testing::Values(
        ErrorCase{"FieldCountShort", "# c\nj1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1\n", ChainFileStatus::kFieldCount, 2,
                  "t.chain:2: expected 14 fields (name type x y z roll pitch yaw axis_x axis_y axis_z lower upper "
                  "velocity), found 13"},
        ErrorCase{"FieldCountInlineComment", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2 # note\n",
                  ChainFileStatus::kFieldCount, 1,
                  "t.chain:1: expected 14 fields (name type x y z roll pitch yaw axis_x axis_y axis_z lower upper "
                  "velocity), found 16"},
        ErrorCase{"UnknownType", "j1 spherical 0 0 0.1 0 0 0 0 0 1 -1 1 2\n", ChainFileStatus::kUnknownType, 1,
                  "t.chain:1: unknown joint type 'spherical' (revolute, prismatic, continuous or fixed)"},
        ErrorCase{"TypeIsCaseSensitive", "j1 Revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\n", ChainFileStatus::kUnknownType, 1,
                  "t.chain:1: unknown joint type 'Revolute' (revolute, prismatic, continuous or fixed)"},
        ErrorCase{"BadNumberSuffix", "\nj1 revolute 0 0 0.1x 0 0 0 0 0 1 -1 1 2\n", ChainFileStatus::kBadNumber, 2,
                  "t.chain:2: z is not a number: '0.1x'"},
        ErrorCase{"BadNumberWord", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 one 2\n", ChainFileStatus::kBadNumber, 1,
                  "t.chain:1: upper is not a number: 'one'"},
        ErrorCase{"BadNumberDoubleSign", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 ++2\n", ChainFileStatus::kBadNumber, 1,
                  "t.chain:1: velocity is not a number: '++2'"},
        ErrorCase{"BadNumberOutOfRange", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 1e999\n", ChainFileStatus::kBadNumber, 1,
                  "t.chain:1: velocity is not a number: '1e999'"},
        ErrorCase{"NanGeometry", "j1 revolute 0 0 0.1 nan 0 0 0 0 1 -1 1 2\n", ChainFileStatus::kNotFinite, 1,
                  "t.chain:1: roll must be finite, found 'nan'"},
        ErrorCase{"InfiniteGeometryOnFixedRow",
                  "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\ntip fixed 0 -inf 0 0 0 0 1 0 0 nan nan nan\n",
                  ChainFileStatus::kNotFinite, 2, "t.chain:2: y must be finite, found '-inf'"},
        ErrorCase{"NanLowerLimit", "j1 revolute 0 0 0.1 0 0 0 0 0 1 nan 1 2\n", ChainFileStatus::kNotFinite, 1,
                  "t.chain:1: lower of moving joint 'j1' is NaN"},
        ErrorCase{"NanVelocity", "j1 prismatic 0 0 0.1 0 0 0 0 0 1 -1 1 nan\n", ChainFileStatus::kNotFinite, 1,
                  "t.chain:1: velocity of moving joint 'j1' is NaN"},
        ErrorCase{"ZeroAxis", "j1 revolute 0 0 0.1 0 0 0 0 0 0 -1 1 2\n", ChainFileStatus::kZeroAxis, 1,
                  "t.chain:1: the axis of moving joint 'j1' is zero (length below 1e-12)"},
        ErrorCase{"DenormalAxis", "j1 revolute 0 0 0.1 0 0 0 4.9e-324 0 -1e-310 -1 1 2\n", ChainFileStatus::kZeroAxis,
                  1, "t.chain:1: the axis of moving joint 'j1' is zero (length below 1e-12)"},
        ErrorCase{"TinyAxisAfterFixedZeroAxis",
                  "j0 fixed 0 0 0 0 0 0 0 0 0 nan nan nan\nj1 prismatic 0 0 0.1 0 0 0 1e-13 0 0 -1 1 2\n",
                  ChainFileStatus::kZeroAxis, 2,
                  "t.chain:2: the axis of moving joint 'j1' is zero (length below 1e-12)"},
        ErrorCase{"LimitsReversed", "j1 revolute 0 0 0.1 0 0 0 0 0 1 1 -1 2\n", ChainFileStatus::kLimitsReversed, 1,
                  "t.chain:1: lower limit '1' is above upper limit '-1'"},
        ErrorCase{"NegativeVelocity", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 -2\n", ChainFileStatus::kNegativeVelocity,
                  1, "t.chain:1: velocity limit '-2' is negative"},
        ErrorCase{"DuplicateName", "j1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\nj1 revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\n",
                  ChainFileStatus::kDuplicateName, 2, "t.chain:2: duplicate segment name 'j1'"},
        ErrorCase{"OnlyFixedRows", "# only fixed\nbase fixed 0 0 0.1 0 0 0 1 0 0 nan nan nan\n",
                  ChainFileStatus::kNoMovingJoint, 0,
                  "t.chain: no moving joint (revolute, prismatic or continuous row) in 1 segments"},
        ErrorCase{"EmptyText", "", ChainFileStatus::kNoMovingJoint, 0,
                  "t.chain: no moving joint (revolute, prismatic or continuous row) in 0 segments"}),
    [](const ::testing::TestParamInfo<ErrorCase>& param_info) { return std::string(param_info.param.name); });

TEST(ChainFile, TooManySegments) {
  std::string text = "# 33 rows\n";
  for (int i = 0; i < kChainFileMaxSegments + 1; ++i) {
    text += 'j';  // appended piecewise: GCC 12 -Wrestrict misfires on "literal" + std::string
    text += std::to_string(i);
    text += " revolute 0 0 0.1 0 0 0 0 0 1 -1 1 2\n";
  }
  const ChainFileResult r = parse_chain_text(text, "t.chain");
  EXPECT_EQ(r.status, ChainFileStatus::kTooManySegments);
  EXPECT_EQ(r.line, kChainFileMaxSegments + 2);
  EXPECT_EQ(r.error, "t.chain:34: more than 32 segments");
  // Exactly the capacity is fine, all of them moving joints.
  text.resize(text.rfind("j32"));
  const ChainFileResult full = parse_chain_text(text, "t.chain");
  ASSERT_TRUE(full.ok()) << full.error;
  EXPECT_EQ(full.chain->joint_count(), kChainFileMaxSegments);
}

TEST(ChainFile, FileNotFound) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "no_such_dir" / "none.chain";
  const ChainFileResult r = read_chain_file(p);
  EXPECT_EQ(r.status, ChainFileStatus::kFileNotFound);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.error, p.string() + ": no such file");
  EXPECT_FALSE(r.chain.has_value());
}

TEST(ChainFile, DirectoryIsUnreadable) {
  const std::filesystem::path p = ::testing::TempDir();
  const ChainFileResult r = read_chain_file(p);
  EXPECT_EQ(r.status, ChainFileStatus::kFileUnreadable);
  EXPECT_EQ(r.error, p.string() + ": is a directory");
}

TEST(ChainFile, ErrorsNameTheFileRead) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / "concerto_chain_file_test.chain";
  {
    std::ofstream out(p);
    out << kGoodRow << "j2 revolute 0 0 0.1 0 0 0 0 0 1 -1 1\n";
  }
  const ChainFileResult r = read_chain_file(p);
  std::filesystem::remove(p);
  EXPECT_EQ(r.status, ChainFileStatus::kFieldCount);
  EXPECT_EQ(r.line, 2);
  EXPECT_THAT(r.error, ::testing::StartsWith(p.string() + ":2: expected 14 fields"));
}

// ---------------------------------------------------------------------------------------
// Issue 15 B: what the reader takes in is bounded. Regular files only, refused without
// blocking or reading otherwise; kChainFileMaxBytes and kChainFileMaxLineBytes; errors
// quote a short excerpt of a field.

TEST(ChainFileLimits, DevZeroIsRefusedWithoutReading) {
  if (!std::filesystem::exists("/dev/zero")) GTEST_SKIP() << "no /dev/zero";
  const ChainFileResult r = read_chain_file("/dev/zero");
  EXPECT_EQ(r.status, ChainFileStatus::kFileUnreadable);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.error, "/dev/zero: is not a regular file (a character device)");
}

TEST(ChainFileLimits, FifoReturnsAtOnce) {
  const test::TemporaryFifo fifo;
  ASSERT_TRUE(fifo.created());
  const auto [in_time, r] =
      fifo.run_with_deadline([&] { return read_chain_file(fifo.path()); }, std::chrono::seconds(5));
  EXPECT_TRUE(in_time) << "read_chain_file blocked on a FIFO";
  EXPECT_EQ(r.status, ChainFileStatus::kFileUnreadable);
  EXPECT_EQ(r.error, fifo.path().string() + ": is not a regular file (a FIFO)");
}

TEST(ChainFileLimits, FileAboveTheSizeCapIsRefusedBeforeReading) {
  const test::SparseFile big(kChainFileMaxBytes + 1);
  ASSERT_TRUE(big.created());
  const ChainFileResult r = read_chain_file(big.path());
  EXPECT_EQ(r.status, ChainFileStatus::kFileTooLarge);
  EXPECT_EQ(r.line, 0);
  EXPECT_EQ(r.error, big.path().string() + ": the file is 1048577 bytes, above the reader's cap of 1048576 bytes");
}

// The caps are inclusive: a file of exactly kChainFileMaxBytes, with lines of exactly
// kChainFileMaxLineBytes (plus their '\n'), reads.
TEST(ChainFileLimits, FileAndLinesAtTheCapsRead) {
  const test::TemporaryPath file(".chain");
  std::string comment(static_cast<std::size_t>(kChainFileMaxLineBytes), ' ');
  comment[0] = '#';
  std::string text = kGoodRow;
  while (text.size() + comment.size() + 1 <= static_cast<std::size_t>(kChainFileMaxBytes)) (text += comment) += '\n';
  text.append(static_cast<std::size_t>(kChainFileMaxBytes) - text.size() - 1, '#') += '\n';
  ASSERT_EQ(text.size(), static_cast<std::size_t>(kChainFileMaxBytes));
  std::ofstream(file.path(), std::ios::binary) << text;
  const ChainFileResult r = read_chain_file(file.path());
  ASSERT_TRUE(r.ok()) << r.error.substr(0, 200);
  EXPECT_EQ(r.chain->joint_count(), 1);
  // One byte more than the file cap, then one more than the line cap.
  std::ofstream(file.path(), std::ios::binary) << text << '#';
  EXPECT_EQ(read_chain_file(file.path()).status, ChainFileStatus::kFileTooLarge);
  const ChainFileResult line = parse_chain_text(std::string(kGoodRow) + comment + " \n", "t.chain");
  EXPECT_EQ(line.status, ChainFileStatus::kLineTooLong);
  EXPECT_EQ(line.line, 2);
  EXPECT_EQ(line.error, "t.chain:2: the line is longer than the reader's cap of 4096 bytes");
}

// A stream has no size to check first: reading stops at the cap (here a stream of comment
// lines that would go on for 4 MiB; 64 bytes a line, so line 16385 passes 1 MiB).
TEST(ChainFileLimits, EndlessStreamStopsAtTheSizeCap) {
  test::RepeatingText endless("# " + std::string(61, '-') + "\n", 4 * static_cast<std::uint64_t>(kChainFileMaxBytes));
  std::istream in(&endless);
  const ChainFileResult r = parse_chain(in, "t.chain");
  EXPECT_EQ(r.status, ChainFileStatus::kFileTooLarge);
  EXPECT_EQ(r.line, 16385);
  EXPECT_EQ(r.error, "t.chain:16385: the text passes the reader's cap of 1048576 bytes at this line");
}

TEST(ChainFileLimits, LongFieldsAreQuotedAsAShortExcerpt) {
  const std::string long_field(4000, 'x');
  const ChainFileResult r = parse_chain_text("j1 revolute 0 0 " + long_field + " 0 0 0 0 0 1 -1 1 2\n", "t.chain");
  EXPECT_EQ(r.status, ChainFileStatus::kBadNumber);
  EXPECT_EQ(r.error, "t.chain:1: z is not a number: 'xxxxxxxxxxxxxxxxxxxxxxxxxxxxxxxx...' (4000 bytes)");
  const ChainFileResult name = parse_chain_text(
      std::string(3000, 'n') + " revolute 0 0 0 0 0 0 0 0 0 -1 1 2\n", "t.chain");
  EXPECT_EQ(name.status, ChainFileStatus::kZeroAxis);
  EXPECT_EQ(name.error,
            "t.chain:1: the axis of moving joint 'nnnnnnnnnnnnnnnnnnnnnnnnnnnnnnnn...' (3000 bytes) is zero (length "
            "below 1e-12)");
  // Bytes a terminal would act on are shown escaped.
  const ChainFileResult control = parse_chain_text("j1 revolute 0 0 0.1\x1b[2J 0 0 0 0 0 1 -1 1 2\n", "t.chain");
  EXPECT_EQ(control.error, "t.chain:1: z is not a number: '0.1\\x1b[2J'");
}

// The 50 MB field: a file that size is above the file cap, refused before reading;
// as a stream it is above the line cap. The error stays short either way.
TEST(ChainFileLimits, FiftyMegabyteFieldGivesAShortError) {
  const std::string row = "j1 revolute 0 0 " + std::string(50'000'000, '7') + " 0 0 0 0 0 1 -1 1 2\n";
  const test::TemporaryPath file(".chain");
  std::ofstream(file.path(), std::ios::binary) << row;
  const ChainFileResult r = read_chain_file(file.path());
  EXPECT_EQ(r.status, ChainFileStatus::kFileTooLarge);
  EXPECT_EQ(r.error, file.path().string() + ": the file is 50000036 bytes, above the reader's cap of 1048576 bytes");
  std::istringstream in(row);
  const ChainFileResult s = parse_chain(in, "t.chain");
  EXPECT_EQ(s.status, ChainFileStatus::kLineTooLong);
  EXPECT_EQ(s.error, "t.chain:1: the line is longer than the reader's cap of 4096 bytes");
}

// The 40 MB line of 20 M fields cost 900 MB (1.2 GB requested in all): now a file
// that size is refused by its size, and as a stream the reader holds one capped line and
// counts fields without storing them, so what it allocates is bounded by the caps (the
// line buffer, the file buffer, the message), whatever the line.
TEST(ChainFileLimits, LineOfManyFieldsCostsBoundedMemory) {
  const test::TemporaryPath file(".chain");
  {
    std::string line;
    line.reserve(40'000'001);
    for (int i = 0; i < 20'000'000; ++i) line += "0 ";
    line += '\n';
    std::ofstream(file.path(), std::ios::binary) << line;
  }
  test::RepeatingText fields_without_end("0 ", 40'000'000);  // one line of 20 M fields
  std::istream stream(&fields_without_end);
  ChainFileResult from_file;
  ChainFileResult from_stream;
  std::uint64_t file_bytes = 0;
  std::uint64_t stream_bytes = 0;
  {
    test::CountingScope scope;
    from_file = read_chain_file(file.path());
    file_bytes = scope.bytes_requested();
  }
  {
    test::CountingScope scope;
    from_stream = parse_chain(stream, "t.chain");
    stream_bytes = scope.bytes_requested();
  }
  EXPECT_EQ(from_file.status, ChainFileStatus::kFileTooLarge);
  EXPECT_LE(file_bytes, 4u * 1024u);
  EXPECT_EQ(from_stream.status, ChainFileStatus::kLineTooLong);
  EXPECT_LE(stream_bytes, 8u * 1024u);
  // Within the line cap: 2048 fields on one line are counted, not stored.
  std::string fields;
  for (int i = 0; i < 2048; ++i) fields += "f ";
  std::istringstream in(fields);  // built outside the scope: its copy of the text is not the reader's
  ChainFileResult r;
  std::uint64_t bytes = 0;
  {
    test::CountingScope scope;
    r = parse_chain(in, "t.chain");
    bytes = scope.bytes_requested();
  }
  EXPECT_EQ(r.error,
            "t.chain:1: expected 14 fields (name type x y z roll pitch yaw axis_x axis_y axis_z lower upper velocity), "
            "found 2048");
  EXPECT_LE(bytes, 8u * 1024u);
}

TEST(ChainFile, StatusStrings) {
  EXPECT_STREQ(to_string(ChainFileStatus::kOk), "ok");
  EXPECT_STREQ(to_string(ChainFileStatus::kZeroAxis), "a moving joint has a zero axis");
  EXPECT_STREQ(to_string(ChainFileStatus::kFileTooLarge), "the file is larger than the reader's cap");
  EXPECT_STREQ(to_string(ChainFileStatus::kLineTooLong), "a line is longer than the reader's cap");
  EXPECT_THAT(to_string(ChainFileStatus::kTooManySegments), HasSubstr("too many"));
}

// write_chain: what it writes reads back to the same segments and names, bit for bit, for
// the refdata chains and a chain with every row type, awkward numbers and a continuous joint.
TEST(ChainFileWriter, WrittenTableReadsBackExactly) {
  std::vector<ChainFileResult> chains;
  for (const char* f : {"refdata/kinematics/iiwa14.chain", "refdata/kinematics/lwr4.chain"}) {
    const std::filesystem::path file = test::shared_file(f);
    if (!file.empty()) chains.push_back(read_chain_file(file));
  }
  ChainFileResult mixed;
  mixed.chain.emplace();
  const std::vector<ChainSegment> rows{
      {JointType::kPrismatic, {0.1, -0.0, 1e-300}, {0.1, 0.2, 0.30000000000000004}, {1, 2, 0.5}, -0.4, 2.5, 1.0},
      {JointType::kRevolute, {0, 0, 0.333}, {-1.5707963267948966, 0, 0}, {0, 0, 1}, -kInf, kInf, 3.2},
      {JointType::kRevolute, {1e154, 0, 0}, {0, 0, 0}, {0, -1, 0}, -2.0943951023931953, kInf, kInf},
      {JointType::kFixed, {0, 0, 0.126}, {0, 1.2, 0}, {1, 0, 0}, 0, 0, 0},
  };
  for (const ChainSegment& r : rows) mixed.chain->segments[static_cast<std::size_t>(mixed.chain->segment_count++)] = r;
  mixed.names = {"rail", "spin", "half_open", "tool"};
  chains.push_back(mixed);
  for (const ChainFileResult& c : chains) {
    ASSERT_TRUE(c.ok()) << c.error;
    std::ostringstream text;
    std::string error;
    ASSERT_EQ(write_chain(text, *c.chain, c.names, error), ChainFileStatus::kOk) << error;
    const ChainFileResult back = parse_chain_text(text.str(), "written");
    ASSERT_TRUE(back.ok()) << back.error << "\n" << text.str();
    EXPECT_EQ(back.names, c.names);
    ASSERT_EQ(back.chain->segment_count, c.chain->segment_count);
    for (int i = 0; i < c.chain->segment_count; ++i) {
      const ChainSegment& a = c.chain->segments[static_cast<std::size_t>(i)];
      const ChainSegment& b = back.chain->segments[static_cast<std::size_t>(i)];
      SCOPED_TRACE(c.names[static_cast<std::size_t>(i)]);
      EXPECT_EQ(a.type, b.type);
      EXPECT_EQ(a.xyz, b.xyz);
      EXPECT_EQ(std::signbit(a.xyz[1]), std::signbit(b.xyz[1]));
      EXPECT_EQ(a.rpy, b.rpy);
      EXPECT_EQ(a.axis, b.axis);
      EXPECT_EQ(a.lower, b.lower);
      EXPECT_EQ(a.upper, b.upper);
      EXPECT_EQ(a.velocity, b.velocity);
    }
  }
  std::ostringstream text;
  std::string error;
  ASSERT_EQ(write_chain(text, *mixed.chain, mixed.names, error), ChainFileStatus::kOk);
  EXPECT_THAT(text.str(), HasSubstr("\nspin continuous 0 0 0.333 -1.5707963267948966 0 0 0 0 1 -inf inf 3.2\n"));
  EXPECT_THAT(text.str(), HasSubstr("\nhalf_open revolute 1e+154 0 0 0 0 0 0 -1 0 -2.0943951023931953 inf inf\n"));
}

TEST(ChainFileWriter, RefusesNamesARowCannotHold) {
  SerialChain<kChainFileMaxSegments> chain;
  chain.segments[0] = {JointType::kRevolute, {0, 0, 0.1}, {0, 0, 0}, {0, 0, 1}, -1, 1, 1};
  chain.segments[1] = chain.segments[0];
  chain.segment_count = 2;
  std::string error;
  std::ostringstream out;
  EXPECT_EQ(write_chain(out, chain, {"a", "b c"}, error), ChainFileStatus::kUnwritableName);
  EXPECT_THAT(error, HasSubstr("segment 2 is named 'b c'"));
  EXPECT_EQ(write_chain(out, chain, {"#a", "b"}, error), ChainFileStatus::kUnwritableName);
  EXPECT_EQ(write_chain(out, chain, {"a", std::string("b\x01")}, error), ChainFileStatus::kUnwritableName);
  EXPECT_THAT(error, HasSubstr("'b\\x01'"));
  EXPECT_EQ(write_chain(out, chain, {"a"}, error), ChainFileStatus::kUnwritableName);
  EXPECT_THAT(error, HasSubstr("2 segments but 1 names"));
  EXPECT_EQ(write_chain(out, chain, {"a", "a"}, error), ChainFileStatus::kDuplicateName);
  EXPECT_THAT(error, HasSubstr("segments 1 and 2 are both named 'a'"));
  EXPECT_TRUE(out.str().empty());
  EXPECT_STREQ(to_string(ChainFileStatus::kUnwritableName), "a segment name a row cannot hold");
}

}  // namespace
}  // namespace concerto::io
