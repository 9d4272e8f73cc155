// Reader and writer of the dense QP text format: the field-by-field tokenizer, number checks
// and positioned error messages of include/concerto/io/qp_file.hpp. Not RT.
#include "concerto/io/qp_file.hpp"

#include "error_text.hpp"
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

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr TextCaps kCaps{kQpFileMaxBytes, kQpFileMaxLineBytes};

// A whitespace-separated field and where it starts (1-based line and column).
struct Field {
  std::string_view text;
  int line = 0;
  int column = 0;
};

// The fields of a stream in order, read line by line under kCaps; a field's text lives
// until the next call. After the last field, stop() says why: kEnd, or a cap or read error.
class FieldReader {
 public:
  explicit FieldReader(std::istream& in) : lines_(in, kCaps) {}

  std::optional<Field> next() {
    for (;;) {
      const std::string_view text = lines_.line();
      while (position_ < text.size() && blank(text[position_])) ++position_;
      if (position_ < text.size()) {
        const std::size_t start = position_;
        while (position_ < text.size() && !blank(text[position_])) ++position_;
        return Field{text.substr(start, position_ - start), lines_.line_number(), static_cast<int>(start) + 1};
      }
      stop_ = lines_.next();
      if (stop_ != LineStatus::kLine) return std::nullopt;
      position_ = 0;
    }
  }
  [[nodiscard]] int line() const noexcept { return lines_.line_number(); }
  [[nodiscard]] LineStatus stop() const noexcept { return stop_; }
  [[nodiscard]] const LineReader& lines() const noexcept { return lines_; }

 private:
  // '\r' included: files written on Windows.
  static bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

  LineReader lines_;
  std::size_t position_ = 0;
  LineStatus stop_ = LineStatus::kLine;
};

QpFileResult failure(QpFileStatus status, const std::string& source, int line, int column, const std::string& reason) {
  QpFileResult r;
  r.status = status;
  r.line = line;
  r.column = column;
  if (line > 0 && column > 0) {
    r.error = concat(source, ":", std::to_string(line), ":", std::to_string(column), ": ", reason);
  } else if (line > 0) {
    r.error = concat(source, ":", std::to_string(line), ": ", reason);
  } else {
    r.error = concat(source, ": ", reason);
  }
  return r;
}

QpFileResult failure_at(QpFileStatus status, const std::string& source, const Field& f, const std::string& reason) {
  return failure(status, source, f.line, f.column, reason);
}

// The whole field must be a number; from_chars takes no '+', so one is skipped here.
std::optional<double> parse_number(std::string_view field) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '-') field.remove_prefix(1);
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc{} || ptr != end) return std::nullopt;
  return value;
}

// What a field may hold beyond a finite number.
enum class Allowed : std::uint8_t { kFinite, kMinusInfinity, kPlusInfinity };

std::string index_name(const char* matrix, Eigen::Index i) { return concat(matrix, "(", std::to_string(i + 1), ")"); }
std::string index_name(const char* matrix, Eigen::Index i, Eigen::Index j) {
  return concat(matrix, "(", std::to_string(i + 1), ",", std::to_string(j + 1), ")");
}

std::string number_text(double v) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17);
  return ec == std::errc{} ? std::string(buffer, ptr) : std::string("?");
}

// Reads the numbers of one QP; the first failure ends it.
class QpParser {
 public:
  QpParser(std::istream& in, const std::string& source) : fields_(in), source_(source) {}

