// A live oracle for the Sunrise FRI codec: Debian's protoc (package protobuf-compiler), with
// tests/port/data/fri_oracle.proto written from ../shared/fri/WIRE.md, encodes and decodes
// thousands of seeded random monitoring and command messages both ways:
//  - ours -> protoc: our encoding, decoded by protoc to text format, read back by this
//    test's own text reader, equals the message we encoded, field for field;
//  - protoc -> ours: this test's text printing of the message, encoded by protoc, decodes
//    with our decoder to the same message, and our encoder writes protoc's bytes exactly.
// Each direction is one protoc run over a batch message (a repeated field of messages).
// Every field is compared (presence, counts, values; doubles bit for bit, NaN as NaN); a
// mismatch names the message, the field path and prints the message. Not RT.
#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "fri/iiwa_codec.hpp"
#include "support/run_tool.hpp"

namespace concerto::fri {
namespace {

using Bytes = std::vector<std::uint8_t>;

constexpr int kMessagesPerDirection = 2000;

// ---- Enum names as the oracle .proto spells them ------------------------------------------

template <typename Enum>
struct EnumNames;
#define CONCERTO_ENUM_NAMES(Enum, ...)                                        \
  template <>                                                                 \
  struct EnumNames<Enum> {                                                    \
    static constexpr const char* kNames[] = {__VA_ARGS__};                    \
    static constexpr int kCount = static_cast<int>(std::size(kNames));        \
  };
CONCERTO_ENUM_NAMES(SessionState, "IDLE", "MONITORING_WAIT", "MONITORING_READY", "COMMANDING_WAIT",
                    "COMMANDING_ACTIVE")
CONCERTO_ENUM_NAMES(ConnectionQuality, "POOR", "FAIR", "GOOD", "EXCELLENT")
CONCERTO_ENUM_NAMES(SafetyState, "SAFETY_NORMAL", "SAFETY_STOP_0", "SAFETY_STOP_1", "SAFETY_STOP_2")
CONCERTO_ENUM_NAMES(OperationMode, "OPERATION_TEST_1", "OPERATION_TEST_2", "OPERATION_AUTOMATIC")
CONCERTO_ENUM_NAMES(DriveState, "DRIVE_OFF", "DRIVE_TRANSITIONING", "DRIVE_ACTIVE")
CONCERTO_ENUM_NAMES(ControlMode, "CONTROL_POSITION", "CONTROL_CARTESIAN_IMPEDANCE", "CONTROL_JOINT_IMPEDANCE",
                    "CONTROL_NONE")
CONCERTO_ENUM_NAMES(ClientCommandMode, "COMMAND_NONE", "COMMAND_POSITION", "COMMAND_WRENCH", "COMMAND_TORQUE")
CONCERTO_ENUM_NAMES(OverlayType, "OVERLAY_NONE", "OVERLAY_JOINT", "OVERLAY_CARTESIAN")
CONCERTO_ENUM_NAMES(IOType, "IO_BOOLEAN", "IO_DIGITAL", "IO_ANALOG")
CONCERTO_ENUM_NAMES(IODirection, "IO_INPUT", "IO_OUTPUT")
#undef CONCERTO_ENUM_NAMES

template <typename Enum>
std::string enum_name(Enum value) {
  const int i = static_cast<int>(value);
  return i >= 0 && i < EnumNames<Enum>::kCount ? EnumNames<Enum>::kNames[i] : std::to_string(i);
}

// ---- Seeded random messages ---------------------------------------------------------------

class Random {
 public:
  explicit Random(std::uint64_t seed) : rng_(seed) {}
  bool chance(double p) { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < p; }
  std::size_t count(std::size_t max) { return std::uniform_int_distribution<std::size_t>(0, max)(rng_); }
  std::uint32_t u32() {
    // Small values (1-byte varints) as often as wide ones: both lengths matter on the wire.
    return chance(0.3) ? static_cast<std::uint32_t>(count(200)) : static_cast<std::uint32_t>(rng_());
  }
  std::uint64_t u64() { return chance(0.3) ? count(300) : rng_(); }
  std::int32_t i32() { return static_cast<std::int32_t>(u32()); }  // negative half the time
  template <typename Enum>
  Enum enumerator() {
    return static_cast<Enum>(count(static_cast<std::size_t>(EnumNames<Enum>::kCount - 1)));
  }
  // Ordinary values, every bit pattern, and the special ones (NaN only as the canonical
  // quiet NaN text format can name).
  double real() {
    constexpr double kSpecial[] = {0.0, -0.0, std::numeric_limits<double>::infinity(),
                                   -std::numeric_limits<double>::infinity(), std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(), std::numeric_limits<double>::quiet_NaN()};
    if (chance(0.1)) return kSpecial[count(std::size(kSpecial) - 1)];
    if (chance(0.3)) {
      const double bits = std::bit_cast<double>(rng_());
      return std::isnan(bits) ? 1.5 : bits;
    }
    return std::uniform_real_distribution<double>(-4.0, 4.0)(rng_);
  }
  BoundedName name() {
    // Printable ASCII with the characters text format escapes, up to the 64-byte capacity.
    static constexpr char kAlphabet[] = "abcXYZ019 _.-\"\\'\t\n";
    BoundedName n;
    n.length = chance(0.1) ? kMaxNameLength : count(12);
    for (std::size_t i = 0; i < n.length; ++i) n.chars[i] = kAlphabet[count(sizeof kAlphabet - 2)];
    return n;
  }

