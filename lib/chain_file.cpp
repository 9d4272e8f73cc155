// Reader of the chain-table text format: tokenising, number checks and the line-numbered
// error messages of include/concerto/io/chain_file.hpp. Not RT.
#include "concerto/io/chain_file.hpp"

#include "concerto/kinematics/joint_axis.hpp"
#include "error_text.hpp"
#include "number_fields.hpp"
#include "text_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>
#include <sstream>
#include <string_view>
#include <system_error>

namespace concerto::io {

namespace {

constexpr int kFieldsPerRow = 14;
constexpr std::array<const char*, kFieldsPerRow> kFieldNames{
    "name", "type", "x", "y", "z", "roll", "pitch", "yaw", "axis_x", "axis_y", "axis_z", "lower", "upper", "velocity"};
constexpr int kFirstNumber = 2;  // fields before this are name and type
constexpr TextCaps kCaps{kChainFileMaxBytes, kChainFileMaxLineBytes};

using RowFields = std::array<std::string_view, kFieldsPerRow>;

// The blank-separated fields of one line into `fields` (the first kFieldsPerRow of them)
// and their count: a line of many fields costs no memory per field. Blanks are spaces,
// tabs and a trailing '\r' (files written on Windows).
std::size_t split_fields(std::string_view line, RowFields& fields) {
  std::size_t count = 0;
  std::size_t i = 0;
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i == start) break;
    if (count < fields.size()) fields[count] = line.substr(start, i - start);
    ++count;
  }
  return count;
}

using fields::parse_number;  // the whole field a number, an optional leading '+'

std::optional<JointType> parse_type(std::string_view field, bool& continuous) {
  continuous = field == "continuous";
  if (field == "revolute" || continuous) return JointType::kRevolute;
  if (field == "prismatic") return JointType::kPrismatic;
  if (field == "fixed") return JointType::kFixed;
  return std::nullopt;
}

ChainFileResult failure(ChainFileStatus status, const std::string& source, int line, const std::string& reason) {
  ChainFileResult r;
  r.status = status;
  r.line = line;
  r.error = line > 0 ? concat(source, ":", std::to_string(line), ": ", reason) : concat(source, ": ", reason);
  return r;
}

// The reading stopped before the end: a cap, or a read error (which belongs to no line).
ChainFileResult reading_failure(const LineReader& lines, LineStatus stop, const std::string& source) {
  switch (stop) {
    case LineStatus::kLineTooLong:
      return failure(ChainFileStatus::kLineTooLong, source, lines.line_number(), lines.stop_reason());
    case LineStatus::kTooLarge:
      return failure(ChainFileStatus::kFileTooLarge, source, lines.line_number(), lines.stop_reason());
    case LineStatus::kLine:
    case LineStatus::kEnd:
    case LineStatus::kReadError: break;
  }
  return failure(ChainFileStatus::kFileUnreadable, source, 0, lines.stop_reason());
}

}  // namespace

const char* to_string(ChainFileStatus status) noexcept {
  switch (status) {
    case ChainFileStatus::kOk: return "ok";
    case ChainFileStatus::kFileNotFound: return "no such file";
    case ChainFileStatus::kFileUnreadable: return "the file cannot be read";
    case ChainFileStatus::kFileTooLarge: return "the file is larger than the reader's cap";
    case ChainFileStatus::kLineTooLong: return "a line is longer than the reader's cap";
    case ChainFileStatus::kFieldCount: return "a row does not have 14 fields";
    case ChainFileStatus::kUnknownType: return "unknown joint type";
    case ChainFileStatus::kBadNumber: return "a field is not a number";
    case ChainFileStatus::kNotFinite: return "a geometry field is not finite or a limit is NaN";
    case ChainFileStatus::kZeroAxis: return "a moving joint has a zero axis";
    case ChainFileStatus::kLimitsReversed: return "lower limit above upper limit";
    case ChainFileStatus::kNegativeVelocity: return "negative velocity limit";
    case ChainFileStatus::kDuplicateName: return "duplicate segment name";
    case ChainFileStatus::kTooManySegments: return "too many segments";
    case ChainFileStatus::kNoMovingJoint: return "no moving joint";
    case ChainFileStatus::kUnwritableName: return "a segment name a row cannot hold";
  }
  return "unknown";
}

