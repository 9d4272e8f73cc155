// Reader of the chain-table text format (refdata/kinematics/*.chain): one URDF joint per
// row, read into a SerialChain plus the segment names, with line-numbered errors.
#pragma once

// not RT: reading a chain file allocates (strings, streams); call it at configuration time.

#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>
#include <vector>

#include "concerto/kinematics/serial_chain.hpp"

namespace concerto::io {

// Capacity of a chain read from a file, counting fixed segments; every one may be a
// moving joint.
inline constexpr int kChainFileMaxSegments = 32;

// The format, one row per segment from the base to the flange, fields separated by
// blanks or tabs:
//   name type x y z roll pitch yaw axis_x axis_y axis_z lower upper velocity
// type is revolute | prismatic | continuous | fixed; lengths in m, angles in rad, the
// velocity limit in rad/s or m/s; URDF convention T(q) = Trans(xyz) * Rz(yaw) Ry(pitch)
// Rx(roll) * Motion(axis, q). Lines whose first non-blank character is '#' and blank
// lines are skipped. Numbers are decimal (from_chars syntax, an optional leading '+',
// `inf` and `nan` accepted where the field allows them):
//   - x..axis_z must be finite; a moving joint's axis must be at least kMinJointAxisLength
//     (1e-12) long, measured as unit_joint_axis() does (without overflow: 1e154 or DBL_MAX
//     components are a direction like any other); it is stored as written, not normalised:
//     the kinematics normalises it by the same rule;
//   - revolute and prismatic limits: lower <= upper (either may be infinite, not NaN),
//     velocity >= 0 (may be infinite, not NaN);
//   - continuous is stored as revolute with limits -inf, +inf (its lower and upper
//     fields are read as numbers, any value, and ignored); velocity as for revolute;
//   - fixed rows: lower, upper and velocity may be any number including `nan` and are
//     stored as 0 (unused).
// Segment names must be unique; the chain needs at least one moving joint.
enum class ChainFileStatus : std::uint8_t {
  kOk,
  kFileNotFound,      // no file at the path
  kFileUnreadable,    // the path is a directory or reading it failed
  kFieldCount,        // a row does not have 14 fields
  kUnknownType,       // type is not revolute, prismatic, continuous or fixed
  kBadNumber,         // a field is not a number
  kNotFinite,         // a geometry field is NaN or infinite, or a limit is NaN
  kZeroAxis,          // a moving joint's axis is shorter than kMinJointAxisLength
  kLimitsReversed,    // lower > upper
  kNegativeVelocity,  // velocity < 0
  kDuplicateName,     // two segments share a name
  kTooManySegments,   // more than kChainFileMaxSegments rows
  kNoMovingJoint,     // no revolute, prismatic or continuous row
};

[[nodiscard]] const char* to_string(ChainFileStatus status) noexcept;

// The outcome of reading a chain: on success `chain` holds it and `names[i]` names
// segments[i]; otherwise `chain` is empty and `error` reads "<source>:<line>: <reason>"
// (no line part when the error belongs to no line).
struct ChainFileResult {
  ChainFileStatus status = ChainFileStatus::kOk;
  std::optional<SerialChain<kChainFileMaxSegments>> chain;
  std::vector<std::string> names;  // not RT
  int line = 0;  // 1-based line of the offending row, 0 when the error has no line
  std::string error;  // not RT

  [[nodiscard]] bool ok() const noexcept { return status == ChainFileStatus::kOk; }
};

// Reads the file at `path`; `source` in messages is the path as given.
[[nodiscard]] ChainFileResult read_chain_file(const std::filesystem::path& path);
// Parses chain text from a stream or a string; `source` names it in error messages.
[[nodiscard]] ChainFileResult parse_chain(std::istream& in, const std::string& source = "<input>");  // not RT
[[nodiscard]] ChainFileResult parse_chain_text(const std::string& text, const std::string& source = "<input>");  // not RT

}  // namespace concerto::io
