// Reader and writer of the dense QP text format (refdata/qp/*.txt, bench/*.txt): a QP of
// runtime size on the heap, with line- and column-numbered errors, and its copy into a QpProblem.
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

#include "concerto/qp/qp_problem.hpp"

namespace concerto::io {

// The format: numbers separated by any whitespace (the files put one matrix row per line,
// the reader does not require it), in this order:
//   n m                       two integers, n >= 1 variables, m >= 0 general rows
//   P                         n x n, row-major, symmetric (the whole matrix, not a triangle)
//   q                         n
//   A                         m x n, row-major
//   l  u                      m each
//   lb ub                     n each
// for  minimize 0.5 x'Px + q'x  subject to  l <= A x <= u,  lb <= x <= ub  (l == u: an
// equality row). Numbers are decimal (from_chars syntax, an optional leading '+'), `inf`
// and `-inf` allowed only where a bound may be infinite: l and lb may be -inf, u and ub
// +inf; P, q and A must be finite; NaN nowhere. Nothing may follow ub, not even comments.
// P may be only positive semidefinite (the reader does not check definiteness).

// A QP of at most kQpFileMaxNumbers matrix entries, n (n + m): dense P and A are held in full,
// so a larger size is a corrupt header rather than a problem worth 128 MiB of doubles.
inline constexpr std::int64_t kQpFileMaxNumbers = std::int64_t{1} << 24;

// What the reader takes in is capped, so that no file or stream can make it read without
// end or hold memory out of proportion to a QP (issue 15: /dev/zero read until memory ran
// out, a FIFO blocked it, a 50 MB field was echoed whole into the error):
//   - read_qp_file opens regular files only: a directory, FIFO, socket or device is refused
//     (kFileUnreadable) without blocking and without reading a byte;
//   - at most kQpFileMaxBytes in all (a file above it is refused before reading, a stream
//     stops there: kFileTooLarge) and kQpFileMaxLineBytes a line, not counting its '\n'
//     (kLineTooLong, at the column just past the cap);
//   - beyond the matrices (bounded by kQpFileMaxNumbers) the reader holds one line (and,
//     reading a file, a 16 KiB read buffer), whatever the input;
//   - an error quotes at most 32 bytes of a field (then "..." and the field's length),
//     bytes outside printable ASCII written as \xNN.
// The largest QP a solver in this tree holds (concerto-qp: 128 variables, 512 rows) is
// about 83,000 numbers, 2 MB at 25 bytes a number, its longest line (a row of l or u)
// 13 KB: the caps leave a factor of 30 and 80 while keeping the worst case at a line
// buffer of 1 MiB and a read of 64 MiB. write_qp puts a vector on one line, so a problem
// with more than about 40,000 rows (or variables) at 17 digits writes lines this reader
// refuses. The caps apply to parse_qp and parse_qp_text as well.
inline constexpr std::int64_t kQpFileMaxBytes = std::int64_t{64} << 20;     // 64 MiB
inline constexpr std::int64_t kQpFileMaxLineBytes = std::int64_t{1} << 20;  // 1 MiB

// |P(i,j) - P(j,i)| may be at most this times max(1, |P(i,j)|, |P(j,i)|): converters write
// the two halves of a symmetric matrix with rounding differences of a few units in the
// last place (bench/a_task16.txt does), while a real asymmetry is far larger.
inline constexpr double kQpFileSymmetryTolerance = 1e-10;

// The QP of one file, sizes at runtime. P is kept as written (not symmetrized), so a write
// and a read give back the same numbers; the solver uses its symmetric part.
struct QpData {
  Eigen::MatrixXd P;   // n x n  // not RT
  Eigen::VectorXd q;   // n  // not RT
  Eigen::MatrixXd A;   // m x n  // not RT
  Eigen::VectorXd l;   // m, lower row bounds (may be -inf)  // not RT
  Eigen::VectorXd u;   // m, upper row bounds (may be +inf)  // not RT
  Eigen::VectorXd lb;  // n, lower variable bounds (may be -inf)  // not RT
  Eigen::VectorXd ub;  // n, upper variable bounds (may be +inf)  // not RT

