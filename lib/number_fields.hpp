// The field-by-field reading the dense text formats of lib/ share (qp_file, hierarchical_qp_file):
// whitespace-separated numbers under the text caps, each checked and named in a positioned error.
#pragma once

// Not RT: the readers allocate (strings, matrices); see each format's public header.

#include <Eigen/Core>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <istream>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>

#include "error_text.hpp"
#include "text_file.hpp"

namespace concerto::io::fields {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

// A whitespace-separated field and where it starts (1-based line and column).
struct Field {
  std::string_view text;
  int line = 0;
  int column = 0;
};

// The fields of a stream in order, read line by line under the caps; a field's text lives
// until the next call. After the last field, stop() says why: kEnd, or a cap or read error.
class FieldReader {
 public:
  FieldReader(std::istream& in, const TextCaps& caps) : lines_(in, caps) {}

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

// A failed read: `status`, the position, and "<source>:<line>:<column>: <reason>" (or
// "<source>:<line>: <reason>", "<source>: <reason>" without a column or a line) in `error`.
// Result is the format's result type (QpFileResult, HierarchicalQpFileResult).
template <class Result>
Result failure(decltype(Result::status) status, const std::string& source, int line, int column,
               const std::string& reason) {
  Result r;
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

template <class Result>
Result failure_at(decltype(Result::status) status, const std::string& source, const Field& f,
                  const std::string& reason) {
  return failure<Result>(status, source, f.line, f.column, reason);
}

// The whole field must be a number; from_chars takes no '+', so one is skipped here.
inline std::optional<double> parse_number(std::string_view field) {
  if (field.size() > 1 && field[0] == '+' && field[1] != '-') field.remove_prefix(1);
  double value = 0.0;
  const char* end = field.data() + field.size();
  const auto [ptr, ec] = std::from_chars(field.data(), end, value);
  if (ec != std::errc{} || ptr != end) return std::nullopt;
  return value;
}

// What a field may hold beyond a finite number.
enum class Allowed : std::uint8_t { kFinite, kMinusInfinity, kPlusInfinity };

inline std::string index_name(const char* matrix, Eigen::Index i) {
  return concat(matrix, "(", std::to_string(i + 1), ")");
}
inline std::string index_name(const char* matrix, Eigen::Index i, Eigen::Index j) {
  return concat(matrix, "(", std::to_string(i + 1), ",", std::to_string(j + 1), ")");
}

// 17 significant digits: reads back as the same double.
inline std::string number_text(double v) {
  char buffer[32];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, v, std::chars_format::general, 17);
  return ec == std::errc{} ? std::string(buffer, ptr) : std::string("?");
}

// One row of numbers separated by single spaces.
template <class Row>
void write_row(std::ostream& out, const Row& row) {
  for (Eigen::Index j = 0; j < row.size(); ++j) {
    if (j > 0) out << ' ';
    out << number_text(row(j));
  }
  out << '\n';
}

// The reading of named numbers of one file, the first failure kept in error_ (each read_*
// returns false once it failed). Result's status enum names at least kLineTooLong,
// kFileTooLarge, kFileUnreadable, kMissingNumber, kBadSize, kBadNumber, kNan, kNotFinite and
// kBoundsReversed, with the meanings of QpFileStatus.
template <class Result>
class NumberFields {
 protected:
  using Status = decltype(Result::status);

  NumberFields(std::istream& in, const TextCaps& caps, const std::string& source) : fields_(in, caps), source_(source) {}

  // The reading stopped before the end: a line or the text above its cap (the line too
  // long at the column just past the cap), or a read error (which belongs to no place).
  [[nodiscard]] Result reading_failure() const {
    const LineReader& lines = fields_.lines();
    switch (fields_.stop()) {
      case LineStatus::kLineTooLong:
        return failure<Result>(Status::kLineTooLong, source_, lines.line_number(),
                               static_cast<int>(lines.caps().max_line_bytes) + 1, lines.stop_reason());
      case LineStatus::kTooLarge:
        return failure<Result>(Status::kFileTooLarge, source_, lines.line_number(), 0, lines.stop_reason());
      case LineStatus::kLine:
      case LineStatus::kEnd:
      case LineStatus::kReadError: break;
    }
    return failure<Result>(Status::kFileUnreadable, source_, 0, 0, lines.stop_reason());
  }