 private:
  std::mt19937_64 rng_;
};

void fill(Random& r, JointValues& v) {
  for (double& x : v) x = r.real();
}

TimeStamp random_stamp(Random& r) { return {r.u32(), r.u32()}; }

Transformation random_transformation(Random& r) {
  Transformation t;
  t.name = r.name();
  t.matrix_count = r.chance(0.5) ? kTransformationMatrixCapacity : r.count(kTransformationMatrixCapacity);
  for (std::size_t i = 0; i < t.matrix_count; ++i) t.matrix[i] = r.real();
  t.has_timestamp = r.chance(0.5);
  if (t.has_timestamp) t.timestamp = random_stamp(r);
  return t;
}

FriIOValue random_io(Random& r) {
  FriIOValue io;
  io.name = r.name();
  io.type = r.enumerator<IOType>();
  io.direction = r.enumerator<IODirection>();
  io.has_digital_value = r.chance(0.5);
  if (io.has_digital_value) io.digital_value = r.u64();
  io.has_analog_value = r.chance(0.5);
  if (io.has_analog_value) io.analog_value = r.real();
  return io;
}

MessageEndOf random_end(Random& r) {
  MessageEndOf e;
  e.has_message_length = r.chance(0.5);
  if (e.has_message_length) e.message_length = r.i32();
  e.has_message_checksum = r.chance(0.5);
  if (e.has_message_checksum) {
    e.message_checksum.has_crc32 = r.chance(0.7);
    if (e.message_checksum.has_crc32) e.message_checksum.crc32 = r.i32();
  }
  return e;
}

MonitoringMessage random_monitoring(Random& r) {
  MonitoringMessage m;
  m.header = {kMonitoringMessageId, r.u32(), r.u32()};
  m.has_robot_info = r.chance(0.8);
  if (m.has_robot_info) {
    RobotInfo& i = m.robot_info;
    i.has_number_of_joints = r.chance(0.7);
    i.number_of_joints = 7;  // any other count is rejected by design
    i.has_safety_state = r.chance(0.7);
    if (i.has_safety_state) i.safety_state = r.enumerator<SafetyState>();
    i.drive_state_count = r.chance(0.6) ? kIiwaJointCount : r.count(kIiwaJointCount);
    for (std::size_t k = 0; k < i.drive_state_count; ++k) i.drive_state[k] = r.enumerator<DriveState>();
    i.has_operation_mode = r.chance(0.7);
    if (i.has_operation_mode) i.operation_mode = r.enumerator<OperationMode>();
    i.has_control_mode = r.chance(0.7);
    if (i.has_control_mode) i.control_mode = r.enumerator<ControlMode>();
  }
  m.has_monitor_data = r.chance(0.8);
  if (m.has_monitor_data) {
    MessageMonitorData& d = m.monitor_data;
    if ((d.has_measured_joint_position = r.chance(0.8))) fill(r, d.measured_joint_position);
    if ((d.has_measured_torque = r.chance(0.7))) fill(r, d.measured_torque);
    if ((d.has_commanded_joint_position = r.chance(0.7))) fill(r, d.commanded_joint_position);
    if ((d.has_commanded_torque = r.chance(0.7))) fill(r, d.commanded_torque);
    if ((d.has_external_torque = r.chance(0.7))) fill(r, d.external_torque);
    d.read_io_request_count = r.chance(0.7) ? 0 : r.count(kMaxIOValues);
    for (std::size_t i = 0; i < d.read_io_request_count; ++i) d.read_io_request[i] = random_io(r);
    if ((d.has_timestamp = r.chance(0.8))) d.timestamp = random_stamp(r);
  }
  m.has_connection_info = r.chance(0.9);
  if (m.has_connection_info) {
    ConnectionInfo& c = m.connection_info;
    c.session_state = r.enumerator<SessionState>();
    c.quality = r.enumerator<ConnectionQuality>();
    if ((c.has_send_period = r.chance(0.8))) c.send_period = r.u32();
    if ((c.has_receive_multiplier = r.chance(0.8))) c.receive_multiplier = r.u32();
  }
  m.has_ipo_data = r.chance(0.6);
  if (m.has_ipo_data) {
    MessageIpoData& p = m.ipo_data;
    if ((p.has_joint_position = r.chance(0.8))) fill(r, p.joint_position);
    if ((p.has_client_command_mode = r.chance(0.7))) p.client_command_mode = r.enumerator<ClientCommandMode>();
    if ((p.has_overlay_type = r.chance(0.7))) p.overlay_type = r.enumerator<OverlayType>();
    if ((p.has_tracking_performance = r.chance(0.5))) p.tracking_performance = r.real();
  }
  m.requested_transformations_count = r.chance(0.7) ? 0 : r.count(kMaxTransformations);
  for (std::size_t i = 0; i < m.requested_transformations_count; ++i) {
    m.requested_transformations[i] = random_transformation(r);
  }
  if ((m.has_end_of_message_data = r.chance(0.3))) m.end_of_message_data = random_end(r);
  return m;
}

CommandMessage random_command(Random& r) {
  CommandMessage c;
  c.header = {kCommandMessageId, r.u32(), r.u32()};
  c.has_command_data = r.chance(0.9);
  if (c.has_command_data) {
    MessageCommandData& d = c.command_data;
    if ((d.has_joint_position = r.chance(0.9))) fill(r, d.joint_position);
    d.has_cartesian_wrench_feed_forward = r.chance(0.4);
    if (d.has_cartesian_wrench_feed_forward) {
      CartesianVector& w = d.cartesian_wrench_feed_forward;
      w.element_count = r.chance(0.6) ? kCartesianVectorCapacity : r.count(kCartesianVectorCapacity);
      for (std::size_t i = 0; i < w.element_count; ++i) w.element[i] = r.real();
    }
    if ((d.has_joint_torque = r.chance(0.4))) fill(r, d.joint_torque);
    d.commanded_transformations_count = r.chance(0.7) ? 0 : r.count(kMaxTransformations);
    for (std::size_t i = 0; i < d.commanded_transformations_count; ++i) {
      d.commanded_transformations[i] = random_transformation(r);
    }
    d.write_io_request_count = r.chance(0.7) ? 0 : r.count(kMaxIOValues);
    for (std::size_t i = 0; i < d.write_io_request_count; ++i) d.write_io_request[i] = random_io(r);
  }
  if ((c.has_end_of_message_data = r.chance(0.3))) c.end_of_message_data = random_end(r);
  return c;
}

Bytes encoded(const MonitoringMessage& m, EncodeStatus& status) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode_monitoring(m, out.data(), out.size());
  status = r.status;
  out.resize(r.size);
  return out;
}

Bytes encoded(const CommandMessage& c, EncodeStatus& status) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode_command(c, out.data(), out.size());
  status = r.status;
  out.resize(r.size);
  return out;
}

// A random message that fits one datagram (the decoder refuses more than 1500 bytes).
template <typename Message>
Message random_fitting(Random& r, Message (*make)(Random&)) {
  for (;;) {
    Message m = make(r);
    EncodeStatus status{};
    (void)encoded(m, status);
    if (status == EncodeStatus::kOk) return m;
  }
}

// ---- Text format: printing (the input protoc encodes) ------------------------------------

