// Reader and writer of the prioritized-QP text format of include/concerto/io/hierarchical_qp_file.hpp,
// on the field reading lib/number_fields.hpp shares with qp_file. Not RT.
#include "concerto/io/hierarchical_qp_file.hpp"

#include <fstream>
#include <sstream>

#include "error_text.hpp"
#include "number_fields.hpp"
#include "text_file.hpp"

namespace concerto::io {

namespace {

using Status = HierarchicalQpFileStatus;
using Result = HierarchicalQpFileResult;
using fields::Allowed;
using fields::index_name;
using fields::number_text;
using fields::write_row;

constexpr TextCaps kCaps{kQpFileMaxBytes, kQpFileMaxLineBytes};

// Reads the numbers of one prioritized QP; the first failure ends it.
class HierarchicalQpParser : fields::NumberFields<Result> {
 public:
  HierarchicalQpParser(std::istream& in, const std::string& source) : NumberFields(in, kCaps, source) {}

  Result parse() {
    std::int64_t n = 0;
    std::int64_t m = 0;
    std::int64_t t = 0;
    if (!read_integer("n", n)) return std::move(error_);
    const fields::Field n_field = last_;
    if (!read_integer("m", m)) return std::move(error_);
    const fields::Field m_field = last_;
    if (!read_integer("t", t)) return std::move(error_);
    const fields::Field t_field = last_;
    if (n < 1) return fail_at(Status::kBadSize, n_field, concat("n must be at least 1, found ", std::to_string(n)));
    if (m < 0) return fail_at(Status::kBadSize, m_field, concat("m must not be negative, found ", std::to_string(m)));
    if (t < 1) return fail_at(Status::kBadSize, t_field, concat("t must be at least 1, found ", std::to_string(t)));
    if (n > kQpFileMaxNumbers || m > kQpFileMaxNumbers || t > kQpFileMaxNumbers || n * (n + m + t) > kQpFileMaxNumbers) {
      return fail_at(Status::kBadSize, n_field,
                     concat("n = ", std::to_string(n), ", m = ", std::to_string(m), ", t = ", std::to_string(t),
                            ": the rows would hold more than ", std::to_string(kQpFileMaxNumbers),
                            " numbers (the reader's limit)"));
    }
    HierarchicalQpData d;
    d.lb.resize(n);
    d.ub.resize(n);
    d.A.resize(m, n);
    d.lA.resize(m);
    d.uA.resize(m);
    d.J.resize(t, n);
    d.lo.resize(t);
    d.hi.resize(t);
    d.weight.resize(t);
    d.level.resize(static_cast<std::size_t>(t));
    d.row_id.resize(static_cast<std::size_t>(t));
    if (!read_bounds("lb", "ub", d.lb, d.ub)) return std::move(error_);
    for (Eigen::Index i = 0; i < m; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (!read_value("A", i, j, Allowed::kFinite, d.A(i, j))) return std::move(error_);
      }
    }
    if (!read_bounds("lA", "uA", d.lA, d.uA)) return std::move(error_);
    for (Eigen::Index i = 0; i < t; ++i) {
      if (!read_task_row(i, d)) return std::move(error_);
    }
    if (!read_named("regularization", Allowed::kFinite, d.regularization)) return std::move(error_);
    if (!(d.regularization >= 0.0)) {
      return fail_at(Status::kBadRegularization, last_,
                     concat("the regularization must not be negative, found ", number_text(d.regularization)));
    }
    if (!read_end(Status::kTrailingGarbage, "regularization")) return std::move(error_);
    Result r;
    r.data = std::move(d);
    return r;
  }

 private:
  Result fail_at(Status status, const fields::Field& f, const std::string& reason) const {
    return fields::failure_at<Result>(status, source_, f, reason);
  }