ChainFileResult parse_chain(std::istream& in, const std::string& source) {
  SerialChain<kChainFileMaxSegments> chain;
  std::vector<std::string> names;
  LineReader lines(in, kCaps);
  LineStatus got = LineStatus::kLine;
  while ((got = lines.next()) == LineStatus::kLine) {
    const int line = lines.line_number();
    RowFields fields;
    const std::size_t count = split_fields(lines.line(), fields);
    if (count == 0 || fields[0].front() == '#') continue;
    if (count != kFieldsPerRow) {
      return failure(ChainFileStatus::kFieldCount, source, line,
                     concat("expected 14 fields (name type x y z roll pitch yaw axis_x axis_y axis_z lower upper "
                            "velocity), found ",
                            std::to_string(count)));
    }
    if (chain.segment_count == kChainFileMaxSegments) {
      return failure(ChainFileStatus::kTooManySegments, source, line,
                     concat("more than ", std::to_string(kChainFileMaxSegments), " segments"));
    }
    for (const std::string& other : names) {
      if (other == fields[0]) {
        return failure(ChainFileStatus::kDuplicateName, source, line,
                       concat("duplicate segment name ", quoted_excerpt(fields[0])));
      }
    }
    bool continuous = false;
    const std::optional<JointType> type = parse_type(fields[1], continuous);
    if (!type) {
      return failure(ChainFileStatus::kUnknownType, source, line,
                     concat("unknown joint type ", quoted_excerpt(fields[1]),
                            " (revolute, prismatic, continuous or fixed)"));
    }
    std::array<double, kFieldsPerRow> v{};
    for (int k = kFirstNumber; k < kFieldsPerRow; ++k) {
      const auto u = static_cast<std::size_t>(k);
      const std::optional<double> x = parse_number(fields[u]);
      if (!x) {
        return failure(ChainFileStatus::kBadNumber, source, line,
                       concat(kFieldNames[u], " is not a number: ", quoted_excerpt(fields[u])));
      }
      v[u] = *x;
    }
    for (int k = kFirstNumber; k < 11; ++k) {  // x .. axis_z
      const auto u = static_cast<std::size_t>(k);
      if (!std::isfinite(v[u])) {
        return failure(ChainFileStatus::kNotFinite, source, line,
                       concat(kFieldNames[u], " must be finite, found ", quoted_excerpt(fields[u])));
      }
    }
    ChainSegment s;
    s.type = *type;
    s.xyz = {v[2], v[3], v[4]};
    s.rpy = {v[5], v[6], v[7]};
    s.axis = {v[8], v[9], v[10]};
    if (s.type != JointType::kFixed) {
      // The rule ChainKinematics::configure applies (the length computed without overflow),
      // so a chain read here configures; the components are finite by the check above.
      Eigen::Vector3d unit;
      if (unit_joint_axis(s.axis, unit) != JointAxisStatus::kOk) {
        return failure(ChainFileStatus::kZeroAxis, source, line,
                       concat("the axis of moving joint ", quoted_excerpt(fields[0]), " is zero (length below ",
                              shortest_text(kMinJointAxisLength), ")"));
      }
      // NaN would slip through every comparison below, so it is refused first.
      for (int k = continuous ? 13 : 11; k < kFieldsPerRow; ++k) {
        const auto u = static_cast<std::size_t>(k);
        if (std::isnan(v[u])) {
          return failure(ChainFileStatus::kNotFinite, source, line,
                         concat(kFieldNames[u], " of moving joint ", quoted_excerpt(fields[0]), " is NaN"));
        }
      }
      if (continuous) {
        v[11] = -std::numeric_limits<double>::infinity();
        v[12] = std::numeric_limits<double>::infinity();
      } else if (v[11] > v[12]) {
        return failure(ChainFileStatus::kLimitsReversed, source, line,
                       concat("lower limit ", quoted_excerpt(fields[11]), " is above upper limit ",
                              quoted_excerpt(fields[12])));
      }
      if (v[13] < 0.0) {
        return failure(ChainFileStatus::kNegativeVelocity, source, line,
                       concat("velocity limit ", quoted_excerpt(fields[13]), " is negative"));
      }
      s.lower = v[11];
      s.upper = v[12];
      s.velocity = v[13];
    }
    chain.segments[static_cast<std::size_t>(chain.segment_count++)] = s;
    names.emplace_back(fields[0]);
  }
  if (got != LineStatus::kEnd) return reading_failure(lines, got, source);
  if (chain.joint_count() == 0) {
    return failure(ChainFileStatus::kNoMovingJoint, source, 0,
                   concat("no moving joint (revolute, prismatic or continuous row) in ",
                          std::to_string(chain.segment_count), " segments"));
  }
  ChainFileResult r;
  r.chain = chain;
  r.names = std::move(names);
  return r;
}