class TextPrinter {
 public:
  void scalar(const char* name, const std::string& value) { out_ << name << ": " << value << "\n"; }
  void u64(const char* name, std::uint64_t v) { scalar(name, std::to_string(v)); }
  void i64(const char* name, std::int64_t v) { scalar(name, std::to_string(v)); }
  void real(const char* name, double v) {
    if (std::isnan(v)) return scalar(name, "nan");
    if (std::isinf(v)) return scalar(name, v > 0 ? "inf" : "-inf");
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g", v);  // 17 digits: the exact double back
    scalar(name, buffer);
  }
  template <typename Enum>
  void enumerator(const char* name, Enum v) {
    scalar(name, enum_name(v));
  }
  void string(const char* name, const BoundedName& n) {
    std::string quoted = "\"";
    for (std::size_t i = 0; i < n.length; ++i) {
      char octal[8];
      std::snprintf(octal, sizeof octal, "\\%03o", static_cast<unsigned>(static_cast<unsigned char>(n.chars[i])));
      quoted += octal;
    }
    scalar(name, quoted + "\"");
  }
  template <typename Body>
  void message(const char* name, const Body& body) {
    out_ << name << " {\n";
    body();
    out_ << "}\n";
  }
  [[nodiscard]] std::string text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

void print(TextPrinter& p, const char* name, const JointValues& v) {
  p.message(name, [&] {
    for (double x : v) p.real("value", x);
  });
}

void print(TextPrinter& p, const char* name, const TimeStamp& t) {
  p.message(name, [&] {
    p.u64("sec", t.sec);
    p.u64("nanosec", t.nanosec);
  });
}

void print(TextPrinter& p, const char* name, const Transformation& t) {
  p.message(name, [&] {
    p.string("name", t.name);
    for (std::size_t i = 0; i < t.matrix_count; ++i) p.real("matrix", t.matrix[i]);
    if (t.has_timestamp) print(p, "timestamp", t.timestamp);
  });
}

void print(TextPrinter& p, const char* name, const FriIOValue& io) {
  p.message(name, [&] {
    p.string("name", io.name);
    p.enumerator("type", io.type);
    p.enumerator("direction", io.direction);
    if (io.has_digital_value) p.u64("digitalValue", io.digital_value);
    if (io.has_analog_value) p.real("analogValue", io.analog_value);
  });
}

void print(TextPrinter& p, const char* name, const MessageHeader& h) {
  p.message(name, [&] {
    p.u64("messageIdentifier", h.message_identifier);
    p.u64("sequenceCounter", h.sequence_counter);
    p.u64("reflectedSequenceCounter", h.reflected_sequence_counter);
  });
}

void print(TextPrinter& p, const char* name, const MessageEndOf& e) {
  p.message(name, [&] {
    if (e.has_message_length) p.i64("messageLength", e.message_length);
    if (e.has_message_checksum) {
      p.message("messageChecksum", [&] {
        if (e.message_checksum.has_crc32) p.i64("crc32", e.message_checksum.crc32);
      });
    }
  });
}

void print(TextPrinter& p, const MonitoringMessage& m) {
  print(p, "header", m.header);
  if (m.has_robot_info) {
    const RobotInfo& i = m.robot_info;
    p.message("robotInfo", [&] {
      if (i.has_number_of_joints) p.i64("numberOfJoints", i.number_of_joints);
      if (i.has_safety_state) p.enumerator("safetyState", i.safety_state);
      for (std::size_t k = 0; k < i.drive_state_count; ++k) p.enumerator("driveState", i.drive_state[k]);
      if (i.has_operation_mode) p.enumerator("operationMode", i.operation_mode);
      if (i.has_control_mode) p.enumerator("controlMode", i.control_mode);
    });
  }
  if (m.has_monitor_data) {
    const MessageMonitorData& d = m.monitor_data;
    p.message("monitorData", [&] {
      if (d.has_measured_joint_position) print(p, "measuredJointPosition", d.measured_joint_position);
      if (d.has_measured_torque) print(p, "measuredTorque", d.measured_torque);
      if (d.has_commanded_joint_position) print(p, "commandedJointPosition", d.commanded_joint_position);
      if (d.has_commanded_torque) print(p, "commandedTorque", d.commanded_torque);
      if (d.has_external_torque) print(p, "externalTorque", d.external_torque);
      for (std::size_t i = 0; i < d.read_io_request_count; ++i) print(p, "readIORequest", d.read_io_request[i]);
      if (d.has_timestamp) print(p, "timestamp", d.timestamp);
    });
  }
  if (m.has_connection_info) {
    const ConnectionInfo& c = m.connection_info;
    p.message("connectionInfo", [&] {
      p.enumerator("sessionState", c.session_state);
      p.enumerator("quality", c.quality);
      if (c.has_send_period) p.u64("sendPeriod", c.send_period);
      if (c.has_receive_multiplier) p.u64("receiveMultiplier", c.receive_multiplier);
    });
  }
  if (m.has_ipo_data) {
    const MessageIpoData& d = m.ipo_data;
    p.message("ipoData", [&] {
      if (d.has_joint_position) print(p, "jointPosition", d.joint_position);
      if (d.has_client_command_mode) p.enumerator("clientCommandMode", d.client_command_mode);
      if (d.has_overlay_type) p.enumerator("overlayType", d.overlay_type);
      if (d.has_tracking_performance) p.real("trackingPerformance", d.tracking_performance);
    });
  }
  for (std::size_t i = 0; i < m.requested_transformations_count; ++i) {
    print(p, "requestedTransformations", m.requested_transformations[i]);
  }
  if (m.has_end_of_message_data) print(p, "endOfMessageData", m.end_of_message_data);
}

void print(TextPrinter& p, const CommandMessage& c) {
  print(p, "header", c.header);
  if (c.has_command_data) {
    const MessageCommandData& d = c.command_data;
    p.message("commandData", [&] {
      if (d.has_joint_position) print(p, "jointPosition", d.joint_position);
      if (d.has_cartesian_wrench_feed_forward) {
        p.message("cartesianWrenchFeedForward", [&] {
          for (std::size_t i = 0; i < d.cartesian_wrench_feed_forward.element_count; ++i) {
            p.real("element", d.cartesian_wrench_feed_forward.element[i]);
          }
        });
      }
      if (d.has_joint_torque) print(p, "jointTorque", d.joint_torque);
      for (std::size_t i = 0; i < d.commanded_transformations_count; ++i) {
        print(p, "commandedTransformations", d.commanded_transformations[i]);
      }
      for (std::size_t i = 0; i < d.write_io_request_count; ++i) print(p, "writeIORequest", d.write_io_request[i]);
    });
  }
  if (c.has_end_of_message_data) print(p, "endOfMessageData", c.end_of_message_data);
}

template <typename Message>
std::string text_of(const Message& m) {
  TextPrinter p;
  print(p, m);
  return p.text();
}

// ---- Text format: reading (what protoc decodes to) ----------------------------------------

struct TextNode {
  std::string name;
  std::string scalar;  // the token after ':' (strings unescaped), empty for a message
  bool is_message = false;
  std::vector<TextNode> children;
};

class TextParser {
 public:
  explicit TextParser(const std::string& text) : text_(text) {}

  // Fields up to the end of the text or a closing brace; errors go to error_.
  bool parse_fields(std::vector<TextNode>& fields, bool nested) {
    for (;;) {
      skip_space();
      if (at_end()) return !nested || fail("missing '}'");
      if (text_[pos_] == '}') {
        if (!nested) return fail("unbalanced '}'");
        ++pos_;
        return true;
      }
      TextNode node;
      node.name = word();
      if (node.name.empty()) return fail("expected a field name");
      skip_space();
      if (!at_end() && text_[pos_] == ':') {
        ++pos_;
        skip_space();
        if (!at_end() && text_[pos_] == '"') {
          if (!quoted(node.scalar)) return false;
        } else {
          node.scalar = word();
          if (node.scalar.empty()) return fail("expected a value after " + node.name);
        }
      } else if (!at_end() && text_[pos_] == '{') {
        ++pos_;
        node.is_message = true;
        if (!parse_fields(node.children, true)) return false;
      } else {
        return fail("expected ':' or '{' after " + node.name);
      }
      fields.push_back(std::move(node));
    }
  }
  [[nodiscard]] const std::string& error() const { return error_; }

 private:
  bool at_end() const { return pos_ >= text_.size(); }
  void skip_space() {
    while (!at_end() && std::isspace(static_cast<unsigned char>(text_[pos_]))) ++pos_;
  }
  std::string word() {
    const std::size_t start = pos_;
    while (!at_end() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_' ||
                         text_[pos_] == '.' || text_[pos_] == '-' || text_[pos_] == '+')) {
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }
  bool quoted(std::string& out) {
    ++pos_;  // the opening quote
    while (!at_end() && text_[pos_] != '"') {
      char c = text_[pos_++];
      if (c == '\\') {
        if (at_end()) return fail("escape at the end");
        c = text_[pos_++];
        switch (c) {
          case 'n': out += '\n'; break;
          case 'r': out += '\r'; break;
          case 't': out += '\t'; break;
          case '"': out += '"'; break;
          case '\'': out += '\''; break;
          case '\\': out += '\\'; break;
          default:
            if (c >= '0' && c <= '7') {
              int value = c - '0';
              for (int i = 0; i < 2 && !at_end() && text_[pos_] >= '0' && text_[pos_] <= '7'; ++i) {
                value = value * 8 + (text_[pos_++] - '0');
              }
              out += static_cast<char>(value);
            } else if (c == 'x') {
              int value = 0;
              for (int i = 0; i < 2 && !at_end() && std::isxdigit(static_cast<unsigned char>(text_[pos_])); ++i) {
                value = value * 16 + std::stoi(std::string(1, text_[pos_++]), nullptr, 16);
              }
              out += static_cast<char>(value);
            } else {
              return fail(std::string("unknown escape \\") + c);
            }
        }
      } else {
        out += c;
      }
    }
    if (at_end()) return fail("unterminated string");
    ++pos_;
    return true;
  }
  bool fail(const std::string& what) {
    error_ = what + " at offset " + std::to_string(pos_);
    return false;
  }

