// concerto-fri: decodes and re-encodes KUKA FRI datagrams (LBR iiwa Sunrise FRI and LWR4
// FRI 1.0) and runs a simulated robot controller over UDP, for manual tests. Not RT.
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_messages.hpp"
#include "fri/little_endian.hpp"
#include "fri/lwr4_codec.hpp"
#include "fri/lwr4_messages.hpp"
#include "fri/sim/simulated_krc.hpp"
#include "fri/sim/simulated_sunrise.hpp"

namespace {

namespace fri = concerto::fri;
namespace lwr4 = concerto::fri::lwr4;

// Exit codes: 0 success, 1 the simulated controller saw contract violations, 2 an error
// (usage, unreadable input, a datagram that is not FRI, a socket that cannot be opened).
constexpr int kExitViolations = 1;
constexpr int kExitError = 2;

using Bytes = std::vector<std::uint8_t>;

void print_usage(std::FILE* out) {
  std::fprintf(out,
               "usage: concerto-fri decode HEX|FILE\n"
               "       concerto-fri roundtrip HEX|FILE\n"
               "       concerto-fri sim iiwa|lwr4 [--port P] [--period-ms T] [--seconds S]\n"
               "       concerto-fri --help\n"
               "\n"
               "decode     prints every field of a KUKA FRI datagram, one `name: value` per line.\n"
               "           The kind is detected by id and size: 916 bytes with datagramId 0x2006 is\n"
               "           an LWR4 (FRI 1.0) measurement, 376 bytes with id 0x1005 an LWR4 command;\n"
               "           otherwise a protobuf message with header.messageIdentifier 0x245142 is an\n"
               "           iiwa (Sunrise FRI) FRIMonitoringMessage and 0x34001 an FRICommandMessage.\n"
               "           Optional iiwa fields that are not set print as `(absent)`. Doubles print\n"
               "           with 17 significant digits, LWR4 floats with 9 (exact on reading back).\n"
               "           LWR4 estExtTcpFT and the Jacobian print in the wire's order (Fx Fy Fz Tz\n"
               "           Ty Tx; rows X Y Z RZ RY RX) and again reordered to Tx Ty Tz / RX RY RZ.\n"
               "roundtrip  decodes and re-encodes, printing the re-encoded datagram as lowercase hex\n"
               "           on one line; a note on stderr says when it differs from the input.\n"
               "HEX|FILE   a datagram as hexadecimal digits (spaces allowed), or a file holding\n"
               "           either the raw bytes of one datagram or text: one datagram in hex per\n"
               "           line, optionally `label: HEX` (the format of golden_position_mode.txt),\n"
               "           `#` lines are comments. With several datagrams each is printed after a\n"
               "           `== label ==` line (decode) or on its own line (roundtrip).\n"
               "sim        runs a simulated robot controller on 127.0.0.1 that sends to the client\n"
               "           at 127.0.0.1:P (from an ephemeral port; the client replies to the sender),\n"
               "           walks its session states, checks every reply against the client\n"
               "           contract and prints a report: violations (what a real controller\n"
               "           would refuse or drop out of commanding on) and observations (what\n"
               "           it runs with but concerto's client never does, e.g. answers to\n"
               "           duplicates as KUKA's SDK and FRILibrary give them):\n"
               "  iiwa     Sunrise FRI: MONITORING_WAIT, MONITORING_READY, COMMANDING_WAIT (10 %%\n"
               "           of the messages each), COMMANDING_ACTIVE (60 %%), IDLE (10 %%); position\n"
               "           mode, receiveMultiplier 1; default port 30200.\n"
               "  lwr4     FRI 1.0 KRC: monitor mode while the quality ramps to PERFECT, command\n"
               "           mode, back to monitor mode when the quality drops or a command jumps,\n"
               "           the last 10 %% in monitor mode; default port 49938.\n"
               "  --port P        the client's UDP port (1..65535)\n"
               "  --period-ms T   the send period in ms (1..1000, default 5)\n"
               "  --seconds S     how long to run (0 < S <= 3600, default 10)\n"
               "\n"
               "Exit status: 0 success; 1 sim saw contract violations in the client's replies;\n"
               "2 an error: usage, unreadable input, bad hex, a datagram that is not FRI (the\n"
               "message gives the decoders' reasons), a socket that cannot be opened. Errors go\n"
               "to stderr.\n");
}

[[noreturn]] void fail(const std::string& message) {
  std::fprintf(stderr, "concerto-fri: %s (try --help)\n", message.c_str());
  std::exit(kExitError);
}

// ---- input ----------------------------------------------------------------------------

struct Datagram {
  std::string label;
  Bytes bytes;
};

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// Hex digits with optional white space between byte pairs; nullopt with a reason otherwise.
std::optional<Bytes> parse_hex(std::string_view text, std::string& why) {
  std::string digits;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c)) != 0) continue;
    if (hex_value(c) < 0) {
      why = "'" + std::string(1, c) + "' at position " + std::to_string(i + 1) + " is not a hex digit";
      return std::nullopt;
    }
    digits += c;
  }
  if (digits.empty()) {
    why = "no hex digits";
    return std::nullopt;
  }
  if (digits.size() % 2 != 0) {
    why = "an odd number of hex digits (" + std::to_string(digits.size()) + ")";
    return std::nullopt;
  }
  Bytes bytes(digits.size() / 2);
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = static_cast<std::uint8_t>(hex_value(digits[2 * i]) * 16 + hex_value(digits[2 * i + 1]));
  }
  return bytes;
}