  QpFileResult parse() {
    std::int64_t n = 0;
    std::int64_t m = 0;
    if (!read_size("n", n) || !read_size("m", m)) return std::move(error_);
    if (n < 1) {
      return failure_at(QpFileStatus::kBadSize, source_, size_field_[0],
                        concat("n must be at least 1, found ", std::to_string(n)));
    }
    if (m < 0) {
      return failure_at(QpFileStatus::kBadSize, source_, size_field_[1],
                        concat("m must not be negative, found ", std::to_string(m)));
    }
    if (n > kQpFileMaxNumbers || m > kQpFileMaxNumbers || n * (n + m) > kQpFileMaxNumbers) {
      return failure_at(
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
          return failure_at(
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
    if (const std::optional<Field> extra = fields_.next()) {
      return failure_at(QpFileStatus::kTrailingGarbage, source_, *extra,
                        concat("unexpected ", quoted_excerpt(extra->text), " after the last number (",
                               index_name("ub", n - 1), ")"));
    }
    if (fields_.stop() != LineStatus::kEnd) return reading_failure();
    QpFileResult r;
    r.data = std::move(d);
    return r;
  }

 private:
  static bool symmetric(double a, double b) {
    return std::abs(a - b) <= kQpFileSymmetryTolerance * std::max({1.0, std::abs(a), std::abs(b)});
  }

  // The reading stopped before the end: a line or the text above its cap (the line too
  // long at the column just past the cap), or a read error (which belongs to no place).
  [[nodiscard]] QpFileResult reading_failure() const {
    const LineReader& lines = fields_.lines();
    switch (fields_.stop()) {
      case LineStatus::kLineTooLong:
        return failure(QpFileStatus::kLineTooLong, source_, lines.line_number(),
                       static_cast<int>(lines.caps().max_line_bytes) + 1, lines.stop_reason());
      case LineStatus::kTooLarge:
        return failure(QpFileStatus::kFileTooLarge, source_, lines.line_number(), 0, lines.stop_reason());
      case LineStatus::kLine:
      case LineStatus::kEnd:
      case LineStatus::kReadError: break;
    }
    return failure(QpFileStatus::kFileUnreadable, source_, 0, 0, lines.stop_reason());
  }

  // The next field, or false with a missing-number error naming `name`.
  bool next_field(const std::string& name) {
    const std::optional<Field> f = fields_.next();
    if (!f) {
      error_ = fields_.stop() != LineStatus::kEnd ? reading_failure()
                                                  : failure(QpFileStatus::kMissingNumber, source_, fields_.line(), 0,
                                                            concat("the file ends where ", name, " should be"));
      return false;
    }
    last_ = *f;
    return true;
  }

  bool read_size(const char* name, std::int64_t& value) {
    if (!next_field(name)) return false;
    size_field_[name[0] == 'n' ? 0 : 1] = last_;
    std::string_view text = last_.text;
    if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc::result_out_of_range && ptr == end) {
      error_ = failure_at(QpFileStatus::kBadSize, source_, last_,
                          concat(name, " is out of range: ", quoted_excerpt(last_.text)));
      return false;
    }
    if (ec != std::errc{} || ptr != end) {
      error_ = failure_at(QpFileStatus::kBadNumber, source_, last_,
                          concat(name, " is not an integer: ", quoted_excerpt(last_.text)));
      return false;
    }
    return true;
  }

  bool read_value(const char* matrix, Eigen::Index i, Allowed allowed, double& value) {
    return read_named(index_name(matrix, i), allowed, value);
  }
  bool read_value(const char* matrix, Eigen::Index i, Eigen::Index j, Allowed allowed, double& value) {
    return read_named(index_name(matrix, i, j), allowed, value);
  }

  bool read_named(const std::string& name, Allowed allowed, double& value) {
    if (!next_field(name)) return false;
    const std::optional<double> v = parse_number(last_.text);
    if (!v) {
      error_ = failure_at(QpFileStatus::kBadNumber, source_, last_,
                          concat(name, " is not a number: ", quoted_excerpt(last_.text)));
      return false;
    }
    if (std::isnan(*v)) {
      error_ =
          failure_at(QpFileStatus::kNan, source_, last_, concat(name, " is NaN: ", quoted_excerpt(last_.text)));
      return false;
    }
    const bool infinite_ok =
        (allowed == Allowed::kMinusInfinity && *v == -kInf) || (allowed == Allowed::kPlusInfinity && *v == kInf);
    if (std::isinf(*v) && !infinite_ok) {
      const char* rule = allowed == Allowed::kFinite          ? " must be finite, found "
                         : allowed == Allowed::kMinusInfinity ? " is a lower bound: finite or -inf, found "
                                                              : " is an upper bound: finite or +inf, found ";
      error_ =
          failure_at(QpFileStatus::kNotFinite, source_, last_, concat(name, rule, quoted_excerpt(last_.text)));
      return false;
    }
    value = *v;
    return true;
  }

  // A line of lower bounds, then a line of upper bounds, each upper checked against its lower.
  bool read_bounds(const char* lower_name, const char* upper_name, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (!read_value(lower_name, i, Allowed::kMinusInfinity, lower[i])) return false;
    }
    for (Eigen::Index i = 0; i < upper.size(); ++i) {
      if (!read_value(upper_name, i, Allowed::kPlusInfinity, upper[i])) return false;
      if (lower[i] > upper[i]) {
        error_ = failure_at(QpFileStatus::kBoundsReversed, source_, last_,
                            concat(index_name(lower_name, i), " = ", number_text(lower[i]), " is above ",
                                   index_name(upper_name, i), " = ", number_text(upper[i])));
        return false;
      }
    }
    return true;
  }

  FieldReader fields_;
  const std::string& source_;
  Field last_;           // the field read last
  Field size_field_[2];  // where n and m were read
  QpFileResult error_;   // the failure that ended a read_* call returning false
};

// One row of numbers separated by single spaces.
template <class Row>
void write_row(std::ostream& out, const Row& row) {
  for (Eigen::Index j = 0; j < row.size(); ++j) {
    if (j > 0) out << ' ';
    out << number_text(row(j));
  }
  out << '\n';
}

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
