// Reader and writer of the prioritized-QP text format (bench/data/control_qp/stack/*.txt): a
// HierarchicalProblem of runtime size on the heap, with positioned errors, and its copy into one.
#pragma once

// not RT: reading and writing allocate (matrices, strings, streams); call them at
// configuration time. Only copy_to_problem() is allocation-free.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "concerto/io/qp_file.hpp"
#include "concerto/qp/hierarchical_problem.hpp"

namespace concerto::io {

// The format: numbers separated by any whitespace (the writer puts one row or vector per
// line, the reader does not require it), in this order:
//   n m t                    three integers: n >= 1 variables, m >= 0 hard rows, t >= 1 task rows
//   lb                       n, lower variable bounds (finite or -inf)
//   ub                       n, upper variable bounds (finite or +inf)
//   A                        m x n, row-major: the hard rows (finite)
//   lA                       m, their lower bounds (finite or -inf)
//   uA                       m, their upper bounds (finite or +inf)
//   t task-row lines, each:  level weight lo hi row_id J_i1 ... J_in
//                            level an integer >= 1 (1 the highest priority), weight finite > 0,
//                            lo finite or -inf, hi finite or +inf, lo <= hi (lo == hi an
//                            equality task), row_id an integer 0 .. kHierarchicalRowIdLimit - 1,
//                            J_i finite
//   regularization           finite >= 0, on |x|^2 at the last level
// for the prioritized problem of qp::HierarchicalProblem (qp/hierarchical_problem.hpp):
// level 0 is lb <= x <= ub, lA <= A x <= uA, never violated; level l minimizes
// sum over its rows of weight_i dist(J_i x, [lo_i, hi_i])^2 without changing what the
// levels above achieved; the last level adds regularization |x|^2. The problem as the
// controller builds it, not the levels a solver derives from it (the frozen rows of
// --dump-qp's qp_cycle<N>_level<L>.txt). The levels 1..k need not all hold rows.
// Numbers as in qp_file.hpp (decimal, from_chars syntax, optional '+', `inf`/`-inf` only
// where stated, NaN nowhere); nothing may follow the regularization. The caps of
// qp_file.hpp apply (kQpFileMaxBytes, kQpFileMaxLineBytes), and n (n + m + t) numbers at
// most kQpFileMaxNumbers.

// Task row ids stay below 2^31: the hierarchical solver numbers a level's task rows
// 2^24 + row_id in its 32-bit row identities.
inline constexpr std::int64_t kHierarchicalRowIdLimit = std::int64_t{1} << 31;

// A prioritized QP of one file, sizes at runtime.
struct HierarchicalQpData {
  Eigen::VectorXd lb;                 // n  // not RT
  Eigen::VectorXd ub;                 // n  // not RT
  Eigen::MatrixXd A;                  // m x n, hard rows  // not RT
  Eigen::VectorXd lA;                 // m  // not RT
  Eigen::VectorXd uA;                 // m  // not RT
  Eigen::MatrixXd J;                  // t x n, task rows  // not RT
  Eigen::VectorXd lo;                 // t  // not RT
  Eigen::VectorXd hi;                 // t  // not RT
  Eigen::VectorXd weight;             // t  // not RT
  std::vector<int> level;             // t, 1-based priority of each task row  // not RT
  std::vector<std::uint32_t> row_id;  // t, identity across cycles  // not RT
  double regularization = 0.0;