bool is_text(const std::string& content) {
  for (const char c : content) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x80 || (u < 0x20 && std::isspace(u) == 0)) return false;
  }
  return true;
}

std::vector<Datagram> read_input(const std::string& arg) {
  std::error_code ec;
  if (std::filesystem::is_regular_file(arg, ec)) {
    std::ifstream in(arg, std::ios::binary);
    if (!in) fail(arg + ": cannot be read");
    const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (content.empty()) fail(arg + ": the file is empty");
    if (!is_text(content)) return {{arg, Bytes(content.begin(), content.end())}};
    std::vector<Datagram> datagrams;
    std::size_t line_number = 0;
    std::size_t start = 0;
    while (start <= content.size()) {
      std::size_t end = content.find('\n', start);
      if (end == std::string::npos) end = content.size();
      const std::string line = content.substr(start, end - start);
      start = end + 1;
      ++line_number;
      const std::size_t first = line.find_first_not_of(" \t\r");
      if (first == std::string::npos || line[first] == '#') continue;
      const std::size_t colon = line.find(':');
      std::string label = colon == std::string::npos ? arg + ":" + std::to_string(line_number) : line.substr(0, colon);
      const std::string hex = colon == std::string::npos ? line : line.substr(colon + 1);
      std::string why;
      const std::optional<Bytes> bytes = parse_hex(hex, why);
      if (!bytes) fail(arg + ":" + std::to_string(line_number) + ": " + why);
      datagrams.push_back({label, *bytes});
    }
    if (datagrams.empty()) fail(arg + ": no datagram in the file");
    return datagrams;
  }
  std::string why;
  const std::optional<Bytes> bytes = parse_hex(arg, why);
  if (!bytes) fail("'" + (arg.size() > 40 ? arg.substr(0, 40) + "..." : arg) + "' is neither a file nor hex: " + why);
  return {{"", *bytes}};
}

// ---- detection --------------------------------------------------------------------------

enum class Kind { kIiwaMonitoring, kIiwaCommand, kLwr4Measurement, kLwr4Command };

struct Decoded {
  Kind kind = Kind::kIiwaMonitoring;
  // The structs are a few kB each: on the heap.
  std::unique_ptr<fri::MonitoringMessage> monitoring = std::make_unique<fri::MonitoringMessage>();
  std::unique_ptr<fri::CommandMessage> command = std::make_unique<fri::CommandMessage>();
  std::unique_ptr<lwr4::Measurement> measurement = std::make_unique<lwr4::Measurement>();
  std::unique_ptr<lwr4::Command> lwr4_command = std::make_unique<lwr4::Command>();
};

std::string hex_u16(std::uint16_t v) {
  char text[16];
  std::snprintf(text, sizeof text, "0x%04x", static_cast<unsigned>(v));
  return text;
}

