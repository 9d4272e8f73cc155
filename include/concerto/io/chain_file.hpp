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

// What the reader takes in is capped, so that no file or stream can make it read without
// end or hold memory out of proportion to a chain (issue 15: /dev/zero read until memory
// ran out, a FIFO blocked it, a 40 MB line of 20 M fields cost 900 MB):
//   - read_chain_file opens regular files only: a directory, FIFO, socket or device is
//     refused (kFileUnreadable) without blocking and without reading a byte;
//   - at most kChainFileMaxBytes in all (a file above it is refused before reading, a
//     stream stops there: kFileTooLarge) and kChainFileMaxLineBytes a line, not counting
//     its '\n' (kLineTooLong; comment lines too);
//   - memory is the one line buffer (and, reading a file, a 16 KiB read buffer) plus the
//     chain, whatever the input: fields beyond the fourteenth are counted, not stored;
//   - an error quotes at most 32 bytes of a field (then "..." and the field's length),
//     bytes outside printable ASCII written as \xNN.
// A row is 14 fields, under 400 bytes with 17-digit numbers, and 32 rows at the line cap are
// 128 KiB, so the caps leave room for long names and comments while keeping the worst case
// small. They apply to parse_chain and parse_chain_text as well.
inline constexpr std::int64_t kChainFileMaxBytes = std::int64_t{1} << 20;  // 1 MiB
inline constexpr std::int64_t kChainFileMaxLineBytes = 4096;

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
  kFileUnreadable,    // not a regular file (a directory, FIFO, socket, device) or reading it failed
  kFileTooLarge,      // the file or stream holds more than kChainFileMaxBytes
  kLineTooLong,       // a line holds more than kChainFileMaxLineBytes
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
  kUnwritableName,    // write_chain only: a name a row cannot hold (empty, a blank, '#' first, not printable)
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

// Writes `chain` as chain-table text (a header comment, then one row per segment, every
// number in its shortest form that reads back exactly) that parse_chain reads back to the
// same segments and names: a revolute segment with lower -inf and upper +inf is written
// `continuous`, a fixed one with lower, upper and velocity 0. `names[i]` names segments[i]
// (printable ASCII, no blank, not starting with '#', unique). On a name it cannot write it
// writes nothing and returns kUnwritableName or kDuplicateName, `error` naming the segment.
[[nodiscard]] ChainFileStatus write_chain(std::ostream& out, const SerialChain<kChainFileMaxSegments>& chain,
                                          const std::vector<std::string>& names, std::string& error);  // not RT

}  // namespace concerto::io
