// The concerto-qp host tool run as a process: its printed objectives against the published
// Maros-Meszaros optima and the bench optima, --solution, the capacity, error exits, --help.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "concerto/io/qp_file.hpp"
#include "support/run_tool.hpp"
#include "support/shared_data.hpp"

namespace concerto {
namespace {

using ::testing::HasSubstr;

// Every QP here is solved to the primal tolerance of the default settings (1e-9 on unit
// rows in the scaled space); in the problems' units the violations stay below this.
constexpr double kViolationTolerance = 1e-7;

using RunResult = test::ToolRun;

RunResult run_tool(const std::vector<std::string>& args) { return test::run_tool(CONCERTO_QP_PATH, args); }

// One result line: FILE STATUS OBJECTIVE ITERATIONS VIOLATION MEDIAN_US.
struct ResultLine {
  std::string file;
  std::string status;
  double objective = 0.0;
  int iterations = -1;
  double violation = -1.0;
  double median_us = -1.0;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

// False when the line does not have the six fields with numbers where numbers belong.
bool parse_result(const std::string& line, ResultLine& r) {
  std::istringstream in(line);
  std::string extra;
  if (!(in >> r.file >> r.status >> r.objective >> r.iterations >> r.violation >> r.median_us)) return false;
  return !(in >> extra);
}

// A line of numbers, all of them; false on anything else.
bool parse_numbers(const std::string& line, std::vector<double>& values) {
  std::istringstream in(line);
  values.clear();
  double v = 0.0;
  while (in >> v) values.push_back(v);
  return in.eof();
}

// OPTIMA.txt: `NAME n m n_eq r f_opt f_opt_minus_r` per problem, '#' lines are comments.
struct Optimum {
  int n = 0;
  int m = 0;
  double f_opt_minus_r = 0.0;
};

std::map<std::string, Optimum> read_optima(const std::filesystem::path& file) {
  std::map<std::string, Optimum> optima;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string name;
    Optimum o;
    int equalities = 0;
    double r = 0.0;
    double f_opt = 0.0;
    if (fields >> name >> o.n >> o.m >> equalities >> r >> f_opt >> o.f_opt_minus_r) optima[name] = o;
  }
  return optima;
}

std::filesystem::path temp_file(const char* name) { return std::filesystem::path(::testing::TempDir()) / name; }

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

void expect_within_optimum(const ResultLine& r, double optimum) {
  EXPECT_EQ(r.status, "optimal") << r.file;
  EXPECT_NEAR(r.objective, optimum, 1e-6 * std::max(1.0, std::abs(optimum))) << r.file;
  EXPECT_GE(r.iterations, 0) << r.file;
  EXPECT_GE(r.violation, 0.0) << r.file;
  EXPECT_LE(r.violation, kViolationTolerance) << r.file;
  EXPECT_GT(r.median_us, 0.0) << r.file;
}

TEST(ConcertoQp, MarosMeszarosObjectivesMatchPublishedOptima) {
  CONCERTO_REQUIRE_SHARED_FILE(optima_file, "refdata/qp/OPTIMA.txt");
  const std::map<std::string, Optimum> optima = read_optima(optima_file);
  ASSERT_EQ(optima.size(), 14u);
  std::vector<std::string> args{"--repeat", "3"};
  for (const auto& [name, optimum] : optima) {
    std::string path = (optima_file.parent_path() / name).string();
    path += ".txt";
    args.push_back(path);
  }
  const RunResult r = run_tool(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), optima.size()) << r.out;
  auto expected = optima.begin();
  for (const std::string& line : lines) {
    ResultLine result;
    ASSERT_TRUE(parse_result(line, result)) << line;
    EXPECT_EQ(std::filesystem::path(result.file).stem().string(), expected->first);
    expect_within_optimum(result, expected->second.f_opt_minus_r);
    ++expected;
  }
}

// Every QP file in refdata/qp has an optimum in OPTIMA.txt, so the test above misses none.
TEST(ConcertoQp, OptimaCoverEveryRefdataFile) {
  CONCERTO_REQUIRE_SHARED_FILE(optima_file, "refdata/qp/OPTIMA.txt");
  const std::map<std::string, Optimum> optima = read_optima(optima_file);
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(optima_file.parent_path())) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".txt" || stem == "OPTIMA") continue;
    ++files;
    ASSERT_TRUE(optima.contains(stem)) << stem;
    const io::QpFileResult read = io::read_qp_file(entry.path());
    ASSERT_TRUE(read.ok()) << read.error;
    EXPECT_EQ(read.data->variables(), optima.at(stem).n) << stem;
    EXPECT_EQ(read.data->rows(), optima.at(stem).m) << stem;
  }
  EXPECT_EQ(files, static_cast<int>(optima.size()));
}

