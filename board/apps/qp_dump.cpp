// Capturing the levels and the problem of chosen cycles' QPs, and writing them (not RT).
#include "apps/qp_dump.hpp"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <system_error>

#include "apps/output_folder.hpp"

namespace concerto::board {

namespace {

bool parse_cycle(std::string_view text, std::uint64_t& value) {
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return !text.empty() && ec == std::errc{} && ptr == text.data() + text.size();
}

// Writes `text` as dir/name (beside it, renamed once whole): a loss message, or empty.
std::string write_file(const std::filesystem::path& dir, const std::string& name, const std::string& text,
                       const char* what, std::string& written) {
  if (text.empty()) return name + " not written: " + what + "'s matrices and vectors do not have matching sizes";
  StagedFile file(dir / name);
  if (file.open() == OutputStatus::kOk) (void)file.write(text);
  if (file.commit() != OutputStatus::kOk) return name + " not written: " + file.describe();
  written = file.final_path().string();
  return {};
}

}  // namespace

const char* to_string(CycleListStatus status) noexcept {
  switch (status) {
    case CycleListStatus::kOk: return "ok";
    case CycleListStatus::kEmpty: return "an empty item: the list is cycles and ranges A-B separated by single commas";
    case CycleListStatus::kBadNumber: return "an item is not a cycle number >= 0 or a range A-B";
    case CycleListStatus::kReversedRange: return "a range A-B has A above B";
    case CycleListStatus::kTooMany: return "more than 128 distinct cycles";
  }
  return "unknown";
}

CycleListStatus parse_cycle_list(std::string_view text, std::vector<std::uint64_t>& cycles) {
  cycles.clear();
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view item = text.substr(start, comma == std::string_view::npos ? text.size() - start : comma - start);
    if (item.empty()) return CycleListStatus::kEmpty;
    const std::size_t dash = item.find('-');
    std::uint64_t first = 0;
    std::uint64_t last = 0;
    if (dash == std::string_view::npos) {
      if (!parse_cycle(item, first)) return CycleListStatus::kBadNumber;
      last = first;
    } else if (!parse_cycle(item.substr(0, dash), first) || !parse_cycle(item.substr(dash + 1), last)) {
      return CycleListStatus::kBadNumber;
    }
    if (first > last) return CycleListStatus::kReversedRange;
    // A range wider than the cap is refused before it is spelled out.
    if (last - first >= kMaxDumpCycles) return CycleListStatus::kTooMany;
    for (std::uint64_t c = first; c <= last; ++c) cycles.push_back(c);
    std::sort(cycles.begin(), cycles.end());
    cycles.erase(std::unique(cycles.begin(), cycles.end()), cycles.end());
    if (cycles.size() > kMaxDumpCycles) return CycleListStatus::kTooMany;
    if (comma == std::string_view::npos) return CycleListStatus::kOk;
    start = comma + 1;
  }
}

CycleQpDump::CycleQpDump(const std::vector<std::uint64_t>& cycles) {
  const std::size_t count = std::min(cycles.size(), kMaxDumpCycles);
  captures_.resize(count);
  slots_.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    captures_[k].cycle = cycles[k];
    slots_.push_back(std::make_unique<Slot>());
  }
}

void CycleQpDump::after_cycle(const cell::Controller& controller, std::uint64_t cycle) noexcept {
  const auto found = std::lower_bound(captures_.begin(), captures_.end(), cycle,
                                      [](const Capture& c, std::uint64_t n) { return c.cycle < n; });
  if (found == captures_.end() || found->cycle != cycle || found->outcome != Outcome::kPending) return;
  Capture& capture = *found;
  Slot& slot = *slots_[static_cast<std::size_t>(found - captures_.begin())];
  capture.cycle_status = controller.report().status;
  const auto& problem = controller.problem();
  // A QP exists for the cycle when it solved one (optimal, or failed into the fallback).
  const bool solved = capture.cycle_status == control::CycleStatus::kOk ||
                      capture.cycle_status == control::CycleStatus::kFallback;
  if (!solved || problem.level_count() < 1 || problem.level_count() > kMaxLevels) {
    capture.outcome = Outcome::kNoQp;
    return;
  }
  // A failed solve built the levels up to the one that failed (level_problem's validity).
  capture.levels = std::min(problem.level_count(), controller.solver().levels_solved() + 1);
  for (int l = 1; l <= capture.levels; ++l)
    controller.solver().level_problem(problem, l, slot.levels[static_cast<std::size_t>(l - 1)]);
  slot.problem = problem;  // fixed capacity: a copy, no allocation
  capture.outcome = Outcome::kCaptured;
}

std::vector<std::string> CycleQpDump::write(std::size_t k, const std::filesystem::path& dir) const {
  std::vector<std::string> losses;
  const Capture& capture = captures_[k];
  if (capture.outcome != Outcome::kCaptured) return losses;
  const auto cycle = static_cast<unsigned long long>(capture.cycle);
  const std::string stem = "qp_cycle" + std::to_string(capture.cycle);
  std::string written;
  for (int l = 1; l <= capture.levels; ++l) {
    const io::QpData data = to_plain_qp(level(k, l));
    const std::string name = stem + "_level" + std::to_string(l) + ".txt";
    std::string loss = write_file(dir, name, io::format_qp(data), "the level", written);
    if (!loss.empty()) {
      losses.push_back(std::move(loss));
      continue;
    }
    std::printf("  QP of cycle %llu, level %d (%d variables with the soft rows' slacks, %d rows): %s\n", cycle, l,
                data.variables(), data.rows(), written.c_str());
  }
  const io::HierarchicalQpData stack = io::to_hierarchical_qp_data(problem(k));
  std::string loss = write_file(dir, stem + "_stack.txt", io::format_hierarchical_qp(stack), "the problem", written);
  if (loss.empty()) {
    std::printf("  stack of cycle %llu (%d variables, %d hard rows, %d task rows on %d levels): %s\n", cycle,
                stack.variables(), stack.hard_rows(), stack.task_rows(), problem(k).level_count(), written.c_str());
  } else {
    losses.push_back(std::move(loss));
  }
  const io::QpData etasl = to_etasl_qp(problem(k));
  loss = write_file(dir, stem + "_etasl.txt", io::format_qp(etasl), "the eTaSL QP", written);
  if (loss.empty()) {
    std::printf("  eTaSL QP of cycle %llu (%d variables with the task rows' slacks, %d rows): %s\n", cycle,
                etasl.variables(), etasl.rows(), written.c_str());
  } else {
    losses.push_back(std::move(loss));
  }
  return losses;
}

}  // namespace concerto::board