  const std::string& text_;
  std::size_t pos_ = 0;
  std::string error_;
};

// Reads the fields of one text-format message into a struct, by name; every field the
// struct does not know (an unknown name, or a number protoc prints for a field number the
// .proto lacks) and every value that does not parse is an error with its path.
class FieldReader {
 public:
  FieldReader(const std::vector<TextNode>& fields, std::string path, std::vector<std::string>& errors)
      : fields_(fields), used_(fields.size(), false), path_(std::move(path)), errors_(errors) {}
  FieldReader(const FieldReader&) = delete;
  FieldReader& operator=(const FieldReader&) = delete;
  ~FieldReader() {
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (!used_[i]) errors_.push_back(path_ + "." + fields_[i].name + ": a field the message does not have");
    }
  }

  std::vector<const TextNode*> all(const char* name, bool message) {
    std::vector<const TextNode*> found;
    for (std::size_t i = 0; i < fields_.size(); ++i) {
      if (fields_[i].name != name) continue;
      used_[i] = true;
      if (fields_[i].is_message != message) {
        errors_.push_back(path_ + "." + name + (message ? ": a scalar, expected a message" : ": a message"));
      } else {
        found.push_back(&fields_[i]);
      }
    }
    return found;
  }
  // An optional or required singular field: at most one occurrence (protoc prints one).
  const TextNode* one(const char* name, bool message) {
    const std::vector<const TextNode*> found = all(name, message);
    if (found.size() > 1) errors_.push_back(path_ + "." + name + ": more than once");
    return found.empty() ? nullptr : found.front();
  }
  std::string path(const char* name) const { return path_ + "." + name; }
  std::vector<std::string>& errors() { return errors_; }

  template <typename Unsigned>
  bool unsigned_value(const char* name, Unsigned& value) {
    const TextNode* n = one(name, false);
    if (n == nullptr) return false;
    value = static_cast<Unsigned>(parse_integer(n->scalar, name));
    return true;
  }
  bool int32_value(const char* name, std::int32_t& value) {
    const TextNode* n = one(name, false);
    if (n == nullptr) return false;
    value = static_cast<std::int32_t>(parse_integer(n->scalar, name));
    return true;
  }
  bool real_value(const char* name, double& value) {
    const TextNode* n = one(name, false);
    if (n == nullptr) return false;
    value = parse_real(n->scalar, name);
    return true;
  }
  template <typename Enum>
  bool enum_value(const char* name, Enum& value) {
    const TextNode* n = one(name, false);
    if (n == nullptr) return false;
    value = parse_enum<Enum>(n->scalar, name);
    return true;
  }
  bool name_value(const char* name, BoundedName& value) {
    const TextNode* n = one(name, false);
    if (n == nullptr) return false;
    if (n->scalar.size() > kMaxNameLength) errors_.push_back(path(name) + ": longer than 64 bytes");
    value.length = std::min(n->scalar.size(), kMaxNameLength);
    for (std::size_t i = 0; i < value.length; ++i) value.chars[i] = n->scalar[i];
    return true;
  }
  double parse_real(const std::string& token, const char* name) {
    if (token == "nan" || token == "-nan") return std::numeric_limits<double>::quiet_NaN();
    if (token == "inf" || token == "infinity") return std::numeric_limits<double>::infinity();
    if (token == "-inf" || token == "-infinity") return -std::numeric_limits<double>::infinity();
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end == token.c_str() || *end != '\0') errors_.push_back(path(name) + ": not a double: " + token);
    return v;
  }
  template <typename Enum>
  Enum parse_enum(const std::string& token, const char* name) {
    for (int i = 0; i < EnumNames<Enum>::kCount; ++i) {
      if (token == EnumNames<Enum>::kNames[i]) return static_cast<Enum>(i);
    }
    errors_.push_back(path(name) + ": not an enumerator name: " + token);
    return static_cast<Enum>(0);
  }

 private:
  std::int64_t parse_integer(const std::string& token, const char* name) {
    char* end = nullptr;
    const bool negative = !token.empty() && token[0] == '-';
    const std::int64_t v = negative ? std::strtoll(token.c_str(), &end, 10)
                                    : static_cast<std::int64_t>(std::strtoull(token.c_str(), &end, 10));
    if (end == token.c_str() || *end != '\0') errors_.push_back(path(name) + ": not an integer: " + token);
    return v;
  }

  const std::vector<TextNode>& fields_;
  std::vector<bool> used_;
  std::string path_;
  std::vector<std::string>& errors_;
};

bool read(FieldReader& parent, const char* name, JointValues& v) {
  const TextNode* n = parent.one(name, true);
  if (n == nullptr) return false;
  FieldReader r(n->children, parent.path(name), parent.errors());
  const std::vector<const TextNode*> values = r.all("value", false);
  if (values.size() != kIiwaJointCount) {
    parent.errors().push_back(parent.path(name) + ": " + std::to_string(values.size()) + " values, not 7");
  }
  for (std::size_t k = 0; k < std::min(values.size(), kIiwaJointCount); ++k) {
    v[k] = r.parse_real(values[k]->scalar, "value");
  }
  return true;
}

bool read(FieldReader& parent, const char* name, TimeStamp& t) {
  const TextNode* n = parent.one(name, true);
  if (n == nullptr) return false;
  FieldReader r(n->children, parent.path(name), parent.errors());
  if (!r.unsigned_value("sec", t.sec)) r.errors().push_back(r.path("sec") + ": required, absent");
  if (!r.unsigned_value("nanosec", t.nanosec)) r.errors().push_back(r.path("nanosec") + ": required, absent");
  return true;
}

template <std::size_t Capacity>
void read_reals(FieldReader& r, const char* name, std::array<double, Capacity>& values, std::size_t& count) {
  const std::vector<const TextNode*> found = r.all(name, false);
  if (found.size() > Capacity) r.errors().push_back(r.path(name) + ": more than the capacity");
  count = std::min(found.size(), Capacity);
  for (std::size_t i = 0; i < count; ++i) values[i] = r.parse_real(found[i]->scalar, name);
}

void read_contents(FieldReader& r, Transformation& t) {
  if (!r.name_value("name", t.name)) r.errors().push_back(r.path("name") + ": required, absent");
  read_reals(r, "matrix", t.matrix, t.matrix_count);
  t.has_timestamp = read(r, "timestamp", t.timestamp);
}

void read_contents(FieldReader& r, FriIOValue& io) {
  if (!r.name_value("name", io.name)) r.errors().push_back(r.path("name") + ": required, absent");
  if (!r.enum_value("type", io.type)) r.errors().push_back(r.path("type") + ": required, absent");
  if (!r.enum_value("direction", io.direction)) r.errors().push_back(r.path("direction") + ": required, absent");
  io.has_digital_value = r.unsigned_value("digitalValue", io.digital_value);
  io.has_analog_value = r.real_value("analogValue", io.analog_value);
}