// Decodes by id and size; fails with every decoder's reason when none accepts it.
Decoded detect(const Datagram& d) {
  Decoded out;
  const Bytes& b = d.bytes;
  std::string lwr4_reason;
  if (b.size() == lwr4::kMeasurementSize || b.size() == lwr4::kCommandSize) {
    const bool measurement = b.size() == lwr4::kMeasurementSize;
    const lwr4::CodecStatus s = measurement ? lwr4::decode_measurement(b.data(), b.size(), *out.measurement)
                                            : lwr4::decode_command(b.data(), b.size(), *out.lwr4_command);
    if (s == lwr4::CodecStatus::kOk) {
      out.kind = measurement ? Kind::kLwr4Measurement : Kind::kLwr4Command;
      return out;
    }
    lwr4_reason = std::string(measurement ? "as a measurement" : "as a command") + ": " + lwr4::to_string(s) +
                  " (datagramId " + hex_u16(fri::load_u16(b.data() + 6)) + ", packetSize " +
                  std::to_string(fri::load_u16(b.data() + 4)) + ")";
  } else {
    lwr4_reason = std::to_string(b.size()) + " bytes is neither 916 (measurement) nor 376 (command)";
  }
  const fri::DecodeStatus m = fri::decode_monitoring(b.data(), b.size(), *out.monitoring);
  if (m == fri::DecodeStatus::kOk) {
    out.kind = Kind::kIiwaMonitoring;
    return out;
  }
  const fri::DecodeStatus c = fri::decode_command(b.data(), b.size(), *out.command);
  if (c == fri::DecodeStatus::kOk) {
    out.kind = Kind::kIiwaCommand;
    return out;
  }
  fail((d.label.empty() ? std::string() : d.label + ": ") + "not a KUKA FRI datagram (" + std::to_string(b.size()) +
       " bytes): LWR4 " + lwr4_reason + "; iiwa monitoring: " + fri::to_string(m) + "; iiwa command: " +
       fri::to_string(c));
}

// ---- printing: iiwa -----------------------------------------------------------------------

template <typename E>
std::string named(E value, std::initializer_list<const char*> names) {
  const auto v = static_cast<long long>(value);
  const char* name = v >= 0 && v < static_cast<long long>(names.size()) ? names.begin()[v] : "unknown";
  return std::string(name) + " (" + std::to_string(v) + ")";
}

std::string session_state_name(fri::SessionState s) {
  return named(s, {"IDLE", "MONITORING_WAIT", "MONITORING_READY", "COMMANDING_WAIT", "COMMANDING_ACTIVE"});
}

void field(const std::string& name, const std::string& value) {
  std::printf("%s: %s\n", name.c_str(), value.c_str());
}

void absent(const std::string& name) { field(name, "(absent)"); }

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string number(float v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(v));
  return text;
}

template <typename T>
std::string numbers(const T* v, std::size_t n) {
  std::string s;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += ' ';
    s += number(v[i]);
  }
  return s;
}

void joint_values(const std::string& name, bool has, const fri::JointValues& v) {
  if (has) {
    field(name, numbers(v.data(), v.size()));
  } else {
    absent(name);
  }
}

void timestamp(const std::string& name, bool has, const fri::TimeStamp& t) {
  if (has) {
    field(name + ".sec", std::to_string(t.sec));
    field(name + ".nanosec", std::to_string(t.nanosec));
  } else {
    absent(name);
  }
}

void io_values(const std::string& name, const fri::FriIOValue* values, std::size_t count) {
  field(name + ".count", std::to_string(count));
  for (std::size_t i = 0; i < count; ++i) {
    const fri::FriIOValue& io = values[i];
    const std::string p = name + "[" + std::to_string(i) + "]";
    field(p + ".name", std::string(io.name.view()));
    field(p + ".type", named(io.type, {"BOOLEAN", "DIGITAL", "ANALOG"}));
    field(p + ".direction", named(io.direction, {"INPUT", "OUTPUT"}));
    if (io.has_digital_value) {
      field(p + ".digitalValue", std::to_string(io.digital_value));
    } else {
      absent(p + ".digitalValue");
    }
    if (io.has_analog_value) {
      field(p + ".analogValue", number(io.analog_value));
    } else {
      absent(p + ".analogValue");
    }
  }
}