  // The next field, or false with a missing-number error naming `name`.
  bool next_field(const std::string& name) {
    const std::optional<Field> f = fields_.next();
    if (!f) {
      error_ = fields_.stop() != LineStatus::kEnd ? reading_failure()
                                                  : failure<Result>(Status::kMissingNumber, source_, fields_.line(), 0,
                                                                    concat("the file ends where ", name, " should be"));
      return false;
    }
    last_ = *f;
    return true;
  }

  // An integer field (a size, a level, a row id): kBadSize when out of the int64 range,
  // kBadNumber when not an integer.
  bool read_integer(const std::string& name, std::int64_t& value) {
    if (!next_field(name)) return false;
    std::string_view text = last_.text;
    if (text.size() > 1 && text[0] == '+' && text[1] != '-') text.remove_prefix(1);
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec == std::errc::result_out_of_range && ptr == end) {
      error_ = failure_at<Result>(Status::kBadSize, source_, last_,
                                  concat(name, " is out of range: ", quoted_excerpt(last_.text)));
      return false;
    }
    if (ec != std::errc{} || ptr != end) {
      error_ = failure_at<Result>(Status::kBadNumber, source_, last_,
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
      error_ = failure_at<Result>(Status::kBadNumber, source_, last_,
                                  concat(name, " is not a number: ", quoted_excerpt(last_.text)));
      return false;
    }
    if (std::isnan(*v)) {
      error_ = failure_at<Result>(Status::kNan, source_, last_, concat(name, " is NaN: ", quoted_excerpt(last_.text)));
      return false;
    }
    const bool infinite_ok =
        (allowed == Allowed::kMinusInfinity && *v == -kInf) || (allowed == Allowed::kPlusInfinity && *v == kInf);
    if (std::isinf(*v) && !infinite_ok) {
      const char* rule = allowed == Allowed::kFinite          ? " must be finite, found "
                         : allowed == Allowed::kMinusInfinity ? " is a lower bound: finite or -inf, found "
                                                              : " is an upper bound: finite or +inf, found ";
      error_ = failure_at<Result>(Status::kNotFinite, source_, last_, concat(name, rule, quoted_excerpt(last_.text)));
      return false;
    }
    value = *v;
    return true;
  }

  // An upper bound just read (at last_) checked against its lower one.
  bool check_order(const std::string& lower_name, double lower, const std::string& upper_name, double upper) {
    if (lower <= upper) return true;
    error_ = failure_at<Result>(Status::kBoundsReversed, source_, last_,
                                concat(lower_name, " = ", number_text(lower), " is above ", upper_name, " = ",
                                       number_text(upper)));
    return false;
  }

  // A line of lower bounds, then a line of upper bounds, each upper checked against its lower.
  bool read_bounds(const char* lower_name, const char* upper_name, Eigen::VectorXd& lower, Eigen::VectorXd& upper) {
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (!read_value(lower_name, i, Allowed::kMinusInfinity, lower[i])) return false;
    }
    for (Eigen::Index i = 0; i < upper.size(); ++i) {
      if (!read_value(upper_name, i, Allowed::kPlusInfinity, upper[i]) ||
          !check_order(index_name(lower_name, i), lower[i], index_name(upper_name, i), upper[i]))
        return false;
    }
    return true;
  }

  // Nothing after the last number (named `last`), and the reading ended at the end of the text.
  bool read_end(Status trailing, const std::string& last) {
    if (const std::optional<Field> extra = fields_.next()) {
      error_ = failure_at<Result>(trailing, source_, *extra,
                                  concat("unexpected ", quoted_excerpt(extra->text), " after the last number (", last, ")"));
      return false;
    }
    if (fields_.stop() != LineStatus::kEnd) {
      error_ = reading_failure();
      return false;
    }
    return true;
  }

  FieldReader fields_;
  const std::string& source_;
  Field last_;     // the field read last
  Result error_;   // the failure that ended a read_* call returning false
};

}  // namespace concerto::io::fields