  [[nodiscard]] int variables() const noexcept { return static_cast<int>(q.size()); }
  [[nodiscard]] int rows() const noexcept { return static_cast<int>(l.size()); }
  // Every member has the size n and m imply.
  [[nodiscard]] bool consistent() const noexcept {
    const Eigen::Index n = q.size();
    const Eigen::Index m = l.size();
    return n >= 1 && P.rows() == n && P.cols() == n && A.rows() == m && A.cols() == n && u.size() == m &&
           lb.size() == n && ub.size() == n;
  }
};

enum class QpFileStatus : std::uint8_t {
  kOk,
  kFileNotFound,     // no file at the path
  kFileUnreadable,   // not a regular file (a directory, FIFO, socket, device) or reading it failed
  kFileTooLarge,     // the file or stream holds more than kQpFileMaxBytes
  kLineTooLong,      // a line holds more than kQpFileMaxLineBytes
  kMissingNumber,    // the file ends before the last number of ub
  kBadNumber,        // a field is not a number (or n, m not an integer)
  kBadSize,          // n < 1, m < 0, or n (n + m) above kQpFileMaxNumbers
  kNan,              // a number is NaN
  kNotFinite,        // an infinity in P, q or A, +inf in l or lb, -inf in u or ub
  kBoundsReversed,   // l > u or lb > ub
  kNotSymmetric,     // P differs from P' beyond kQpFileSymmetryTolerance
  kTrailingGarbage,  // something follows the last number of ub
};

[[nodiscard]] const char* to_string(QpFileStatus status) noexcept;

// The outcome of reading a QP: on success `data` holds it; otherwise `data` is empty and
// `error` reads "<source>:<line>:<column>: <reason>", "<source>:<line>: <reason>" at the
// end of the file, or "<source>: <reason>" when the error belongs to no place. Fields are
// named in the reason with 1-based indices: P(i,j), q(j), A(i,j), l(i), u(i), lb(j), ub(j).
struct QpFileResult {
  QpFileStatus status = QpFileStatus::kOk;
  std::optional<QpData> data;  // not RT
  int line = 0;                // 1-based line of the offending field (the last line at the end of the file), 0 for none
  int column = 0;              // 1-based column of the offending field's first character, 0 for none
  std::string error;           // not RT

  [[nodiscard]] bool ok() const noexcept { return status == QpFileStatus::kOk; }
};

// Reads the file at `path`; `source` in messages is the path as given.
[[nodiscard]] QpFileResult read_qp_file(const std::filesystem::path& path);  // not RT
// Parses QP text from a stream or a string; `source` names it in error messages.
[[nodiscard]] QpFileResult parse_qp(std::istream& in, const std::string& source = "<input>");              // not RT
[[nodiscard]] QpFileResult parse_qp_text(const std::string& text, const std::string& source = "<input>");  // not RT

// Writes `data` in the format above, one matrix row per line, every number with 17
// significant digits (`inf`, `-inf` for infinities), so reading it back gives the same
// doubles. The numbers are written as they are (a NaN is written and will not read back).
// False when `data` is not consistent() or the stream fails.
[[nodiscard]] bool write_qp(std::ostream& out, const QpData& data);  // not RT
[[nodiscard]] std::string format_qp(const QpData& data);             // not RT; empty when not consistent()
// False, with the reason in `error` when given, when the file cannot be written.
[[nodiscard]] bool write_qp_file(const std::filesystem::path& path, const QpData& data,  // not RT
                                 std::string* error = nullptr);                           // not RT

// Copies `data` into `problem` (H = P, f = q, lA = l, uA = u; row ids 0..m-1). False, and
// `problem` unspecified, when `data` is not consistent() or exceeds the capacity. No
// allocation: usable once the data is read.
template <int kMaxVariables, int kMaxRows>
[[nodiscard]] bool copy_to_problem(const QpData& data, qp::QpProblem<kMaxVariables, kMaxRows>& problem) noexcept {
  if (!data.consistent() || !problem.resize(data.variables(), data.rows())) return false;
  problem.H = data.P;
  problem.f = data.q;
  problem.lb = data.lb;
  problem.ub = data.ub;
  problem.A = data.A;
  problem.lA = data.l;
  problem.uA = data.u;
  return true;
}

}  // namespace concerto::io