void transformations(const std::string& name, const fri::Transformation* t, std::size_t count) {
  field(name + ".count", std::to_string(count));
  for (std::size_t i = 0; i < count; ++i) {
    const std::string p = name + "[" + std::to_string(i) + "]";
    field(p + ".name", std::string(t[i].name.view()));
    field(p + ".matrix", numbers(t[i].matrix.data(), t[i].matrix_count));
    timestamp(p + ".timestamp", t[i].has_timestamp, t[i].timestamp);
  }
}

void header(const fri::MessageHeader& h) {
  char id[16];
  std::snprintf(id, sizeof id, "0x%x", h.message_identifier);
  field("header.messageIdentifier", id);
  field("header.sequenceCounter", std::to_string(h.sequence_counter));
  field("header.reflectedSequenceCounter", std::to_string(h.reflected_sequence_counter));
}

void end_of_message(bool has, const fri::MessageEndOf& e) {
  if (!has) return absent("endOfMessageData");
  if (e.has_message_length) {
    field("endOfMessageData.messageLength", std::to_string(e.message_length));
  } else {
    absent("endOfMessageData.messageLength");
  }
  if (e.has_message_checksum && e.message_checksum.has_crc32) {
    field("endOfMessageData.messageChecksum.crc32", std::to_string(e.message_checksum.crc32));
  } else {
    absent("endOfMessageData.messageChecksum");
  }
}

void print_iiwa_monitoring(const fri::MonitoringMessage& m, std::size_t size) {
  field("message", "LBR iiwa Sunrise FRI FRIMonitoringMessage, " + std::to_string(size) + " bytes");
  header(m.header);
  if (m.has_robot_info) {
    const fri::RobotInfo& r = m.robot_info;
    field("robotInfo.numberOfJoints", r.has_number_of_joints ? std::to_string(r.number_of_joints) : "(absent)");
    field("robotInfo.safetyState",
          r.has_safety_state ? named(r.safety_state, {"NORMAL", "STOP_0", "STOP_1", "STOP_2"}) : "(absent)");
    std::string drives;
    for (std::size_t i = 0; i < r.drive_state_count; ++i) {
      if (i > 0) drives += ' ';
      drives += named(r.drive_state[i], {"OFF", "TRANSITIONING", "ACTIVE"});
    }
    field("robotInfo.driveState", r.drive_state_count > 0 ? drives : "(none)");
    field("robotInfo.operationMode",
          r.has_operation_mode ? named(r.operation_mode, {"TEST_1", "TEST_2", "AUTOMATIC"}) : "(absent)");
    field("robotInfo.controlMode",
          r.has_control_mode
              ? named(r.control_mode, {"POSITION", "CARTESIAN_IMPEDANCE", "JOINT_IMPEDANCE", "NONE"})
              : "(absent)");
  } else {
    absent("robotInfo");
  }
  if (m.has_monitor_data) {
    const fri::MessageMonitorData& d = m.monitor_data;
    joint_values("monitorData.measuredJointPosition", d.has_measured_joint_position, d.measured_joint_position);
    joint_values("monitorData.measuredTorque", d.has_measured_torque, d.measured_torque);
    joint_values("monitorData.commandedJointPosition", d.has_commanded_joint_position, d.commanded_joint_position);
    joint_values("monitorData.commandedTorque", d.has_commanded_torque, d.commanded_torque);
    joint_values("monitorData.externalTorque", d.has_external_torque, d.external_torque);
    io_values("monitorData.readIORequest", d.read_io_request.data(), d.read_io_request_count);
    timestamp("monitorData.timestamp", d.has_timestamp, d.timestamp);
  } else {
    absent("monitorData");
  }
  if (m.has_connection_info) {
    const fri::ConnectionInfo& c = m.connection_info;
    field("connectionInfo.sessionState", session_state_name(c.session_state));
    field("connectionInfo.quality", named(c.quality, {"POOR", "FAIR", "GOOD", "EXCELLENT"}));
    field("connectionInfo.sendPeriod", c.has_send_period ? std::to_string(c.send_period) : "(absent)");
    field("connectionInfo.receiveMultiplier",
          c.has_receive_multiplier ? std::to_string(c.receive_multiplier) : "(absent)");
  } else {
    absent("connectionInfo");
  }
  if (m.has_ipo_data) {
    const fri::MessageIpoData& i = m.ipo_data;
    joint_values("ipoData.jointPosition", i.has_joint_position, i.joint_position);
    field("ipoData.clientCommandMode",
          i.has_client_command_mode ? named(i.client_command_mode, {"NONE", "POSITION", "WRENCH", "TORQUE"})
                                    : "(absent)");
    field("ipoData.overlayType",
          i.has_overlay_type ? named(i.overlay_type, {"NONE", "JOINT", "CARTESIAN"}) : "(absent)");
    field("ipoData.trackingPerformance",
          i.has_tracking_performance ? number(i.tracking_performance) : "(absent)");
  } else {
    absent("ipoData");
  }
  transformations("requestedTransformations", m.requested_transformations.data(), m.requested_transformations_count);
  end_of_message(m.has_end_of_message_data, m.end_of_message_data);
}

