// Reader and writer of the dense QP text format: the field-by-field tokenizer, number checks
// and positioned error messages of include/concerto/io/qp_file.hpp. Not RT.
#include "concerto/io/qp_file.hpp"

#include "error_text.hpp"
#include "number_fields.hpp"
#include "text_file.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <system_error>

namespace concerto::io {

namespace {

using fields::Allowed;
using fields::Field;
using fields::index_name;
using fields::number_text;
using fields::write_row;

constexpr TextCaps kCaps{kQpFileMaxBytes, kQpFileMaxLineBytes};

QpFileResult failure(QpFileStatus status, const std::string& source, int line, int column, const std::string& reason) {
  return fields::failure<QpFileResult>(status, source, line, column, reason);
}

// Reads the numbers of one QP; the first failure ends it.
class QpParser : fields::NumberFields<QpFileResult> {
 public:
  QpParser(std::istream& in, const std::string& source) : NumberFields(in, kCaps, source) {}

  QpFileResult parse() {
    std::int64_t n = 0;
    std::int64_t m = 0;
    if (!read_integer("n", n)) return std::move(error_);
    size_field_[0] = last_;
    if (!read_integer("m", m)) return std::move(error_);
    size_field_[1] = last_;
    if (n < 1) {
      return fields::failure_at<QpFileResult>(QpFileStatus::kBadSize, source_, size_field_[0],
                        concat("n must be at least 1, found ", std::to_string(n)));
    }
    if (m < 0) {
      return fields::failure_at<QpFileResult>(QpFileStatus::kBadSize, source_, size_field_[1],
                        concat("m must not be negative, found ", std::to_string(m)));
    }
    if (n > kQpFileMaxNumbers || m > kQpFileMaxNumbers || n * (n + m) > kQpFileMaxNumbers) {
      return fields::failure_at<QpFileResult>(
          QpFileStatus::kBadSize, source_, size_field_[0],
          concat("n = ", std::to_string(n), ", m = ", std::to_string(m), ": P and A would hold more than ",
                 std::to_string(kQpFileMaxNumbers), " numbers (the reader's limit)"));
    }
    QpData d;
    d.P.resize(n, n);
    d.q.resize(n);
    d.A.resize(m, n);
    d.l.resize(m);
    d.u.resize(m);
    d.lb.resize(n);
    d.ub.resize(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!read_value("P", i, j, Allowed::kFinite, d.P(i, j))) return std::move(error_);
        if (i > j && !symmetric(d.P(i, j), d.P(j, i))) {
          return fields::failure_at<QpFileResult>(
              QpFileStatus::kNotSymmetric, source_, last_,
              concat(index_name("P", i, j), " = ", number_text(d.P(i, j)), " differs from ", index_name("P", j, i),
                     " = ", number_text(d.P(j, i)), ": P must be symmetric (relative tolerance ",
                     number_text(kQpFileSymmetryTolerance), ")"));
        }
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (!read_value("q", j, Allowed::kFinite, d.q[j])) return std::move(error_);
    }
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!read_value("A", i, j, Allowed::kFinite, d.A(i, j))) return std::move(error_);
      }
    }
    if (!read_bounds("l", "u", d.l, d.u) || !read_bounds("lb", "ub", d.lb, d.ub)) return std::move(error_);
    if (!read_end(QpFileStatus::kTrailingGarbage, index_name("ub", n - 1))) return std::move(error_);
    QpFileResult r;
    r.data = std::move(d);
    return r;
  }

 private:
  static bool symmetric(double a, double b) {
    return std::abs(a - b) <= kQpFileSymmetryTolerance * std::max({1.0, std::abs(a), std::abs(b)});
  }

  Field size_field_[2];  // where n and m were read
};

}  // namespace

const char* to_string(QpFileStatus status) noexcept {
  switch (status) {
    case QpFileStatus::kOk: return "ok";
    case QpFileStatus::kFileNotFound: return "no such file";
    case QpFileStatus::kFileUnreadable: return "the file cannot be read";
    case QpFileStatus::kFileTooLarge: return "the file is larger than the reader's cap";
    case QpFileStatus::kLineTooLong: return "a line is longer than the reader's cap";
    case QpFileStatus::kMissingNumber: return "the file ends before the last number";
    case QpFileStatus::kBadNumber: return "a field is not a number";
    case QpFileStatus::kBadSize: return "bad problem size";
    case QpFileStatus::kNan: return "a number is NaN";
    case QpFileStatus::kNotFinite: return "an infinity where the field must be finite or infinite the other way";
    case QpFileStatus::kBoundsReversed: return "lower bound above upper bound";
    case QpFileStatus::kNotSymmetric: return "P is not symmetric";
    case QpFileStatus::kTrailingGarbage: return "text after the last number";
  }
  return "unknown";
}

QpFileResult parse_qp(std::istream& in, const std::string& source) { return QpParser(in, source).parse(); }

QpFileResult parse_qp_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parse_qp(in, source);
}

QpFileResult read_qp_file(const std::filesystem::path& path) {
  TextFile file(path, kCaps);
  switch (file.failure()) {
    case OpenFailure::kNone: return parse_qp(file.stream(), path.string());
    case OpenFailure::kNotFound: return failure(QpFileStatus::kFileNotFound, path.string(), 0, 0, file.reason());
    case OpenFailure::kTooLarge: return failure(QpFileStatus::kFileTooLarge, path.string(), 0, 0, file.reason());
    case OpenFailure::kDirectory:
    case OpenFailure::kNotRegular:
    case OpenFailure::kUnreadable: break;
  }
  return failure(QpFileStatus::kFileUnreadable, path.string(), 0, 0, file.reason());
}

bool write_qp(std::ostream& out, const QpData& data) {
  if (!data.consistent()) return false;
  out << data.variables() << ' ' << data.rows() << '\n';
  for (Eigen::Index i = 0; i < data.P.rows(); ++i) write_row(out, data.P.row(i));
  write_row(out, data.q);
  for (Eigen::Index i = 0; i < data.A.rows(); ++i) write_row(out, data.A.row(i));
  write_row(out, data.l);
  write_row(out, data.u);
  write_row(out, data.lb);
  write_row(out, data.ub);
  return static_cast<bool>(out);
}

std::string format_qp(const QpData& data) {
  std::ostringstream out;
  return write_qp(out, data) ? out.str() : std::string();
}

bool write_qp_file(const std::filesystem::path& path, const QpData& data, std::string* error) {
  const auto fail = [&](const char* reason) {
    if (error != nullptr) *error = concat(path.string(), ": ", reason);
    return false;
  };
  if (!data.consistent()) return fail("the QP's matrices and vectors do not have matching sizes");
  std::ofstream out(path);
  if (!out) return fail("cannot open the file for writing");
  if (!write_qp(out, data)) return fail("write error");
  out.close();
  if (!out) return fail("write error");
  return true;
}

}  // namespace concerto::io