template <typename Value, std::size_t Capacity>
void read_repeated(FieldReader& parent, const char* name, std::array<Value, Capacity>& values, std::size_t& count) {
  const std::vector<const TextNode*> found = parent.all(name, true);
  if (found.size() > Capacity) parent.errors().push_back(parent.path(name) + ": more than the capacity");
  count = std::min(found.size(), Capacity);
  for (std::size_t i = 0; i < count; ++i) {
    FieldReader r(found[i]->children, parent.path(name) + "[" + std::to_string(i) + "]", parent.errors());
    read_contents(r, values[i]);
  }
}

void read_header(FieldReader& parent, MessageHeader& h) {
  const TextNode* n = parent.one("header", true);
  if (n == nullptr) return parent.errors().push_back(parent.path("header") + ": required, absent");
  FieldReader r(n->children, parent.path("header"), parent.errors());
  if (!r.unsigned_value("messageIdentifier", h.message_identifier)) r.errors().push_back("messageIdentifier absent");
  if (!r.unsigned_value("sequenceCounter", h.sequence_counter)) r.errors().push_back("sequenceCounter absent");
  if (!r.unsigned_value("reflectedSequenceCounter", h.reflected_sequence_counter)) {
    r.errors().push_back("reflectedSequenceCounter absent");
  }
}

bool read(FieldReader& parent, const char* name, MessageEndOf& e) {
  const TextNode* n = parent.one(name, true);
  if (n == nullptr) return false;
  FieldReader r(n->children, parent.path(name), parent.errors());
  e.has_message_length = r.int32_value("messageLength", e.message_length);
  const TextNode* checksum = r.one("messageChecksum", true);
  e.has_message_checksum = checksum != nullptr;
  if (checksum != nullptr) {
    FieldReader c(checksum->children, r.path("messageChecksum"), r.errors());
    e.message_checksum.has_crc32 = c.int32_value("crc32", e.message_checksum.crc32);
  }
  return true;
}

void read_message(FieldReader& r, MonitoringMessage& m) {
  read_header(r, m.header);
  if (const TextNode* n = r.one("robotInfo", true)) {
    m.has_robot_info = true;
    RobotInfo& i = m.robot_info;
    FieldReader ri(n->children, r.path("robotInfo"), r.errors());
    i.has_number_of_joints = ri.int32_value("numberOfJoints", i.number_of_joints);
    i.has_safety_state = ri.enum_value("safetyState", i.safety_state);
    const std::vector<const TextNode*> drives = ri.all("driveState", false);
    if (drives.size() > kIiwaJointCount) ri.errors().push_back(ri.path("driveState") + ": more than 7");
    i.drive_state_count = std::min(drives.size(), kIiwaJointCount);
    for (std::size_t k = 0; k < i.drive_state_count; ++k) {
      i.drive_state[k] = ri.parse_enum<DriveState>(drives[k]->scalar, "driveState");
    }
    i.has_operation_mode = ri.enum_value("operationMode", i.operation_mode);
    i.has_control_mode = ri.enum_value("controlMode", i.control_mode);
  }
  if (const TextNode* n = r.one("monitorData", true)) {
    m.has_monitor_data = true;
    MessageMonitorData& d = m.monitor_data;
    FieldReader md(n->children, r.path("monitorData"), r.errors());
    d.has_measured_joint_position = read(md, "measuredJointPosition", d.measured_joint_position);
    d.has_measured_torque = read(md, "measuredTorque", d.measured_torque);
    d.has_commanded_joint_position = read(md, "commandedJointPosition", d.commanded_joint_position);
    d.has_commanded_torque = read(md, "commandedTorque", d.commanded_torque);
    d.has_external_torque = read(md, "externalTorque", d.external_torque);
    read_repeated(md, "readIORequest", d.read_io_request, d.read_io_request_count);
    d.has_timestamp = read(md, "timestamp", d.timestamp);
  }
  if (const TextNode* n = r.one("connectionInfo", true)) {
    m.has_connection_info = true;
    ConnectionInfo& c = m.connection_info;
    FieldReader ci(n->children, r.path("connectionInfo"), r.errors());
    if (!ci.enum_value("sessionState", c.session_state)) ci.errors().push_back("sessionState absent");
    if (!ci.enum_value("quality", c.quality)) ci.errors().push_back("quality absent");
    c.has_send_period = ci.unsigned_value("sendPeriod", c.send_period);
    c.has_receive_multiplier = ci.unsigned_value("receiveMultiplier", c.receive_multiplier);
  }
  if (const TextNode* n = r.one("ipoData", true)) {
    m.has_ipo_data = true;
    MessageIpoData& d = m.ipo_data;
    FieldReader ip(n->children, r.path("ipoData"), r.errors());
    d.has_joint_position = read(ip, "jointPosition", d.joint_position);
    d.has_client_command_mode = ip.enum_value("clientCommandMode", d.client_command_mode);
    d.has_overlay_type = ip.enum_value("overlayType", d.overlay_type);
    d.has_tracking_performance = ip.real_value("trackingPerformance", d.tracking_performance);
  }
  read_repeated(r, "requestedTransformations", m.requested_transformations, m.requested_transformations_count);
  m.has_end_of_message_data = read(r, "endOfMessageData", m.end_of_message_data);
}

void read_message(FieldReader& r, CommandMessage& c) {
  read_header(r, c.header);
  if (const TextNode* n = r.one("commandData", true)) {
    c.has_command_data = true;
    MessageCommandData& d = c.command_data;
    FieldReader cd(n->children, r.path("commandData"), r.errors());
    d.has_joint_position = read(cd, "jointPosition", d.joint_position);
    if (const TextNode* w = cd.one("cartesianWrenchFeedForward", true)) {
      d.has_cartesian_wrench_feed_forward = true;
      FieldReader wr(w->children, cd.path("cartesianWrenchFeedForward"), cd.errors());
      read_reals(wr, "element", d.cartesian_wrench_feed_forward.element, d.cartesian_wrench_feed_forward.element_count);
    }
    d.has_joint_torque = read(cd, "jointTorque", d.joint_torque);
    read_repeated(cd, "commandedTransformations", d.commanded_transformations, d.commanded_transformations_count);
    read_repeated(cd, "writeIORequest", d.write_io_request, d.write_io_request_count);
  }
  c.has_end_of_message_data = read(r, "endOfMessageData", c.end_of_message_data);
}

// A batch's text: one "message { ... }" per message.
template <typename Message>
std::vector<Message> read_batch(const std::string& text, std::vector<std::string>& errors) {
  std::vector<TextNode> top;
  TextParser parser(text);
  if (!parser.parse_fields(top, false)) {
    errors.push_back("text format: " + parser.error());
    return {};
  }
  std::vector<Message> messages(top.size());
  for (std::size_t i = 0; i < top.size(); ++i) {
    if (top[i].name != "message" || !top[i].is_message) errors.push_back("batch: unexpected " + top[i].name);
    FieldReader r(top[i].children, "message[" + std::to_string(i) + "]", errors);
    read_message(r, messages[i]);
  }
  return messages;
}

// ---- Field-by-field comparison -----------------------------------------------------------