void print_iiwa_command(const fri::CommandMessage& m, std::size_t size) {
  field("message", "LBR iiwa Sunrise FRI FRICommandMessage, " + std::to_string(size) + " bytes");
  header(m.header);
  if (m.has_command_data) {
    const fri::MessageCommandData& d = m.command_data;
    joint_values("commandData.jointPosition", d.has_joint_position, d.joint_position);
    if (d.has_cartesian_wrench_feed_forward) {
      field("commandData.cartesianWrenchFeedForward",
            numbers(d.cartesian_wrench_feed_forward.element.data(), d.cartesian_wrench_feed_forward.element_count));
    } else {
      absent("commandData.cartesianWrenchFeedForward");
    }
    joint_values("commandData.jointTorque", d.has_joint_torque, d.joint_torque);
    transformations("commandData.commandedTransformations", d.commanded_transformations.data(),
                    d.commanded_transformations_count);
    io_values("commandData.writeIORequest", d.write_io_request.data(), d.write_io_request_count);
  } else {
    absent("commandData");
  }
  end_of_message(m.has_end_of_message_data, m.end_of_message_data);
}

// ---- printing: LWR4 -----------------------------------------------------------------------

template <std::size_t N>
std::string floats(const std::array<float, N>& v) {
  return numbers(v.data(), N);
}

void lwr4_header_and_krl(const lwr4::Header& h, const lwr4::KrlData& k) {
  field("header.sendSeqCount", std::to_string(h.send_sequence));
  field("header.reflSeqCount", std::to_string(h.reflected_sequence));
  field("header.packetSize", std::to_string(h.packet_size));
  field("header.datagramId", hex_u16(h.datagram_id));
  field("krl.realData", floats(k.real));
  std::string ints;
  for (std::size_t i = 0; i < k.integer.size(); ++i) {
    // Two appends, not `" " + std::to_string(...)`: GCC 12 at -O3 reports a false
    // -Wrestrict overlap in operator+(const char*, string&&), which -Werror turns fatal.
    if (i > 0) ints += ' ';
    ints += std::to_string(k.integer[i]);
  }
  field("krl.intData", ints);
  field("krl.boolData", hex_u16(k.boolean));
}