ChainFileResult parse_chain_text(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  return parse_chain(in, source);
}

ChainFileStatus write_chain(std::ostream& out, const SerialChain<kChainFileMaxSegments>& chain,
                            const std::vector<std::string>& names, std::string& error) {
  const auto count = static_cast<std::size_t>(chain.segment_count);
  if (names.size() != count) {
    error = concat("the chain has ", std::to_string(count), " segments but ", std::to_string(names.size()), " names");
    return ChainFileStatus::kUnwritableName;
  }
  for (std::size_t i = 0; i < count; ++i) {
    const std::string& name = names[i];
    const bool printable = std::all_of(name.begin(), name.end(), [](char c) { return c > ' ' && c <= '~'; });
    if (name.empty() || !printable || name.front() == '#') {
      error = concat("segment ", std::to_string(i + 1), " is named ", quoted_excerpt(name),
                     ", which a row cannot hold (printable ASCII without blanks, not starting with '#')");
      return ChainFileStatus::kUnwritableName;
    }
    for (std::size_t k = 0; k < i; ++k) {
      if (names[k] == name) {
        error = concat("segments ", std::to_string(k + 1), " and ", std::to_string(i + 1), " are both named ",
                       quoted_excerpt(name));
        return ChainFileStatus::kDuplicateName;
      }
    }
  }
  out << "# columns: name type x y z roll pitch yaw axis_x axis_y axis_z lower upper velocity\n"
         "# URDF convention: T_parent_child(q) = Trans(xyz) * Rz(yaw) Ry(pitch) Rx(roll) * Motion(axis, q)\n";
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < count; ++i) {
    const ChainSegment& s = chain.segments[i];
    const bool continuous = s.type == JointType::kRevolute && s.lower == -kInf && s.upper == kInf;
    const char* type = continuous ? "continuous"
                       : s.type == JointType::kRevolute ? "revolute"
                       : s.type == JointType::kPrismatic ? "prismatic"
                                                          : "fixed";
    out << names[i] << ' ' << type;
    for (const double v : {s.xyz[0], s.xyz[1], s.xyz[2], s.rpy[0], s.rpy[1], s.rpy[2], s.axis[0], s.axis[1], s.axis[2]}) {
      out << ' ' << shortest_text(v);
    }
    const bool fixed = s.type == JointType::kFixed;
    for (const double v : {s.lower, s.upper, s.velocity}) out << ' ' << shortest_text(fixed ? 0.0 : v);
    out << '\n';
  }
  return ChainFileStatus::kOk;
}

ChainFileResult read_chain_file(const std::filesystem::path& path) {
  TextFile file(path, kCaps);
  switch (file.failure()) {
    case OpenFailure::kNone: return parse_chain(file.stream(), path.string());
    case OpenFailure::kNotFound: return failure(ChainFileStatus::kFileNotFound, path.string(), 0, file.reason());
    case OpenFailure::kTooLarge: return failure(ChainFileStatus::kFileTooLarge, path.string(), 0, file.reason());
    case OpenFailure::kDirectory:
    case OpenFailure::kNotRegular:
    case OpenFailure::kUnreadable: break;
  }
  return failure(ChainFileStatus::kFileUnreadable, path.string(), 0, file.reason());
}

}  // namespace concerto::io