class Diff {
 public:
  template <typename T>
  void same(const std::string& path, const T& expected, const T& actual) {
    if (expected != actual) add(path, printed(expected), printed(actual));
  }
  void same_real(const std::string& path, double expected, double actual) {
    const bool equal = (std::isnan(expected) && std::isnan(actual)) ||
                       std::bit_cast<std::uint64_t>(expected) == std::bit_cast<std::uint64_t>(actual);
    if (!equal) {
      char e[40];
      char a[40];
      std::snprintf(e, sizeof e, "%.17g", expected);
      std::snprintf(a, sizeof a, "%.17g", actual);
      add(path, e, a);
    }
  }
  void same_name(const std::string& path, const BoundedName& expected, const BoundedName& actual) {
    if (expected.view() != actual.view()) add(path, std::string(expected.view()), std::string(actual.view()));
  }
  [[nodiscard]] bool empty() const { return report_.empty(); }
  template <typename T>
  static std::string printed(const T& value) {
    if constexpr (std::is_enum_v<T>) {
      return enum_name(value);
    } else if constexpr (std::is_same_v<T, bool>) {
      return value ? "true" : "false";
    } else {
      return std::to_string(value);
    }
  }
  [[nodiscard]] const std::string& report() const { return report_; }

 private:
  void add(const std::string& path, const std::string& expected, const std::string& actual) {
    report_ += "  " + path + ": expected " + expected + ", got " + actual + "\n";
  }
  std::string report_;
};

void compare(Diff& d, const std::string& p, const JointValues& e, const JointValues& a) {
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) d.same_real(p + ".value[" + std::to_string(k) + "]", e[k], a[k]);
}

void compare(Diff& d, const std::string& p, const TimeStamp& e, const TimeStamp& a) {
  d.same(p + ".sec", e.sec, a.sec);
  d.same(p + ".nanosec", e.nanosec, a.nanosec);
}

template <std::size_t Capacity>
void compare_reals(Diff& d, const std::string& p, const std::array<double, Capacity>& e, std::size_t e_count,
                   const std::array<double, Capacity>& a, std::size_t a_count) {
  d.same(p + " count", e_count, a_count);
  for (std::size_t i = 0; i < std::min(e_count, a_count); ++i) {
    d.same_real(p + "[" + std::to_string(i) + "]", e[i], a[i]);
  }
}

void compare(Diff& d, const std::string& p, const Transformation& e, const Transformation& a) {
  d.same_name(p + ".name", e.name, a.name);
  compare_reals(d, p + ".matrix", e.matrix, e.matrix_count, a.matrix, a.matrix_count);
  d.same(p + ".timestamp present", e.has_timestamp, a.has_timestamp);
  if (e.has_timestamp && a.has_timestamp) compare(d, p + ".timestamp", e.timestamp, a.timestamp);
}

void compare(Diff& d, const std::string& p, const FriIOValue& e, const FriIOValue& a) {
  d.same_name(p + ".name", e.name, a.name);
  d.same(p + ".type", e.type, a.type);
  d.same(p + ".direction", e.direction, a.direction);
  d.same(p + ".digitalValue present", e.has_digital_value, a.has_digital_value);
  if (e.has_digital_value && a.has_digital_value) d.same(p + ".digitalValue", e.digital_value, a.digital_value);
  d.same(p + ".analogValue present", e.has_analog_value, a.has_analog_value);
  if (e.has_analog_value && a.has_analog_value) d.same_real(p + ".analogValue", e.analog_value, a.analog_value);
}

template <typename Value, std::size_t Capacity>
void compare_repeated(Diff& d, const std::string& p, const std::array<Value, Capacity>& e, std::size_t e_count,
                      const std::array<Value, Capacity>& a, std::size_t a_count) {
  d.same(p + " count", e_count, a_count);
  for (std::size_t i = 0; i < std::min(e_count, a_count); ++i) {
    compare(d, p + "[" + std::to_string(i) + "]", e[i], a[i]);
  }
}

void compare(Diff& d, const std::string& p, const MessageHeader& e, const MessageHeader& a) {
  d.same(p + ".messageIdentifier", e.message_identifier, a.message_identifier);
  d.same(p + ".sequenceCounter", e.sequence_counter, a.sequence_counter);
  d.same(p + ".reflectedSequenceCounter", e.reflected_sequence_counter, a.reflected_sequence_counter);
}

void compare(Diff& d, const std::string& p, const MessageEndOf& e, const MessageEndOf& a) {
  d.same(p + ".messageLength present", e.has_message_length, a.has_message_length);
  if (e.has_message_length && a.has_message_length) d.same(p + ".messageLength", e.message_length, a.message_length);
  d.same(p + ".messageChecksum present", e.has_message_checksum, a.has_message_checksum);
  if (e.has_message_checksum && a.has_message_checksum) {
    d.same(p + ".messageChecksum.crc32 present", e.message_checksum.has_crc32, a.message_checksum.has_crc32);
    if (e.message_checksum.has_crc32 && a.message_checksum.has_crc32) {
      d.same(p + ".messageChecksum.crc32", e.message_checksum.crc32, a.message_checksum.crc32);
    }
  }
}