void print_lwr4_measurement(const lwr4::Measurement& m) {
  field("message", "LWR4 FRI 1.0 measurement (KRC -> remote), 916 bytes");
  lwr4_header_and_krl(m.header, m.krl);
  field("timestamp", number(m.timestamp));
  field("state", named(m.state, {"OFF", "MON", "CMD"}));
  field("quality", named(m.quality, {"UNACCEPTABLE", "BAD", "OK", "PERFECT"}));
  field("desiredMsrSampleTime", number(m.desired_measurement_period));
  field("desiredCmdSampleTime", number(m.desired_command_period));
  field("safetyLimits", number(m.safety_limits));
  field("statistics.answerRate", number(m.statistics.answer_rate));
  field("statistics.latency", number(m.statistics.latency));
  field("statistics.jitter", number(m.statistics.jitter));
  field("statistics.missRate", number(m.statistics.miss_rate));
  field("statistics.missCounter", std::to_string(m.statistics.miss_counter));
  field("power", hex_u16(m.power));
  field("control", named(m.control, {"OTHER", "POSITION", "CART_IMP", "JNT_IMP"}));
  field("error", hex_u16(m.error));
  field("warning", hex_u16(m.warning));
  field("temperature", floats(m.temperature));
  field("msrJntPos", floats(m.measured_joint_position));
  field("msrCartPos", floats(m.measured_cartesian_pose));
  field("cmdJntPos", floats(m.commanded_joint_position));
  field("cmdJntPosFriOffset", floats(m.commanded_joint_position_offset));
  field("cmdCartPos", floats(m.commanded_cartesian_pose));
  field("cmdCartPosFriOffset", floats(m.commanded_cartesian_pose_offset));
  field("msrJntTrq", floats(m.measured_joint_torque));
  field("estExtJntTrq", floats(m.estimated_external_joint_torque));
  field("estExtTcpFT (Fx Fy Fz Tz Ty Tx)", floats(m.estimated_external_tcp_wrench));
  const Eigen::Matrix<double, 6, 1> w = lwr4::tcp_wrench_in_xyz_order(m.estimated_external_tcp_wrench);
  field("estExtTcpFT reordered (Fx Fy Fz Tx Ty Tz)", numbers(w.data(), 6));
  static constexpr const char* kWireRows[6] = {"X", "Y", "Z", "RZ", "RY", "RX"};
  for (std::size_t r = 0; r < 6; ++r) {
    field(std::string("jacobian row ") + kWireRows[r], numbers(m.jacobian.data() + 7 * r, 7));
  }
  const Eigen::Matrix<double, 6, 7> j = lwr4::jacobian_in_xyz_order(m.jacobian);
  static constexpr const char* kRows[6] = {"X", "Y", "Z", "RX", "RY", "RZ"};
  for (int r = 0; r < 6; ++r) {
    const Eigen::Matrix<double, 1, 7> row = j.row(r);
    field(std::string("jacobian reordered row ") + kRows[r], numbers(row.data(), 7));
  }
  for (std::size_t r = 0; r < 7; ++r) {
    field("massMatrix row " + std::to_string(r + 1), numbers(m.mass_matrix.data() + 7 * r, 7));
  }
  field("gravity", floats(m.gravity));
}

std::string command_flag_names(std::uint32_t flags) {
  static constexpr std::pair<std::uint32_t, const char*> kNames[] = {
      {lwr4::command_flags::kJointPosition, "JNTPOS"},       {lwr4::command_flags::kJointTorque, "JNTTRQ"},
      {lwr4::command_flags::kJointStiffness, "JNTSTIFF"},    {lwr4::command_flags::kJointDamping, "JNTDAMP"},
      {lwr4::command_flags::kCartesianPose, "CARTPOS"},      {lwr4::command_flags::kTcpWrench, "TCPFT"},
      {lwr4::command_flags::kCartesianStiffness, "CARTSTIFF"}, {lwr4::command_flags::kCartesianDamping, "CARTDAMP"}};
  char text[16];
  std::snprintf(text, sizeof text, "0x%x", flags);
  std::string s = text;
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if ((flags & bit) != 0) s += std::string(" ") + name;
  }
  if ((flags & ~known) != 0) s += " +unknown bits";
  return s;
}

void print_lwr4_command(const lwr4::Command& c) {
  field("message", "LWR4 FRI 1.0 command (remote -> KRC), 376 bytes");
  lwr4_header_and_krl(c.header, c.krl);
  field("cmdFlags", command_flag_names(c.flags));
  field("jntPos", floats(c.joint_position));
  field("cartPos", floats(c.cartesian_pose));
  field("addJntTrq", floats(c.additional_joint_torque));
  field("addTcpFT (Fx Fy Fz Tz Ty Tx)", floats(c.additional_tcp_wrench));
  field("jntStiffness", floats(c.joint_stiffness));
  field("jntDamping", floats(c.joint_damping));
  field("cartStiffness", floats(c.cartesian_stiffness));
  field("cartDamping", floats(c.cartesian_damping));
}

// ---- commands ---------------------------------------------------------------------------

