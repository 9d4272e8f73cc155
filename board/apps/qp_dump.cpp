// Capturing the levels of one cycle's QP, and writing them (not RT).
#include "apps/qp_dump.hpp"

#include <algorithm>
#include <cstdio>

#include "apps/output_folder.hpp"

namespace concerto::board {

CycleQpDump::CycleQpDump(std::uint64_t cycle) : cycle_(cycle), storage_(std::make_unique<std::array<LevelQp, kMaxLevels>>()) {}

void CycleQpDump::after_cycle(const cell::Controller& controller, std::uint64_t cycle) noexcept {
  if (cycle != cycle_ || outcome_ != Outcome::kPending) return;
  cycle_status_ = controller.report().status;
  const auto& problem = controller.problem();
  // A QP exists for the cycle when it solved one (optimal, or failed into the fallback).
  const bool solved = cycle_status_ == control::CycleStatus::kOk || cycle_status_ == control::CycleStatus::kFallback;
  if (!solved || problem.level_count() < 1 || problem.level_count() > kMaxLevels) {
    outcome_ = Outcome::kNoQp;
    return;
  }
  // A failed solve built the levels up to the one that failed (level_problem's validity).
  levels_ = std::min(problem.level_count(), controller.solver().levels_solved() + 1);
  for (int l = 1; l <= levels_; ++l) controller.solver().level_problem(problem, l, (*storage_)[static_cast<std::size_t>(l - 1)]);
  outcome_ = Outcome::kCaptured;
}

std::vector<std::string> CycleQpDump::write(const std::filesystem::path& dir) const {
  std::vector<std::string> losses;
  for (int l = 1; l <= levels_; ++l) {
    const std::string name = "qp_cycle" + std::to_string(cycle_) + "_level" + std::to_string(l) + ".txt";
    const io::QpData data = to_plain_qp(level(l));
    const std::string text = io::format_qp(data);
    if (text.empty()) {  // sizes that do not match: never written as a QP file
      losses.push_back(name + " not written: the level's matrices and vectors do not have matching sizes");
      continue;
    }
    StagedFile file(dir / name);
    if (file.open() == OutputStatus::kOk) (void)file.write(text);
    if (file.commit() != OutputStatus::kOk) {
      losses.push_back(name + " not written: " + file.describe());
      continue;
    }
    std::printf("  QP of cycle %llu, level %d (%d variables with the soft rows' slacks, %d rows): %s\n",
                static_cast<unsigned long long>(cycle_), l, data.variables(), data.rows(), file.final_path().string().c_str());
  }
  return losses;
}

}  // namespace concerto::board
