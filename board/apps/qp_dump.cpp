// Writing the levels of one cycle's QP (not RT).
#include "apps/qp_dump.hpp"

#include <cstdio>
#include <memory>
#include <string>

namespace concerto::board {

bool dump_cycle_qp(const cell::Controller& controller, const std::filesystem::path& dir, long cycle) {
  const auto& problem = controller.problem();
  auto level = std::make_unique<cell::Controller::Solver::LevelQp>();
  bool ok = true;
  for (int l = 1; l <= problem.level_count(); ++l) {
    controller.solver().level_problem(problem, l, *level);
    const std::filesystem::path path = dir / ("qp_cycle" + std::to_string(cycle) + "_level" + std::to_string(l) + ".txt");
    const io::QpData data = to_plain_qp(*level);
    const bool written = io::write_qp_file(path, data);
    ok = ok && written;
    std::printf("  QP of cycle %ld, level %d (%d variables with the soft rows' slacks, %d rows): %s%s\n", cycle, l,
                data.variables(), data.rows(), path.string().c_str(), written ? "" : " (could not write)");
  }
  return ok;
}

}  // namespace concerto::board