int decode(const std::string& arg) {
  const std::vector<Datagram> datagrams = read_input(arg);
  for (std::size_t i = 0; i < datagrams.size(); ++i) {
    const Datagram& d = datagrams[i];
    const Decoded decoded = detect(d);
    if (datagrams.size() > 1) std::printf("%s== %s ==\n", i > 0 ? "\n" : "", d.label.c_str());
    switch (decoded.kind) {
      case Kind::kIiwaMonitoring: print_iiwa_monitoring(*decoded.monitoring, d.bytes.size()); break;
      case Kind::kIiwaCommand: print_iiwa_command(*decoded.command, d.bytes.size()); break;
      case Kind::kLwr4Measurement: print_lwr4_measurement(*decoded.measurement); break;
      case Kind::kLwr4Command: print_lwr4_command(*decoded.lwr4_command); break;
    }
  }
  return 0;
}

int roundtrip(const std::string& arg) {
  const std::vector<Datagram> datagrams = read_input(arg);
  for (const Datagram& d : datagrams) {
    const Decoded decoded = detect(d);
    Bytes out(fri::kMaxDatagramSize);
    std::size_t size = 0;
    switch (decoded.kind) {
      case Kind::kIiwaMonitoring:
      case Kind::kIiwaCommand: {
        const fri::EncodeResult e = decoded.kind == Kind::kIiwaMonitoring
                                        ? fri::encode_monitoring(*decoded.monitoring, out.data(), out.size())
                                        : fri::encode_command(*decoded.command, out.data(), out.size());
        if (!e.ok()) fail(d.label + ": re-encoding failed: " + fri::to_string(e.status));
        size = e.size;
        break;
      }
      case Kind::kLwr4Measurement:
      case Kind::kLwr4Command: {
        const bool measurement = decoded.kind == Kind::kLwr4Measurement;
        const lwr4::CodecStatus s = measurement ? lwr4::encode_measurement(*decoded.measurement, out.data(), out.size())
                                                : lwr4::encode_command(*decoded.lwr4_command, out.data(), out.size());
        if (s != lwr4::CodecStatus::kOk) fail(d.label + ": re-encoding failed: " + lwr4::to_string(s));
        size = measurement ? lwr4::kMeasurementSize : lwr4::kCommandSize;
        break;
      }
    }
    out.resize(size);
    for (const std::uint8_t b : out) std::printf("%02x", static_cast<unsigned>(b));
    std::printf("\n");
    if (out != d.bytes) {
      std::fprintf(stderr, "concerto-fri: note: %s%sthe re-encoded datagram (%zu bytes) differs from the input (%zu bytes)\n",
                   d.label.c_str(), d.label.empty() ? "" : ": ", out.size(), d.bytes.size());
    }
  }
  return 0;
}

// The whole argument must be a number in [lo, hi].
template <typename T>
T parse_option(std::string_view name, std::string_view value, T lo, T hi) {
  T v{};
  const char* end = value.data() + value.size();
  const auto [ptr, ec] = std::from_chars(value.data(), end, v);
  if (ec != std::errc{} || ptr != end || !(v >= lo && v <= hi)) {
    fail(std::string(name) + " needs a number in [" + number(static_cast<double>(lo)) + ", " +
         number(static_cast<double>(hi)) + "], not '" + std::string(value) + "'");
  }
  return v;
}