// Optional joint values: presence, then the values.
#define CONCERTO_COMPARE_JOINTS(path, e, a, has, field)                  \
  d.same(std::string(path) + "." #field " present", (e).has, (a).has);  \
  if ((e).has && (a).has) compare(d, std::string(path) + "." #field, (e).field, (a).field)

void compare(Diff& d, const MonitoringMessage& e, const MonitoringMessage& a) {
  compare(d, "header", e.header, a.header);
  d.same("robotInfo present", e.has_robot_info, a.has_robot_info);
  if (e.has_robot_info && a.has_robot_info) {
    const RobotInfo& x = e.robot_info;
    const RobotInfo& y = a.robot_info;
    d.same("robotInfo.numberOfJoints present", x.has_number_of_joints, y.has_number_of_joints);
    if (x.has_number_of_joints && y.has_number_of_joints) {
      d.same("robotInfo.numberOfJoints", x.number_of_joints, y.number_of_joints);
    }
    d.same("robotInfo.safetyState present", x.has_safety_state, y.has_safety_state);
    if (x.has_safety_state && y.has_safety_state) d.same("robotInfo.safetyState", x.safety_state, y.safety_state);
    d.same("robotInfo.driveState count", x.drive_state_count, y.drive_state_count);
    for (std::size_t k = 0; k < std::min(x.drive_state_count, y.drive_state_count); ++k) {
      d.same("robotInfo.driveState[" + std::to_string(k) + "]", x.drive_state[k], y.drive_state[k]);
    }
    d.same("robotInfo.operationMode present", x.has_operation_mode, y.has_operation_mode);
    if (x.has_operation_mode && y.has_operation_mode) {
      d.same("robotInfo.operationMode", x.operation_mode, y.operation_mode);
    }
    d.same("robotInfo.controlMode present", x.has_control_mode, y.has_control_mode);
    if (x.has_control_mode && y.has_control_mode) d.same("robotInfo.controlMode", x.control_mode, y.control_mode);
  }
  d.same("monitorData present", e.has_monitor_data, a.has_monitor_data);
  if (e.has_monitor_data && a.has_monitor_data) {
    const MessageMonitorData& x = e.monitor_data;
    const MessageMonitorData& y = a.monitor_data;
    CONCERTO_COMPARE_JOINTS("monitorData", x, y, has_measured_joint_position, measured_joint_position);
    CONCERTO_COMPARE_JOINTS("monitorData", x, y, has_measured_torque, measured_torque);
    CONCERTO_COMPARE_JOINTS("monitorData", x, y, has_commanded_joint_position, commanded_joint_position);
    CONCERTO_COMPARE_JOINTS("monitorData", x, y, has_commanded_torque, commanded_torque);
    CONCERTO_COMPARE_JOINTS("monitorData", x, y, has_external_torque, external_torque);
    compare_repeated(d, "monitorData.readIORequest", x.read_io_request, x.read_io_request_count, y.read_io_request,
                     y.read_io_request_count);
    d.same("monitorData.timestamp present", x.has_timestamp, y.has_timestamp);
    if (x.has_timestamp && y.has_timestamp) compare(d, "monitorData.timestamp", x.timestamp, y.timestamp);
  }
  d.same("connectionInfo present", e.has_connection_info, a.has_connection_info);
  if (e.has_connection_info && a.has_connection_info) {
    const ConnectionInfo& x = e.connection_info;
    const ConnectionInfo& y = a.connection_info;
    d.same("connectionInfo.sessionState", x.session_state, y.session_state);
    d.same("connectionInfo.quality", x.quality, y.quality);
    d.same("connectionInfo.sendPeriod present", x.has_send_period, y.has_send_period);
    if (x.has_send_period && y.has_send_period) d.same("connectionInfo.sendPeriod", x.send_period, y.send_period);
    d.same("connectionInfo.receiveMultiplier present", x.has_receive_multiplier, y.has_receive_multiplier);
    if (x.has_receive_multiplier && y.has_receive_multiplier) {
      d.same("connectionInfo.receiveMultiplier", x.receive_multiplier, y.receive_multiplier);
    }
  }
  d.same("ipoData present", e.has_ipo_data, a.has_ipo_data);
  if (e.has_ipo_data && a.has_ipo_data) {
    const MessageIpoData& x = e.ipo_data;
    const MessageIpoData& y = a.ipo_data;
    CONCERTO_COMPARE_JOINTS("ipoData", x, y, has_joint_position, joint_position);
    d.same("ipoData.clientCommandMode present", x.has_client_command_mode, y.has_client_command_mode);
    if (x.has_client_command_mode && y.has_client_command_mode) {
      d.same("ipoData.clientCommandMode", x.client_command_mode, y.client_command_mode);
    }
    d.same("ipoData.overlayType present", x.has_overlay_type, y.has_overlay_type);
    if (x.has_overlay_type && y.has_overlay_type) d.same("ipoData.overlayType", x.overlay_type, y.overlay_type);
    d.same("ipoData.trackingPerformance present", x.has_tracking_performance, y.has_tracking_performance);
    if (x.has_tracking_performance && y.has_tracking_performance) {
      d.same_real("ipoData.trackingPerformance", x.tracking_performance, y.tracking_performance);
    }
  }
  compare_repeated(d, "requestedTransformations", e.requested_transformations, e.requested_transformations_count,
                   a.requested_transformations, a.requested_transformations_count);
  d.same("endOfMessageData present", e.has_end_of_message_data, a.has_end_of_message_data);
  if (e.has_end_of_message_data && a.has_end_of_message_data) {
    compare(d, "endOfMessageData", e.end_of_message_data, a.end_of_message_data);
  }
}

void compare(Diff& d, const CommandMessage& e, const CommandMessage& a) {
  compare(d, "header", e.header, a.header);
  d.same("commandData present", e.has_command_data, a.has_command_data);
  if (e.has_command_data && a.has_command_data) {
    const MessageCommandData& x = e.command_data;
    const MessageCommandData& y = a.command_data;
    CONCERTO_COMPARE_JOINTS("commandData", x, y, has_joint_position, joint_position);
    d.same("commandData.cartesianWrenchFeedForward present", x.has_cartesian_wrench_feed_forward,
           y.has_cartesian_wrench_feed_forward);
    if (x.has_cartesian_wrench_feed_forward && y.has_cartesian_wrench_feed_forward) {
      compare_reals(d, "commandData.cartesianWrenchFeedForward.element", x.cartesian_wrench_feed_forward.element,
                    x.cartesian_wrench_feed_forward.element_count, y.cartesian_wrench_feed_forward.element,
                    y.cartesian_wrench_feed_forward.element_count);
    }
    CONCERTO_COMPARE_JOINTS("commandData", x, y, has_joint_torque, joint_torque);
    compare_repeated(d, "commandData.commandedTransformations", x.commanded_transformations,
                     x.commanded_transformations_count, y.commanded_transformations,
                     y.commanded_transformations_count);
    compare_repeated(d, "commandData.writeIORequest", x.write_io_request, x.write_io_request_count,
                     y.write_io_request, y.write_io_request_count);
  }
  d.same("endOfMessageData present", e.has_end_of_message_data, a.has_end_of_message_data);
  if (e.has_end_of_message_data && a.has_end_of_message_data) {
    compare(d, "endOfMessageData", e.end_of_message_data, a.end_of_message_data);
  }
}
#undef CONCERTO_COMPARE_JOINTS

// ---- protoc ---------------------------------------------------------------------------------

// The absolute path of protoc on PATH, or empty.
std::string find_protoc() {
  const test::ToolRun r = test::run_tool("/bin/sh", {"-c", "command -v protoc"});
  std::string path = r.out;
  while (!path.empty() && (path.back() == '\n' || path.back() == '\r')) path.pop_back();
  return r.exit_code == 0 ? path : std::string{};
}

#define CONCERTO_REQUIRE_PROTOC(var)                                                                   \
  const std::string var = find_protoc();                                                               \
  if (var.empty()) {                                                                                   \
    GTEST_SKIP() << "protoc is not installed (Debian package protobuf-compiler): the live oracle for " \
                    "the Sunrise FRI codec needs it on PATH";                                          \
  }

// protoc --encode or --decode of one batch, input from a file, output on stdout.
test::ToolRun run_protoc(const std::string& protoc, const char* mode, const char* batch, const std::string& input) {
  const std::filesystem::path proto(CONCERTO_FRI_ORACLE_PROTO);
  const std::filesystem::path input_file =
      std::filesystem::path(::testing::TempDir()) /
      (std::string("fri_oracle_") + ::testing::UnitTest::GetInstance()->current_test_info()->name() + ".in");
  {
    std::ofstream out(input_file, std::ios::binary);
    out.write(input.data(), static_cast<std::streamsize>(input.size()));
  }
  const std::string command = test::shell_quote(protoc) + " --proto_path=" +
                              test::shell_quote(proto.parent_path().string()) + " --" + mode +
                              "=concerto_oracle." + batch + " " + test::shell_quote(proto.filename().string()) +
                              " < " + test::shell_quote(input_file.string());
  test::ToolRun r = test::run_tool("/bin/sh", {"-c", command});
  std::filesystem::remove(input_file);
  return r;
}

void put_varint(std::string& out, std::uint64_t v) {
  while (v >= 0x80) {
    out += static_cast<char>(static_cast<std::uint8_t>(v | 0x80));
    v >>= 7;
  }
  out += static_cast<char>(v);
}

// A batch's wire form: field 1, length-delimited, once per message.
std::string batch_bytes(const std::vector<Bytes>& messages) {
  std::string out;
  for (const Bytes& m : messages) {
    out += '\x0a';
    put_varint(out, m.size());
    out.append(m.begin(), m.end());
  }
  return out;
}

// The messages of a batch protoc encoded; empty and a failure when the framing is off.
std::vector<Bytes> split_batch(const std::string& bytes) {
  std::vector<Bytes> messages;
  std::size_t i = 0;
  while (i < bytes.size()) {
    if (static_cast<std::uint8_t>(bytes[i++]) != 0x0a) {
      ADD_FAILURE() << "batch: not field 1, length-delimited, at offset " << i - 1;
      return {};
    }
    std::uint64_t length = 0;
    for (int shift = 0; i < bytes.size(); shift += 7) {
      const auto b = static_cast<std::uint8_t>(bytes[i++]);
      length |= std::uint64_t{b & 0x7Fu} << shift;
      if ((b & 0x80) == 0) break;
    }
    if (length > bytes.size() - i) {
      ADD_FAILURE() << "batch: a length past the end at offset " << i;
      return {};
    }
    messages.emplace_back(bytes.begin() + static_cast<std::ptrdiff_t>(i),
                          bytes.begin() + static_cast<std::ptrdiff_t>(i + length));
    i += static_cast<std::size_t>(length);
  }
  return messages;
}

std::size_t first_difference(const Bytes& a, const Bytes& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  return i;
}

template <typename Message>
DecodeStatus decode(const Bytes& b, Message& m);
template <>
DecodeStatus decode(const Bytes& b, MonitoringMessage& m) {
  return decode_monitoring(b.data(), b.size(), m);
}
template <>
DecodeStatus decode(const Bytes& b, CommandMessage& m) {
  return decode_command(b.data(), b.size(), m);
}

// Ours -> protoc: our bytes, protoc's text, read back and compared with what we encoded.
template <typename Message>
void check_our_encoding(const std::string& protoc, const char* batch, std::uint64_t seed,
                        Message (*make)(Random&)) {
  Random r(seed);
  std::vector<Message> messages;
  std::vector<Bytes> bytes;
  for (int i = 0; i < kMessagesPerDirection; ++i) {
    messages.push_back(random_fitting(r, make));
    EncodeStatus status{};
    bytes.push_back(encoded(messages.back(), status));
    ASSERT_EQ(status, EncodeStatus::kOk);
  }
  const test::ToolRun run = run_protoc(protoc, "decode", batch, batch_bytes(bytes));
  ASSERT_EQ(run.exit_code, 0) << "protoc --decode failed: " << run.err;
  std::vector<std::string> errors;
  const std::vector<Message> decoded = read_batch<Message>(run.out, errors);
  ASSERT_TRUE(errors.empty()) << errors.size() << " errors reading protoc's text, the first: " << errors.front();
  ASSERT_EQ(decoded.size(), messages.size());
  int failures = 0;
  for (std::size_t i = 0; i < messages.size() && failures < 5; ++i) {
    Diff d;
    compare(d, messages[i], decoded[i]);
    if (!d.empty()) {
      ++failures;
      ADD_FAILURE() << "message " << i << " (seed " << seed << "): our encoding, as protoc read it, differs:\n"
                    << d.report() << "the message:\n" << text_of(messages[i]);
    }
  }
}

// Protoc -> ours: protoc's bytes of our text, decoded by us and compared with the message;
// our encoder writes exactly protoc's bytes.
template <typename Message>
void check_our_decoding(const std::string& protoc, const char* batch, std::uint64_t seed,
                        Message (*make)(Random&)) {
  Random r(seed);
  std::vector<Message> messages;
  std::string text;
  for (int i = 0; i < kMessagesPerDirection; ++i) {
    messages.push_back(random_fitting(r, make));
    text += "message {\n" + text_of(messages.back()) + "}\n";
  }
  const test::ToolRun run = run_protoc(protoc, "encode", batch, text);
  ASSERT_EQ(run.exit_code, 0) << "protoc --encode failed: " << run.err;
  const std::vector<Bytes> bytes = split_batch(run.out);
  ASSERT_EQ(bytes.size(), messages.size());
  int failures = 0;
  for (std::size_t i = 0; i < messages.size() && failures < 5; ++i) {
    Message decoded;
    const DecodeStatus status = decode(bytes[i], decoded);
    Diff d;
    if (status == DecodeStatus::kOk) compare(d, messages[i], decoded);
    EncodeStatus encode_status{};
    const Bytes ours = encoded(messages[i], encode_status);
    const bool same_bytes = encode_status == EncodeStatus::kOk && ours == bytes[i];
    if (status != DecodeStatus::kOk || !d.empty() || !same_bytes) {
      ++failures;
      std::string what;
      if (status != DecodeStatus::kOk) {
        what = std::string("protoc's encoding did not decode: ") + to_string(status) + "\n";
      } else if (!d.empty()) {
        what = "protoc's encoding decoded with differences:\n" + d.report();
      }
      if (!same_bytes) {
        what += "our encoder's bytes (" + std::to_string(ours.size()) + ") differ from protoc's (" +
                std::to_string(bytes[i].size()) + "), first at offset " + std::to_string(first_difference(ours, bytes[i])) +
                "\n";
      }
      ADD_FAILURE() << "message " << i << " (seed " << seed << "): " << what << "the message:\n" << text_of(messages[i]);
    }
  }
}

TEST(IiwaOracle, ProtocDecodesOurMonitoringMessages) {
  CONCERTO_REQUIRE_PROTOC(protoc);
  check_our_encoding<MonitoringMessage>(protoc, "MonitoringBatch", 1, random_monitoring);
}

TEST(IiwaOracle, ProtocDecodesOurCommandMessages) {
  CONCERTO_REQUIRE_PROTOC(protoc);
  check_our_encoding<CommandMessage>(protoc, "CommandBatch", 2, random_command);
}

TEST(IiwaOracle, WeDecodeProtocsMonitoringMessagesAndWriteItsBytes) {
  CONCERTO_REQUIRE_PROTOC(protoc);
  check_our_decoding<MonitoringMessage>(protoc, "MonitoringBatch", 3, random_monitoring);
}

TEST(IiwaOracle, WeDecodeProtocsCommandMessagesAndWriteItsBytes) {
  CONCERTO_REQUIRE_PROTOC(protoc);
  check_our_decoding<CommandMessage>(protoc, "CommandBatch", 4, random_command);
}

// The checks themselves can fail: a changed field is reported by name, a field the
// message does not have is refused, and protoc refuses our text when a name is wrong.
TEST(IiwaOracle, TheComparisonAndTheReaderCatchDifferences) {
  Random r(5);
  const MonitoringMessage m = random_fitting(r, random_monitoring);
  MonitoringMessage changed = m;
  changed.connection_info.has_receive_multiplier = !changed.connection_info.has_receive_multiplier;
  changed.header.sequence_counter ^= 1u;
  Diff d;
  compare(d, m, changed);
  EXPECT_NE(d.report().find("header.sequenceCounter"), std::string::npos) << d.report();
  EXPECT_NE(d.report().find("connectionInfo.receiveMultiplier present"), std::string::npos) << d.report();
  Diff none;
  compare(none, m, m);
  EXPECT_TRUE(none.empty()) << none.report();

  std::vector<std::string> errors;
  (void)read_batch<CommandMessage>("message { header { messageIdentifier: 1 sequenceCounter: 2 "
                                   "reflectedSequenceCounter: 3 } 7: 12 }",
                                   errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("message[0].7"), std::string::npos) << errors[0];

  CONCERTO_REQUIRE_PROTOC(protoc);
  const test::ToolRun run = run_protoc(protoc, "encode", "CommandBatch", "message { heder { } }\n");
  EXPECT_NE(run.exit_code, 0);
}

}  // namespace
}  // namespace concerto::fri
