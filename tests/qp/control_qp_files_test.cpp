// The controller's own QPs (bench/data/control_qp, written by scripts/control_qp_data from a
// run of the cell): every level and eTaSL-form file solves to its KKT conditions and to the
// objective its MANIFEST recorded, in no more iterations than pinned here, cold and warm, so
// that a solver change which costs the control cycle fails CI and not only bench/.

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "concerto/qp/dual_active_set_solver.hpp"
#include "qp/kkt_residuals.hpp"
#include "qp/qp_test_problems.hpp"

namespace concerto::test {
namespace {

constexpr int kMaxVariables = 48;  // the eTaSL form: 16 columns and 28 slacks
constexpr int kMaxRows = 40;
using Problem = qp::QpProblem<kMaxVariables, kMaxRows>;
using Solver = qp::DualActiveSetSolver<kMaxVariables, kMaxRows>;

const std::string kData = CONCERTO_CONTROL_QP_DATA_DIR;

// Iterations (passes of the dual iteration, QpSettings::max_iterations' unit) measured at the
// commit that added this test: cold (fresh solver) and warm (after the previous cycle's file:
// a level's `prev` partner, the eTaSL window's previous cycle), equal or fewer allowed. The
// level-1 files took 4-15 cold before the proximal path started at 0 projected onto the
// bounds, the eTaSL files 40 before their equalities started in the working set.
struct Pinned {
  const char* file;
  int cold;
  int warm;
};
constexpr Pinned kPinned[] = {
    {"levels/approach_1_cycle955_level1.txt", 1, 1},
    {"levels/approach_1_cycle955_level2.txt", 1, 1},
    {"levels/approach_2_cycle2665_level1.txt", 1, 1},
    {"levels/approach_2_cycle2665_level2.txt", 1, 1},
    {"levels/approach_3_cycle4375_level1.txt", 1, 1},
    {"levels/approach_3_cycle4375_level2.txt", 1, 1},
    {"levels/approach_4_cycle6085_level1.txt", 1, 1},
    {"levels/approach_4_cycle6085_level2.txt", 2, 1},
    {"levels/guarded_1_cycle36548_level1.txt", 1, 1},
    {"levels/guarded_1_cycle36548_level2.txt", 1, 1},
    {"levels/guarded_2_cycle37803_level1.txt", 1, 1},
    {"levels/guarded_2_cycle37803_level2.txt", 1, 1},
    {"levels/guarded_3_cycle46330_level1.txt", 1, 1},
    {"levels/guarded_3_cycle46330_level2.txt", 1, 1},
    {"levels/guarded_4_cycle47585_level1.txt", 1, 1},
    {"levels/guarded_4_cycle47585_level2.txt", 1, 1},
    {"levels/insertion_1_cycle39008_level1.txt", 1, 1},
    {"levels/insertion_1_cycle39008_level2.txt", 1, 1},
    {"levels/insertion_2_cycle40165_level1.txt", 1, 1},
    {"levels/insertion_2_cycle40165_level2.txt", 1, 1},
    {"levels/insertion_3_cycle48811_level1.txt", 1, 1},
    {"levels/insertion_3_cycle48811_level2.txt", 1, 1},
    {"levels/insertion_4_cycle49968_level1.txt", 1, 1},
    {"levels/insertion_4_cycle49968_level2.txt", 1, 1},
    {"levels/push_1_cycle8156_level1.txt", 6, 2},
    {"levels/push_1_cycle8156_level2.txt", 4, 2},
    {"levels/push_2_cycle9332_level1.txt", 1, 2},
    {"levels/push_2_cycle9332_level2.txt", 6, 5},
    {"levels/push_3_cycle10507_level1.txt", 1, 1},
    {"levels/push_3_cycle10507_level2.txt", 7, 3},
    {"levels/push_4_cycle16032_level1.txt", 1, 1},
    {"levels/push_4_cycle16032_level2.txt", 2, 1},
    {"levels/sync_1_cycle28637_level1.txt", 1, 1},
    {"levels/sync_1_cycle28637_level2.txt", 1, 1},
    {"levels/sync_2_cycle30718_level1.txt", 1, 1},
    {"levels/sync_2_cycle30718_level2.txt", 1, 1},
    {"levels/sync_3_cycle32799_level1.txt", 1, 1},
    {"levels/sync_3_cycle32799_level2.txt", 1, 1},
    {"levels/sync_4_cycle34880_level1.txt", 1, 1},
    {"levels/sync_4_cycle34880_level2.txt", 1, 1},
    {"etasl/sync_window_02_cycle27599_etasl.txt", 6, 1},
    {"etasl/sync_window_03_cycle27600_etasl.txt", 6, 1},
    {"etasl/sync_window_04_cycle27601_etasl.txt", 6, 1},
    {"etasl/sync_window_05_cycle27602_etasl.txt", 6, 1},
    {"etasl/sync_window_06_cycle27603_etasl.txt", 6, 1},
    {"etasl/sync_window_07_cycle27604_etasl.txt", 6, 1},
    {"etasl/sync_window_08_cycle27605_etasl.txt", 6, 1},
    {"etasl/sync_window_09_cycle27606_etasl.txt", 6, 1},
    {"etasl/sync_window_10_cycle27607_etasl.txt", 6, 1},
    {"etasl/sync_window_11_cycle27608_etasl.txt", 6, 1},
    {"etasl/sync_window_12_cycle27609_etasl.txt", 6, 1},
    {"etasl/sync_window_13_cycle27610_etasl.txt", 6, 1},
    {"etasl/sync_window_14_cycle27611_etasl.txt", 6, 1},
    {"etasl/sync_window_15_cycle27612_etasl.txt", 6, 1},
    {"etasl/sync_window_16_cycle27613_etasl.txt", 6, 1},
    {"etasl/sync_window_17_cycle27614_etasl.txt", 6, 1},
    {"etasl/sync_window_18_cycle27615_etasl.txt", 6, 1},
    {"etasl/sync_window_19_cycle27616_etasl.txt", 6, 1},
    {"etasl/sync_window_20_cycle27617_etasl.txt", 6, 1},
};

// The objectives MANIFEST.txt recorded (concerto-qp at the commit that wrote the data).
std::map<std::string, double> manifest_objectives() {
  std::map<std::string, double> objectives;
  std::ifstream in(kData + "/MANIFEST.txt");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string file, cycle, phase, role, n, m, sha, objective;
    if (fields >> file >> cycle >> phase >> role >> n >> m >> sha >> objective && objective != "-")
      objectives[file] = std::stod(objective);
  }
  return objectives;
}

// The file solved just before `file` in the controller's run: a level's previous cycle, or
// the eTaSL window's previous file.
std::string previous_file(const std::string& file) {
  const std::size_t at = file.find("_cycle");
  const std::size_t end = file.find('_', at + 6);
  const long cycle = std::stol(file.substr(at + 6, end - at - 6));
  if (file.rfind("etasl/", 0) == 0) {
    const std::size_t k_at = file.find("window_") + 7;
    const int k = std::stoi(file.substr(k_at, 2));
    const std::string number = std::to_string(k - 1);
    return "etasl/sync_window_" + std::string(number.size() < 2 ? "0" : "") + number + "_cycle" +
           std::to_string(cycle - 1) + "_etasl.txt";
  }
  return file.substr(0, at) + "_prev_cycle" + std::to_string(cycle - 1) + file.substr(end);
}

void read(const std::string& file, Problem& p) {
  std::string error;
  ASSERT_TRUE(read_qp_text(kData + "/" + file, p, error)) << error;
}

TEST(ControlQpFiles, EachSolvesToItsOptimumInThePinnedIterations) {
  const std::map<std::string, double> objectives = manifest_objectives();
  ASSERT_GE(objectives.size(), 100u) << kData << "/MANIFEST.txt";
  auto p = std::make_unique<Problem>();
  auto previous = std::make_unique<Problem>();
  for (const Pinned& pin : kPinned) {
    SCOPED_TRACE(pin.file);
    read(pin.file, *p);
    auto cold = std::make_unique<Solver>();
    ASSERT_EQ(cold->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
    EXPECT_LE(cold->iterations(), pin.cold);
    EXPECT_LE(kkt_residuals(*p, cold->x(), cold->row_multipliers(), cold->bound_multipliers()).worst(), 1e-8);
    const auto recorded = objectives.find(pin.file);
    ASSERT_NE(recorded, objectives.end());
    EXPECT_NEAR(cold->objective(), recorded->second, 1e-9 * std::max(1.0, std::abs(recorded->second)));

    read(previous_file(pin.file), *previous);
    auto warm = std::make_unique<Solver>();
    ASSERT_EQ(warm->solve(*previous, qp::QpSettings{}), qp::QpStatus::kOptimal);
    ASSERT_EQ(warm->solve(*p, qp::QpSettings{}), qp::QpStatus::kOptimal);
    EXPECT_LE(warm->iterations(), pin.warm);
    EXPECT_NEAR(warm->objective(), cold->objective(), 1e-9 * std::max(1.0, std::abs(cold->objective())));
  }
}

}  // namespace
}  // namespace concerto::test