  // level weight lo hi row_id J_i1 ... J_in
  bool read_task_row(Eigen::Index i, HierarchicalQpData& d) {
    const auto si = static_cast<std::size_t>(i);
    std::int64_t level = 0;
    if (!read_integer(index_name("level", i), level)) return false;
    if (level < 1 || level > std::numeric_limits<int>::max()) {
      error_ = fail_at(Status::kBadLevel, last_,
                       concat(index_name("level", i), " must be an integer from 1 (the highest priority), found ",
                              std::to_string(level)));
      return false;
    }
    d.level[si] = static_cast<int>(level);
    if (!read_value("weight", i, Allowed::kFinite, d.weight[i])) return false;
    if (!(d.weight[i] > 0.0)) {
      error_ = fail_at(Status::kBadWeight, last_,
                       concat(index_name("weight", i), " must be above 0, found ", number_text(d.weight[i])));
      return false;
    }
    if (!read_value("lo", i, Allowed::kMinusInfinity, d.lo[i]) || !read_value("hi", i, Allowed::kPlusInfinity, d.hi[i]) ||
        !check_order(index_name("lo", i), d.lo[i], index_name("hi", i), d.hi[i]))
      return false;
    std::int64_t id = 0;
    if (!read_integer(index_name("row_id", i), id)) return false;
    if (id < 0 || id >= kHierarchicalRowIdLimit) {
      error_ = fail_at(Status::kBadRowId, last_,
                       concat(index_name("row_id", i), " must be from 0 to ", std::to_string(kHierarchicalRowIdLimit - 1),
                              ", found ", std::to_string(id)));
      return false;
    }
    d.row_id[si] = static_cast<std::uint32_t>(id);
    for (Eigen::Index j = 0; j < d.J.cols(); ++j) {
      if (!read_value("J", i, j, Allowed::kFinite, d.J(i, j))) return false;
    }
    return true;
  }
};

}  // namespace

const char* to_string(HierarchicalQpFileStatus status) noexcept {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kFileNotFound: return "no such file";
    case Status::kFileUnreadable: return "the file cannot be read";
    case Status::kFileTooLarge: return "the file is larger than the reader's cap";
    case Status::kLineTooLong: return "a line is longer than the reader's cap";
    case Status::kMissingNumber: return "the file ends before the last number";
    case Status::kBadNumber: return "a field is not a number";
    case Status::kBadSize: return "bad problem size";
    case Status::kNan: return "a number is NaN";
    case Status::kNotFinite: return "an infinity where the field must be finite or infinite the other way";
    case Status::kBoundsReversed: return "lower bound above upper bound";
    case Status::kBadLevel: return "a task row's level is below 1";
    case Status::kBadWeight: return "a task row's weight is not above 0";
    case Status::kBadRowId: return "a task row's id is out of range";
    case Status::kBadRegularization: return "the regularization is negative";
    case Status::kTrailingGarbage: return "text after the last number";
  }
  return "unknown";
}

HierarchicalQpFileResult parse_hierarchical_qp(std::istream& in, const std::string& source) {
  return HierarchicalQpParser(in, source).parse();
}

HierarchicalQpFileResult parse_hierarchical_qp_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parse_hierarchical_qp(in, source);
}

HierarchicalQpFileResult read_hierarchical_qp_file(const std::filesystem::path& path) {
  TextFile file(path, kCaps);
  switch (file.failure()) {
    case OpenFailure::kNone: return parse_hierarchical_qp(file.stream(), path.string());
    case OpenFailure::kNotFound: return fields::failure<Result>(Status::kFileNotFound, path.string(), 0, 0, file.reason());
    case OpenFailure::kTooLarge: return fields::failure<Result>(Status::kFileTooLarge, path.string(), 0, 0, file.reason());
    case OpenFailure::kDirectory:
    case OpenFailure::kNotRegular:
    case OpenFailure::kUnreadable: break;
  }
  return fields::failure<Result>(Status::kFileUnreadable, path.string(), 0, 0, file.reason());
}

bool write_hierarchical_qp(std::ostream& out, const HierarchicalQpData& data) {
  if (!data.consistent()) return false;
  out << data.variables() << ' ' << data.hard_rows() << ' ' << data.task_rows() << '\n';
  write_row(out, data.lb);
  write_row(out, data.ub);
  for (Eigen::Index i = 0; i < data.A.rows(); ++i) write_row(out, data.A.row(i));
  write_row(out, data.lA);
  write_row(out, data.uA);
  for (Eigen::Index i = 0; i < data.J.rows(); ++i) {
    const auto si = static_cast<std::size_t>(i);
    out << data.level[si] << ' ' << number_text(data.weight[i]) << ' ' << number_text(data.lo[i]) << ' '
        << number_text(data.hi[i]) << ' ' << data.row_id[si];
    if (data.J.cols() > 0) out << ' ';
    write_row(out, data.J.row(i));
  }
  out << number_text(data.regularization) << '\n';
  return static_cast<bool>(out);
}

std::string format_hierarchical_qp(const HierarchicalQpData& data) {
  std::ostringstream out;
  return write_hierarchical_qp(out, data) ? out.str() : std::string();
}

}  // namespace concerto::io