// The optima of bench/README.md (10 significant digits).
TEST(ConcertoQp, BenchObjectivesMatchTheirOptima) {
  CONCERTO_REQUIRE_SHARED_FILE(task, "bench/a_task16.txt");
  CONCERTO_REQUIRE_SHARED_FILE(random, "bench/b_rand30x60.txt");
  const RunResult r = run_tool({task.string(), random.string(), "--repeat", "5"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 2u) << r.out;
  ResultLine a;
  ResultLine b;
  ASSERT_TRUE(parse_result(lines[0], a)) << lines[0];
  ASSERT_TRUE(parse_result(lines[1], b)) << lines[1];
  EXPECT_EQ(a.file, task.string());
  EXPECT_EQ(b.file, random.string());
  expect_within_optimum(a, -0.6220359731);
  expect_within_optimum(b, -4.6862935442);
}

// --solution: x has n components, and the printed objective and violation are those of x.
TEST(ConcertoQp, SolutionLines) {
  CONCERTO_REQUIRE_SHARED_FILE(hs118, "refdata/qp/HS118.txt");
  CONCERTO_REQUIRE_SHARED_FILE(random, "bench/b_rand30x60.txt");
  const RunResult r = run_tool({"--solution", hs118.string(), random.string(), "--repeat", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  for (int k = 0; k < 2; ++k) {
    ResultLine result;
    ASSERT_TRUE(parse_result(lines[static_cast<std::size_t>(2 * k)], result)) << r.out;
    const io::QpFileResult read = io::read_qp_file(k == 0 ? hs118 : random);
    ASSERT_TRUE(read.ok()) << read.error;
    const io::QpData& d = *read.data;
    std::vector<double> values;
    ASSERT_TRUE(parse_numbers(lines[static_cast<std::size_t>(2 * k + 1)], values)) << r.out;
    ASSERT_EQ(static_cast<int>(values.size()), d.variables()) << r.out;
    const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(values.data(), d.variables());
    const double objective = 0.5 * x.dot(d.P * x) + d.q.dot(x);
    EXPECT_NEAR(result.objective, objective, 1e-13 * std::max(1.0, std::abs(objective))) << result.file;
    const Eigen::VectorXd ax = d.A * x;
    double violation = 0.0;
    for (int j = 0; j < d.variables(); ++j) violation = std::max({violation, d.lb[j] - x[j], x[j] - d.ub[j]});
    for (int i = 0; i < d.rows(); ++i) violation = std::max({violation, d.l[i] - ax[i], ax[i] - d.u[i]});
    char printed[32];  // the violation is printed with %.3g
    std::snprintf(printed, sizeof printed, "%.3g", violation);
    EXPECT_EQ(result.violation, std::strtod(printed, nullptr)) << result.file;
  }
}

// Exactly the capacity, 128 variables and 512 rows: H = I, f = -1, row i bounds
// (1 + floor(i / 128)) x_(i mod 128) <= 0.5, so the rows 4 x_j <= 0.5 hold x = 1/8 and the
// objective is 128 (1/128 - 1/8) = -15.
TEST(ConcertoQp, SolvesAtCapacity) {
  constexpr int n = 128;
  constexpr int m = 512;
  io::QpData d;
  d.P = Eigen::MatrixXd::Identity(n, n);
  d.q = Eigen::VectorXd::Constant(n, -1.0);
  d.A = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) d.A(i, i % n) = 1.0 + i / n;
  d.l = Eigen::VectorXd::Constant(m, -std::numeric_limits<double>::infinity());
  d.u = Eigen::VectorXd::Constant(m, 0.5);
  d.lb = Eigen::VectorXd::Constant(n, -10.0);
  d.ub = Eigen::VectorXd::Constant(n, 10.0);
  const std::filesystem::path p = temp_file("concerto_qp_test_capacity.txt");
  ASSERT_TRUE(io::write_qp_file(p, d));
  const RunResult r = run_tool({"--repeat", "1", p.string()});
  std::filesystem::remove(p);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ResultLine result;
  ASSERT_TRUE(parse_result(r.out.substr(0, r.out.find('\n')), result)) << r.out;
  expect_within_optimum(result, -15.0);
}

TEST(ConcertoQp, LargerThanCapacityIsAnError) {
  const std::filesystem::path wide = temp_file("concerto_qp_test_wide.txt");
  io::QpData d;
  d.P = Eigen::MatrixXd::Identity(129, 129);
  d.q = Eigen::VectorXd::Zero(129);
  d.A.resize(0, 129);
  d.l.resize(0);
  d.u.resize(0);
  d.lb = Eigen::VectorXd::Constant(129, -1.0);
  d.ub = Eigen::VectorXd::Constant(129, 1.0);
  ASSERT_TRUE(io::write_qp_file(wide, d));
  const std::filesystem::path tall = temp_file("concerto_qp_test_tall.txt");
  io::QpData t;
  t.P = Eigen::MatrixXd::Identity(1, 1);
  t.q = Eigen::VectorXd::Zero(1);
  t.A = Eigen::MatrixXd::Ones(513, 1);
  t.l = Eigen::VectorXd::Constant(513, -1.0);
  t.u = Eigen::VectorXd::Constant(513, 1.0);
  t.lb = Eigen::VectorXd::Constant(1, -1.0);
  t.ub = Eigen::VectorXd::Constant(1, 1.0);
  ASSERT_TRUE(io::write_qp_file(tall, t));
  const RunResult r = run_tool({wide.string(), tall.string()});
  std::filesystem::remove(wide);
  std::filesystem::remove(tall);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_THAT(r.err, HasSubstr(wide.string() + ": 129 variables and 0 rows exceed the capacity of 128 variables and "
                                               "512 rows"));
  EXPECT_THAT(r.err, HasSubstr(tall.string() + ": 1 variables and 513 rows exceed the capacity"));
}

// A solve's status is printed, not an error: x >= 1 against x <= 0 is infeasible, exit 0.
TEST(ConcertoQp, InfeasibleIsAStatusNotAnError) {
  const std::filesystem::path p = temp_file("concerto_qp_test_infeasible.txt");
  write_text(p, "1 1\n1\n0\n1\n1\ninf\n-inf\n0\n");
  const RunResult r = run_tool({"--repeat", "1", p.string()});
  std::filesystem::remove(p);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ResultLine result;
  ASSERT_TRUE(parse_result(r.out.substr(0, r.out.find('\n')), result)) << r.out;
  EXPECT_EQ(result.status, "infeasible");
  EXPECT_GT(result.violation, 0.0);
}

TEST(ConcertoQp, UnreadableFileStillSolvesTheOthers) {
  CONCERTO_REQUIRE_SHARED_FILE(hs21, "refdata/qp/HS21.txt");
  const std::string missing = temp_file("no_such_qp.txt").string();
  const RunResult r = run_tool({missing, hs21.string(), "--repeat", "1"});
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_THAT(r.err, HasSubstr(missing + ": no such file"));
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  ResultLine result;
  ASSERT_TRUE(parse_result(lines[0], result)) << r.out;
  EXPECT_EQ(result.file, hs21.string());
  expect_within_optimum(result, 0.04);
}

// The file of issue 15 (lb = ub = 1e155, whose objective 1e310 overflows): the tool prints
// the solver's refusal, never "optimal" with a bound violated by 1e155.
TEST(ConcertoQp, OverflowingProblemIsReportedInaccurate) {
  const std::filesystem::path p = temp_file("concerto_qp_test_1e155.txt");
  write_text(p, "2 0\n1 0\n0 1\n0 0\n1e155 1e155\n1e155 1e155\n");
  const RunResult r = run_tool({"--repeat", "1", p.string()});
  std::filesystem::remove(p);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> lines = lines_of(r.out);
  ASSERT_EQ(lines.size(), 1u) << r.out;
  std::istringstream fields(lines[0]);
  std::string file;
  std::string status;
  ASSERT_TRUE(fields >> file >> status) << lines[0];
  EXPECT_EQ(file, p.string());
  EXPECT_EQ(status, "inaccurate") << lines[0];  // the objective field reads inf
}

TEST(ConcertoQp, MalformedFileNamesLineAndColumn) {
  const std::filesystem::path p = temp_file("concerto_qp_test_bad.txt");
  write_text(p, "2 1\n0.02 0.0\n0.0 2.0\n0.0 0.0\n10.0 -1.0\n10.0\ninf\n2.0 -50.0\n50.0 fifty\n");
  const RunResult r = run_tool({p.string()});
  std::filesystem::remove(p);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty());
  EXPECT_THAT(r.err, HasSubstr(p.string() + ":9:6: ub(2) is not a number: 'fifty'"));
}

TEST(ConcertoQp, UsageErrors) {
  const RunResult none = run_tool({});
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_THAT(none.err, HasSubstr("missing FILE"));
  EXPECT_THAT(none.err, HasSubstr("usage: concerto-qp"));
  const RunResult only_options = run_tool({"--solution", "--repeat", "3"});
  EXPECT_EQ(only_options.exit_code, 2);
  EXPECT_THAT(only_options.err, HasSubstr("missing FILE"));
  const RunResult unknown = run_tool({"--frobnicate", "x.txt"});
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_THAT(unknown.err, HasSubstr("unknown option '--frobnicate'"));
  for (const char* bad : {"0", "-3", "ten", "2.5"}) {
    const RunResult r = run_tool({"--repeat", bad, "x.txt"});
    EXPECT_EQ(r.exit_code, 2) << bad;
    EXPECT_THAT(r.err, HasSubstr(std::string("--repeat needs a count N >= 1, found '") + bad + "'"));
  }
  const RunResult last = run_tool({"x.txt", "--repeat"});
  EXPECT_EQ(last.exit_code, 2);
  EXPECT_THAT(last.err, HasSubstr("--repeat needs a count N >= 1"));
  EXPECT_TRUE(last.out.empty());
}

TEST(ConcertoQp, Help) {
  const RunResult r = run_tool({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty());
  EXPECT_THAT(r.out, HasSubstr("usage: concerto-qp [--solution] [--repeat N] FILE..."));
  for (const char* column : {"FILE", "STATUS", "OBJECTIVE", "ITERATIONS", "VIOLATION", "MEDIAN_US"}) {
    EXPECT_THAT(r.out, HasSubstr(std::string("  ") + column + " ")) << column;
  }
  EXPECT_THAT(r.out, HasSubstr("iteration_limit"));
  EXPECT_THAT(r.out, HasSubstr("invalid_settings"));
  EXPECT_THAT(r.out, HasSubstr("inaccurate"));
  EXPECT_THAT(r.out, HasSubstr("0.5 x'Px + q'x"));
  EXPECT_THAT(r.out, HasSubstr("%.17g"));
  EXPECT_THAT(r.out, HasSubstr("microseconds"));
  EXPECT_THAT(r.out, HasSubstr("--solution"));
  EXPECT_THAT(r.out, HasSubstr("--repeat N"));
  EXPECT_THAT(r.out, HasSubstr("128 variables and 512 general rows"));
  EXPECT_THAT(r.out, HasSubstr("Exit status"));
  EXPECT_EQ(run_tool({"-h"}).out, r.out);
  EXPECT_EQ(run_tool({"HS21.txt", "--help"}).out, r.out);
}

}  // namespace
}  // namespace concerto