  [[nodiscard]] int variables() const noexcept { return static_cast<int>(lb.size()); }
  [[nodiscard]] int hard_rows() const noexcept { return static_cast<int>(lA.size()); }
  [[nodiscard]] int task_rows() const noexcept { return static_cast<int>(lo.size()); }
  // Every member has the size n, m and t imply.
  [[nodiscard]] bool consistent() const noexcept {
    const Eigen::Index n = lb.size();
    const Eigen::Index m = lA.size();
    const Eigen::Index t = lo.size();
    const auto st = static_cast<std::size_t>(t);
    return n >= 1 && t >= 1 && ub.size() == n && A.rows() == m && A.cols() == n && uA.size() == m && J.rows() == t &&
           J.cols() == n && hi.size() == t && weight.size() == t && level.size() == st && row_id.size() == st;
  }
};

enum class HierarchicalQpFileStatus : std::uint8_t {
  kOk,
  kFileNotFound,        // no file at the path
  kFileUnreadable,      // not a regular file, or reading it failed
  kFileTooLarge,        // the file or stream holds more than kQpFileMaxBytes
  kLineTooLong,         // a line holds more than kQpFileMaxLineBytes
  kMissingNumber,       // the file ends before the regularization
  kBadNumber,           // a field is not a number (or n, m, t, a level, a row id not an integer)
  kBadSize,             // n < 1, m < 0, t < 1, or n (n + m + t) above kQpFileMaxNumbers
  kNan,                 // a number is NaN
  kNotFinite,           // an infinity where the field must be finite (or infinite the other way)
  kBoundsReversed,      // lb > ub, lA > uA or lo > hi
  kBadLevel,            // a task row's level below 1
  kBadWeight,           // a task row's weight not above 0
  kBadRowId,            // a row id outside 0 .. kHierarchicalRowIdLimit - 1
  kBadRegularization,   // the regularization below 0
  kTrailingGarbage,     // something follows the regularization
};

[[nodiscard]] const char* to_string(HierarchicalQpFileStatus status) noexcept;

// The outcome of reading: on success `data` holds the problem; otherwise `error` reads
// "<source>:<line>:<column>: <reason>" (as QpFileResult). Fields are named with 1-based
// indices: lb(j), ub(j), A(i,j), lA(i), uA(i), and for task row i level(i), weight(i),
// lo(i), hi(i), row_id(i), J(i,j).
struct HierarchicalQpFileResult {
  HierarchicalQpFileStatus status = HierarchicalQpFileStatus::kOk;
  std::optional<HierarchicalQpData> data;  // not RT
  int line = 0;                            // 1-based line of the offending field, 0 for none
  int column = 0;                          // 1-based column of its first character, 0 for none
  std::string error;                       // not RT

  [[nodiscard]] bool ok() const noexcept { return status == HierarchicalQpFileStatus::kOk; }
};

[[nodiscard]] HierarchicalQpFileResult read_hierarchical_qp_file(const std::filesystem::path& path);  // not RT
[[nodiscard]] HierarchicalQpFileResult parse_hierarchical_qp(std::istream& in,                         // not RT
                                                             const std::string& source = "<input>");
[[nodiscard]] HierarchicalQpFileResult parse_hierarchical_qp_text(const std::string& text,  // not RT
                                                                  const std::string& source = "<input>");

// Writes `data` in the format above, every number with 17 significant digits, so reading
// it back gives the same doubles. False when `data` is not consistent() or the stream fails.
[[nodiscard]] bool write_hierarchical_qp(std::ostream& out, const HierarchicalQpData& data);  // not RT
[[nodiscard]] std::string format_hierarchical_qp(const HierarchicalQpData& data);  // not RT; empty when not consistent()

// The data of `problem` (its hard rows' H and f are not part of it: the objective comes
// from the task rows). not RT.
template <int kMaxVariables, int kMaxHardRows, int kMaxTaskRows>
[[nodiscard]] HierarchicalQpData to_hierarchical_qp_data(
    const qp::HierarchicalProblem<kMaxVariables, kMaxHardRows, kMaxTaskRows>& problem) {
  HierarchicalQpData d;
  const int t = problem.task_rows();
  d.lb = problem.hard.lb;
  d.ub = problem.hard.ub;
  d.A = problem.hard.A;
  d.lA = problem.hard.lA;
  d.uA = problem.hard.uA;
  d.J = problem.J;
  d.lo = problem.lo;
  d.hi = problem.hi;
  d.weight = problem.weight;
  d.level.assign(problem.level.begin(), problem.level.begin() + t);
  d.row_id.assign(problem.row_id.begin(), problem.row_id.begin() + t);
  d.regularization = problem.regularization;
  return d;
}

// Copies `data` into `problem`. False, and `problem` unspecified, when `data` is not
// consistent() or exceeds the capacity. No allocation: usable once the data is read.
template <int kMaxVariables, int kMaxHardRows, int kMaxTaskRows>
[[nodiscard]] bool copy_to_problem(const HierarchicalQpData& data,
                                   qp::HierarchicalProblem<kMaxVariables, kMaxHardRows, kMaxTaskRows>& problem) noexcept {
  if (!data.consistent() || !problem.resize(data.variables(), data.hard_rows(), data.task_rows())) return false;
  problem.hard.lb = data.lb;
  problem.hard.ub = data.ub;
  problem.hard.A = data.A;
  problem.hard.lA = data.lA;
  problem.hard.uA = data.uA;
  problem.J = data.J;
  problem.lo = data.lo;
  problem.hi = data.hi;
  problem.weight = data.weight;
  for (int i = 0; i < data.task_rows(); ++i) {
    problem.level[static_cast<std::size_t>(i)] = data.level[static_cast<std::size_t>(i)];
    problem.row_id[static_cast<std::size_t>(i)] = data.row_id[static_cast<std::size_t>(i)];
  }
  problem.regularization = data.regularization;
  return true;
}

}  // namespace concerto::io