int sim(const std::vector<std::string_view>& args) {
  if (args.empty()) fail("sim needs a robot: iiwa or lwr4");
  const std::string_view robot = args[0];
  if (robot != "iiwa" && robot != "lwr4") fail("unknown robot '" + std::string(robot) + "' (iiwa or lwr4)");
  const bool iiwa = robot == "iiwa";
  unsigned port = iiwa ? 30200 : lwr4::kDefaultPort;
  unsigned period_ms = 5;
  double seconds = 10.0;
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a != "--port" && a != "--period-ms" && a != "--seconds") fail("unknown sim option '" + std::string(a) + "'");
    if (i + 1 >= args.size()) fail(std::string(a) + " needs a value");
    const std::string_view v = args[++i];
    if (a == "--port") port = parse_option<unsigned>(a, v, 1, 65535);
    if (a == "--period-ms") period_ms = parse_option<unsigned>(a, v, 1, 1000);
    if (a == "--seconds") seconds = parse_option<double>(a, v, 1e-3, 3600.0);
  }
  const int total = std::max(1, static_cast<int>(std::lround(seconds * 1000.0 / period_ms)));
  std::printf("simulated %s controller: sending to 127.0.0.1:%u every %u ms, %d messages (%.3g s)\n",
              iiwa ? "Sunrise (iiwa)" : "KRC (LWR4)", port, period_ms, total, seconds);
  std::fflush(stdout);
  std::uint32_t violations = 0;
  if (iiwa) {
    fri::SimulatedSunriseConfig c;
    c.client_port = static_cast<std::uint16_t>(port);
    c.send_period_ms = period_ms;
    const int tenth = total / 10;
    c.messages_per_state = {tenth, tenth, tenth, total - 4 * tenth, tenth};
    c.start_position = {0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0};
    auto sunrise = std::make_unique<fri::SimulatedSunrise>();
    if (const fri::UdpStatus s = sunrise->open(c); s != fri::UdpStatus::kOk) {
      fail(std::string("cannot open the controller's socket: ") + fri::to_string(s));
    }
    std::printf("controller port: %u\n", static_cast<unsigned>(sunrise->port()));
    std::fflush(stdout);
    const fri::SimulatedSunriseReport r = sunrise->run();
    field("messages", std::to_string(r.messages));
    field("sent", std::to_string(r.sent));
    field("replies", std::to_string(r.replies));
    field("active replies", std::to_string(r.active_replies));
    field("missing replies", std::to_string(r.missing_replies));
    field("late replies", std::to_string(r.late_replies));
    field("max active delta (rad)", number(r.max_active_delta));
    field("final position (rad)", numbers(r.final_position.data(), r.final_position.size()));
    violations = r.violations();
    field("violations", std::to_string(violations));
    if (violations > 0) field("first violation", r.first_violation.data());
    field("observations", std::to_string(r.observations()));
    if (r.observations() > 0) field("first observation", r.first_observation.data());
  } else {
    lwr4::SimulatedKrcConfig c;
    c.client_port = static_cast<std::uint16_t>(port);
    c.send_period_ms = period_ms;
    c.max_messages = total;
    c.final_monitor_messages = total / 10;
    c.command_messages = std::max(0, total - c.final_monitor_messages - 3 * c.quality.ramp_step - 1);
    c.start_position = {0.0, 0.5, 0.0, -1.2, 0.0, 0.6, 0.0};
    auto krc = std::make_unique<lwr4::SimulatedKrc>();
    if (const fri::UdpStatus s = krc->open(c); s != fri::UdpStatus::kOk) {
      fail(std::string("cannot open the KRC's socket: ") + fri::to_string(s));
    }
    std::printf("controller port: %u\n", static_cast<unsigned>(krc->port()));
    std::fflush(stdout);
    const lwr4::SimulatedKrcReport r = krc->run();
    field("messages", std::to_string(r.messages));
    field("sent", std::to_string(r.sent));
    field("replies", std::to_string(r.replies));
    field("command mode messages", std::to_string(r.command_messages));
    field("command replies applied", std::to_string(r.command_replies));
    field("command mode entries", std::to_string(r.command_entries));
    field("command mode drops", std::to_string(r.command_drops));
    field("missing replies", std::to_string(r.missing_replies));
    field("late replies", std::to_string(r.late_replies));
    field("max command delta (rad)", number(r.max_command_delta));
    field("final position (rad)", numbers(r.final_position.data(), r.final_position.size()));
    violations = r.violations();
    field("violations", std::to_string(violations));
    if (violations > 0) field("first violation", r.first_violation.data());
    field("observations", std::to_string(r.observations()));
    if (r.observations() > 0) field("first observation", r.first_observation.data());
  }
  return violations > 0 ? kExitViolations : 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  for (const std::string_view a : args) {
    if (a == "--help" || a == "-h") {
      print_usage(stdout);
      return 0;
    }
  }
  if (args.empty()) {
    print_usage(stderr);
    return kExitError;
  }
  const std::string_view command = args[0];
  if (command == "decode" || command == "roundtrip") {
    if (args.size() != 2) fail(std::string(command) + " needs exactly one HEX or FILE argument");
    return command == "decode" ? decode(std::string(args[1])) : roundtrip(std::string(args[1]));
  }
  if (command == "sim") return sim({args.begin() + 1, args.end()});
  fail("unknown command '" + std::string(command) + "' (decode, roundtrip or sim)");
}
