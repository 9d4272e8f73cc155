// The golden trace of the in-process dual-arm assembly (seed 1, with the pushes): every
// cycle's joint commands of both arms, kept so that a refactor that should not change the
// behaviour proves it did not, to within 1e-9 rad.
//
// The data (tests/board/data/assembly_golden_seed1.tar.xz, extracted by CMake into the
// build tree) holds one row per cycle: the 14 commanded positions (iiwa 0-6, LWR4 7-13) in
// units of kQuantum, each as its difference from the prediction 2 v[k-1] - v[k-2] (v[0] for
// the second row, 0 for the first): integers, so exact, and a smooth motion's are small
// enough to compress to under half a megabyte. Only a change of the cell's
// behaviour itself regenerates it (the paper's-experiment issue), with
//   concerto_board_golden_trace_test --write-golden=assembly_golden_seed1.txt
//   tar -cJf tests/board/data/assembly_golden_seed1.tar.xz assembly_golden_seed1.txt
// and says why in its commit.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/assembly_simulation.hpp"

namespace concerto::test {
namespace {

constexpr double kQuantum = 1e-10;    // rad per unit of the file: a tenth of the tolerance
constexpr double kTolerance = 1e-9;   // rad, per joint and cycle
constexpr int kJoints = 14;
using Row = std::array<std::int64_t, kJoints>;

// The second-order prediction of row k from the rows before it.
Row predicted(const std::vector<Row>& rows, std::size_t k) {
  Row p{};
  for (std::size_t j = 0; j < p.size(); ++j)
    p[j] = k == 0 ? 0 : k == 1 ? rows[0][j] : 2 * rows[k - 1][j] - rows[k - 2][j];
  return p;
}

const char* g_write_golden = nullptr;  // --write-golden=PATH: write the data instead of comparing

// Every cycle's commands, quantized.
std::vector<Row> run_commands() {
  board::AssemblyOptions options;  // seed 1, pushes, the default duration (the run ends when both finish)
  board::AssemblySimulation sim(options);
  std::vector<Row> rows;
  rows.reserve(60'000);
  bool going = true;
  while (going) {
    going = sim.step();
    Row row{};
    const auto& iiwa = sim.controller().robot_output<board::cell::kIiwaArm>().command.position;
    const auto& lwr = sim.controller().robot_output<board::cell::kLwrArm>().command.position;
    for (std::size_t j = 0; j < 7; ++j) {
      row[j] = std::llround(iiwa[j] / kQuantum);
      row[7 + j] = std::llround(lwr[j] / kQuantum);
    }
    rows.push_back(row);
  }
  return rows;
}

bool write_golden(const std::vector<Row>& rows, const char* path) {
  std::ofstream out(path);
  out << "# concerto golden trace: in-process dual-arm assembly, seed 1, pushes; " << rows.size()
      << " cycles; joint commands iiwa 0-6, LWR4 7-13 in units of 1e-10 rad, each less 2 v[k-1] - v[k-2]\n";
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const Row p = predicted(rows, k);
    for (std::size_t j = 0; j < p.size(); ++j) out << (j > 0 ? " " : "") << rows[k][j] - p[j];
    out << '\n';
  }
  out.close();
  return static_cast<bool>(out);
}

// The golden rows, or an empty vector with `error` set.
std::vector<Row> read_golden(const std::string& path, std::string& error) {
  std::ifstream in(path);
  if (!in) {
    error = "cannot read " + path;
    return {};
  }
  std::vector<Row> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    Row delta{};
    for (auto& d : delta) fields >> d;
    std::string rest;
    if (fields.fail() || (fields >> rest)) {
      error = path + ":" + std::to_string(number) + ": not 14 integers";
      return {};
    }
    Row value = predicted(rows, rows.size());
    for (std::size_t j = 0; j < delta.size(); ++j) value[j] += delta[j];
    rows.push_back(value);
  }
  return rows;
}

TEST(GoldenTrace, TheAssemblyCommandsEveryCycleAsRecorded) {
  const std::vector<Row> rows = run_commands();
  if (g_write_golden != nullptr) {
    ASSERT_TRUE(write_golden(rows, g_write_golden)) << g_write_golden;
    GTEST_SKIP() << "wrote " << rows.size() << " cycles to " << g_write_golden;
  }
  std::string error;
  const std::vector<Row> golden = read_golden(CONCERTO_GOLDEN_TRACE, error);
  ASSERT_TRUE(error.empty()) << error;
  ASSERT_GT(golden.size(), 40'000u) << "the run lasts about 54 s at 1 kHz";
  EXPECT_EQ(rows.size(), golden.size()) << "the run ended at another cycle";
  double worst = 0.0;
  std::size_t worst_cycle = 0;
  int worst_joint = 0;
  std::size_t first_over = 0;
  bool over = false;
  const std::size_t n = std::min(rows.size(), golden.size());
  for (std::size_t k = 0; k < n; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      const auto i = static_cast<std::size_t>(j);
      const double d = kQuantum * static_cast<double>(std::llabs(rows[k][i] - golden[k][i]));
      if (d > worst) {
        worst = d;
        worst_cycle = k;
        worst_joint = j;
      }
      if (d > kTolerance && !over) {
        over = true;
        first_over = k;
      }
    }
  }
  EXPECT_LE(worst, kTolerance) << "largest difference " << worst << " rad at cycle " << worst_cycle << " joint "
                               << worst_joint << "; first beyond 1e-9 rad at cycle " << first_over;
  std::printf("golden trace: %zu cycles, largest difference %.3g rad (cycle %zu, joint %d)\n", n, worst, worst_cycle,
              worst_joint);
}

}  // namespace
}  // namespace concerto::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--write-golden=", 15) == 0) concerto::test::g_write_golden = argv[i] + 15;
  return RUN_ALL_TESTS();
}
