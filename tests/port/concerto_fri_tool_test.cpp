// The concerto-fri host tool run as a process: decode and roundtrip on the golden Sunrise FRI
// datagrams (every field printed as the library decodes it, every datagram re-encoded byte
// for byte) and on LWR4 datagrams built here (the wrench and Jacobian reorder shown), bad
// input with its message and exit code 2, --help, and sim against clients in this process.

#include <array>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "fri/lwr4_codec.hpp"
#include "fri/lwr4_session.hpp"
#include "fri/udp_endpoint.hpp"
#include "port/fri_golden.hpp"
#include "support/run_tool.hpp"
#include "support/shared_data.hpp"

namespace concerto::fri {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

test::ToolRun run(const std::vector<std::string>& args) { return test::run_tool(CONCERTO_FRI_PATH, args); }

std::string to_hex(const std::uint8_t* data, std::size_t size) {
  std::string s;
  char pair[3];
  for (std::size_t i = 0; i < size; ++i) {
    std::snprintf(pair, sizeof pair, "%02x", static_cast<unsigned>(data[i]));
    s += pair;
  }
  return s;
}
std::string to_hex(const test::Bytes& b) { return to_hex(b.data(), b.size()); }

std::string g17(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}
std::string g9(float v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", static_cast<double>(v));
  return text;
}
template <typename T, std::size_t N, typename F>
std::string joined(const std::array<T, N>& v, F format) {
  std::string s;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) s += ' ';  // not `" " + format(...)`: GCC 12's false -Wrestrict at -O3
    s += format(v[i]);
  }
  return s;
}

// The value the tool printed for `name`, or "<missing>".
std::string printed(const std::string& out, const std::string& name) {
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(name + ": ", 0) == 0) return line.substr(name.size() + 2);
  }
  return "<missing>";
}

std::filesystem::path temp_file(const std::string& name, const std::string& content) {
  const std::filesystem::path p = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(p, std::ios::binary) << content;
  return p;
}

TEST(ConcertoFriTool, DecodesEveryGoldenDatagramAsTheLibraryDoes) {
  CONCERTO_REQUIRE_SHARED_FILE(path, test::kFriGoldenFile);
  const std::vector<test::GoldenDatagram> golden = test::read_golden(path);
  ASSERT_FALSE(golden.empty());
  for (const test::GoldenDatagram& d : golden) {
    SCOPED_TRACE(d.label);
    const test::ToolRun r = run({"decode", to_hex(d.bytes)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(r.err.empty()) << r.err;
    if (d.is_monitoring()) {
      auto m = std::make_unique<MonitoringMessage>();
      ASSERT_EQ(decode_monitoring(d.bytes.data(), d.bytes.size(), *m), DecodeStatus::kOk);
      EXPECT_EQ(printed(r.out, "message"),
                "LBR iiwa Sunrise FRI FRIMonitoringMessage, " + std::to_string(d.bytes.size()) + " bytes");
      EXPECT_EQ(printed(r.out, "header.messageIdentifier"), "0x245142");
      EXPECT_EQ(printed(r.out, "header.sequenceCounter"), std::to_string(m->header.sequence_counter));
      EXPECT_THAT(printed(r.out, "connectionInfo.sessionState"), HasSubstr(d.session_state_name() + " ("));
      EXPECT_EQ(printed(r.out, "connectionInfo.sendPeriod"), std::to_string(m->connection_info.send_period));
      const MessageMonitorData& data = m->monitor_data;
      EXPECT_EQ(printed(r.out, "monitorData.measuredJointPosition"), joined(data.measured_joint_position, g17));
      EXPECT_EQ(printed(r.out, "monitorData.commandedJointPosition"), joined(data.commanded_joint_position, g17));
      EXPECT_EQ(printed(r.out, "monitorData.measuredTorque"), joined(data.measured_torque, g17));
      EXPECT_EQ(printed(r.out, "monitorData.externalTorque"), joined(data.external_torque, g17));
      EXPECT_EQ(printed(r.out, "monitorData.timestamp.sec"), std::to_string(data.timestamp.sec));
      EXPECT_EQ(printed(r.out, "monitorData.timestamp.nanosec"), std::to_string(data.timestamp.nanosec));
      EXPECT_EQ(printed(r.out, "robotInfo.numberOfJoints"), "7");
      if (m->has_ipo_data) {
        EXPECT_EQ(printed(r.out, "ipoData.jointPosition"), joined(m->ipo_data.joint_position, g17));
      } else {
        EXPECT_EQ(printed(r.out, "ipoData"), "(absent)");
      }
    } else {
      auto c = std::make_unique<CommandMessage>();
      ASSERT_EQ(decode_command(d.bytes.data(), d.bytes.size(), *c), DecodeStatus::kOk);
      EXPECT_EQ(printed(r.out, "header.messageIdentifier"), "0x34001");
      EXPECT_EQ(printed(r.out, "header.reflectedSequenceCounter"),
                std::to_string(c->header.reflected_sequence_counter));
      EXPECT_EQ(printed(r.out, "commandData.jointPosition"), joined(c->command_data.joint_position, g17));
      EXPECT_EQ(printed(r.out, "commandData.jointTorque"),
                c->command_data.has_joint_torque ? joined(c->command_data.joint_torque, g17) : "(absent)");
    }
  }
  // The file at once: every datagram under its label.
  const test::ToolRun all = run({"decode", path.string()});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  for (const test::GoldenDatagram& d : golden) EXPECT_THAT(all.out, HasSubstr("== " + d.label + " ==\n"));
}

TEST(ConcertoFriTool, RoundtripReencodesEveryGoldenDatagramByteForByte) {
  CONCERTO_REQUIRE_SHARED_FILE(path, test::kFriGoldenFile);
  const std::vector<test::GoldenDatagram> golden = test::read_golden(path);
  std::string expected_all;
  for (const test::GoldenDatagram& d : golden) {
    SCOPED_TRACE(d.label);
    const test::ToolRun r = run({"roundtrip", to_hex(d.bytes)});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.out, to_hex(d.bytes) + "\n");
    EXPECT_TRUE(r.err.empty()) << r.err;
    expected_all += to_hex(d.bytes) + "\n";
  }
  const test::ToolRun all = run({"roundtrip", path.string()});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  EXPECT_EQ(all.out, expected_all);
}

// A non-canonical encoding (the joint values packed instead of unpacked) decodes to the
// same message and re-encodes canonically, with a note that the bytes changed.
TEST(ConcertoFriTool, RoundtripNotesADifferentEncoding) {
  CommandMessage c;
  c.header = {kCommandMessageId, 5, 9};
  c.has_command_data = true;
  c.command_data.has_joint_position = true;
  c.command_data.joint_position = {0.5, -0.25, 0, 0, 0, 0, 1};
  std::array<std::uint8_t, kMaxDatagramSize> canonical{};
  const EncodeResult e = encode_command(c, canonical.data(), canonical.size());
  ASSERT_TRUE(e.ok());
  // Rewritten by hand: header as encoded, then commandData { jointPosition { value packed } }.
  std::vector<std::uint8_t> packed(canonical.begin(), canonical.begin() + 2 + canonical[1]);  // field 1, the header
  std::vector<std::uint8_t> values;
  for (const double q : c.command_data.joint_position) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &q, sizeof bits);
    for (int i = 0; i < 8; ++i) values.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  const std::vector<std::uint8_t> joint_values = [&] {
    std::vector<std::uint8_t> v{0x0a, static_cast<std::uint8_t>(values.size())};
    v.insert(v.end(), values.begin(), values.end());
    return v;
  }();
  packed.push_back(0x12);  // commandData
  packed.push_back(static_cast<std::uint8_t>(joint_values.size() + 2));
  packed.push_back(0x0a);  // jointPosition
  packed.push_back(static_cast<std::uint8_t>(joint_values.size()));
  packed.insert(packed.end(), joint_values.begin(), joint_values.end());
  const test::ToolRun r = run({"roundtrip", to_hex(packed.data(), packed.size())});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, to_hex(canonical.data(), e.size) + "\n");
  EXPECT_THAT(r.err, HasSubstr("differs from the input"));
}

lwr4::Measurement lwr4_measurement() {
  lwr4::Measurement m;
  m.header.send_sequence = 4242;
  m.header.reflected_sequence = 17;
  m.krl.real[3] = 2.5F;
  m.krl.integer[15] = -7;
  m.krl.boolean = 0x8001;
  m.timestamp = 12.25F;
  m.state = lwr4::State::kCommand;
  m.quality = lwr4::Quality::kOk;
  m.desired_measurement_period = 0.002F;
  m.desired_command_period = 0.004F;
  m.statistics.miss_counter = 3;
  m.power = 0x7f;
  m.control = lwr4::ControlStrategy::kJointImpedance;
  for (std::size_t k = 0; k < 7; ++k) {
    m.measured_joint_position[k] = 0.1F * static_cast<float>(k + 1);
    m.commanded_joint_position_offset[k] = -0.01F * static_cast<float>(k);
  }
  m.estimated_external_tcp_wrench = {1, 2, 3, 4, 5, 6};  // Fx Fy Fz Tz Ty Tx
  for (std::size_t i = 0; i < 42; ++i) m.jacobian[i] = static_cast<float>(i);  // row r holds 7r..7r+6
  m.gravity[6] = -9.75F;
  return m;
}

TEST(ConcertoFriTool, DecodesLwr4DatagramsAndShowsTheReorder) {
  const lwr4::Measurement m = lwr4_measurement();
  std::array<std::uint8_t, lwr4::kMeasurementSize> bytes{};
  ASSERT_EQ(lwr4::encode_measurement(m, bytes.data(), bytes.size()), lwr4::CodecStatus::kOk);
  const test::ToolRun r = run({"decode", to_hex(bytes.data(), bytes.size())});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(printed(r.out, "message"), "LWR4 FRI 1.0 measurement (KRC -> remote), 916 bytes");
  EXPECT_EQ(printed(r.out, "header.sendSeqCount"), "4242");
  EXPECT_EQ(printed(r.out, "header.reflSeqCount"), "17");
  EXPECT_EQ(printed(r.out, "header.datagramId"), "0x2006");
  EXPECT_EQ(printed(r.out, "krl.boolData"), "0x8001");
  EXPECT_EQ(printed(r.out, "timestamp"), "12.25");
  EXPECT_EQ(printed(r.out, "state"), "CMD (2)");
  EXPECT_EQ(printed(r.out, "quality"), "OK (2)");
  EXPECT_EQ(printed(r.out, "control"), "JNT_IMP (3)");
  EXPECT_EQ(printed(r.out, "desiredCmdSampleTime"), g9(0.004F));
  EXPECT_EQ(printed(r.out, "statistics.missCounter"), "3");
  EXPECT_EQ(printed(r.out, "msrJntPos"), joined(m.measured_joint_position, g9));
  EXPECT_EQ(printed(r.out, "cmdJntPosFriOffset"), joined(m.commanded_joint_position_offset, g9));
  EXPECT_EQ(printed(r.out, "gravity"), joined(m.gravity, g9));
  EXPECT_THAT(r.out, HasSubstr("\nkrl.intData: 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -7\n"));
  // Fx Fy Fz Tz Ty Tx on the wire, Tx Ty Tz after the reorder; Jacobian rows likewise.
  EXPECT_EQ(printed(r.out, "estExtTcpFT (Fx Fy Fz Tz Ty Tx)"), "1 2 3 4 5 6");
  EXPECT_EQ(printed(r.out, "estExtTcpFT reordered (Fx Fy Fz Tx Ty Tz)"), "1 2 3 6 5 4");
  EXPECT_EQ(printed(r.out, "jacobian row RZ"), "21 22 23 24 25 26 27");
  EXPECT_EQ(printed(r.out, "jacobian reordered row RX"), "35 36 37 38 39 40 41");
  EXPECT_EQ(printed(r.out, "jacobian reordered row RZ"), "21 22 23 24 25 26 27");

  // The raw bytes in a file are read as one datagram; roundtrip gives them back.
  const std::filesystem::path raw =
      temp_file("lwr4_measurement.bin", std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  const test::ToolRun from_file = run({"decode", raw.string()});
  ASSERT_EQ(from_file.exit_code, 0) << from_file.err;
  EXPECT_EQ(from_file.out, r.out);
  const test::ToolRun again = run({"roundtrip", raw.string()});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.out, to_hex(bytes.data(), bytes.size()) + "\n");
  EXPECT_TRUE(again.err.empty()) << again.err;

  lwr4::Command c;
  c.header.send_sequence = 8;
  c.header.reflected_sequence = 4242;
  c.flags = lwr4::command_flags::kJointPosition | lwr4::command_flags::kJointStiffness;
  c.joint_position = {0.5F, -0.5F, 0.25F, 0, 0, 0, 1};
  c.joint_stiffness.fill(1000.0F);
  std::array<std::uint8_t, lwr4::kCommandSize> cb{};
  ASSERT_EQ(lwr4::encode_command(c, cb.data(), cb.size()), lwr4::CodecStatus::kOk);
  const test::ToolRun rc = run({"decode", to_hex(cb.data(), cb.size())});
  ASSERT_EQ(rc.exit_code, 0) << rc.err;
  EXPECT_EQ(printed(rc.out, "message"), "LWR4 FRI 1.0 command (remote -> KRC), 376 bytes");
  EXPECT_EQ(printed(rc.out, "header.datagramId"), "0x1005");
  EXPECT_EQ(printed(rc.out, "cmdFlags"), "0x11 JNTPOS JNTSTIFF");
  EXPECT_EQ(printed(rc.out, "jntPos"), "0.5 -0.5 0.25 0 0 0 1");
  EXPECT_EQ(printed(rc.out, "jntStiffness"), "1000 1000 1000 1000 1000 1000 1000");
  const test::ToolRun rrc = run({"roundtrip", to_hex(cb.data(), cb.size())});
  EXPECT_EQ(rrc.out, to_hex(cb.data(), cb.size()) + "\n");
}

TEST(ConcertoFriTool, BadInputIsAnErrorWithItsReason) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  std::array<std::uint8_t, lwr4::kMeasurementSize> wrong_id{};
  ASSERT_EQ(lwr4::encode_measurement(lwr4_measurement(), wrong_id.data(), wrong_id.size()), lwr4::CodecStatus::kOk);
  wrong_id[6] = 0x07;  // datagramId 0x2007
  const std::filesystem::path empty = temp_file("empty.hex", "");
  const std::filesystem::path comments = temp_file("comments.hex", "# nothing here\n\n");
  const std::filesystem::path bad_line = temp_file("bad_line.hex", "# a comment\nmonitor: 0a0b\nreply: 0a0bx1\n");
  const std::vector<Case> cases = {
      {{}, "usage: concerto-fri"},
      {{"decode"}, "decode needs exactly one HEX or FILE argument"},
      {{"decode", "0a", "0b"}, "decode needs exactly one HEX or FILE argument"},
      {{"decode", "0a0"}, "an odd number of hex digits (3)"},
      {{"decode", "0a0g"}, "'g' at position 4 is not a hex digit"},
      {{"roundtrip", "/no/such/file"}, "'/no/such/file' is neither a file nor hex"},
      {{"decode", empty.string()}, "the file is empty"},
      {{"decode", comments.string()}, "no datagram in the file"},
      {{"decode", bad_line.string()}, bad_line.string() + ":3: 'x' at position"},
      {{"decode", "0a0b"}, "not a KUKA FRI datagram (2 bytes)"},
      {{"decode", to_hex(wrong_id.data(), wrong_id.size())}, "LWR4 as a measurement: wrong datagram id (datagramId 0x2007"},
      {{"decode", std::string(376 * 2, '0')}, "LWR4 as a command: wrong datagram id"},
      {{"frobnicate"}, "unknown command 'frobnicate'"},
      {{"sim"}, "sim needs a robot: iiwa or lwr4"},
      {{"sim", "ur5"}, "unknown robot 'ur5'"},
      {{"sim", "lwr4", "--port"}, "--port needs a value"},
      {{"sim", "lwr4", "--port", "70000"}, "--port needs a number in [1, 65535], not '70000'"},
      {{"sim", "iiwa", "--period-ms", "0"}, "--period-ms needs a number in [1, 1000], not '0'"},
      {{"sim", "iiwa", "--seconds", "-1"}, "--seconds needs a number"},
      {{"sim", "iiwa", "--seconds", "1s"}, "not '1s'"},
      {{"sim", "iiwa", "--rate", "5"}, "unknown sim option '--rate'"},
  };
  for (const Case& c : cases) {
    std::string joined_args;
    for (const std::string& a : c.args) joined_args += (a.size() > 30 ? a.substr(0, 30) + "..." : a) + " ";
    SCOPED_TRACE(joined_args);
    const test::ToolRun r = run(c.args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_THAT(r.err, HasSubstr(c.message));
    EXPECT_TRUE(r.out.empty()) << r.out;
  }
  // A truncated golden monitoring message names the iiwa decoders' reasons.
  CONCERTO_REQUIRE_SHARED_FILE(path, test::kFriGoldenFile);
  const std::vector<test::GoldenDatagram> golden = test::read_golden(path);
  ASSERT_TRUE(golden.front().is_monitoring());
  const test::Bytes& monitor = golden.front().bytes;
  auto scratch = std::make_unique<MonitoringMessage>();
  const DecodeStatus why = decode_monitoring(monitor.data(), monitor.size() / 2, *scratch);
  ASSERT_NE(why, DecodeStatus::kOk);
  const test::ToolRun r = run({"decode", to_hex(monitor.data(), monitor.size() / 2)});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr(std::string("iiwa monitoring: ") + to_string(why)));
}

TEST(ConcertoFriTool, HelpDocumentsEveryCommandAndOption) {
  const test::ToolRun r = run({"--help"});
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_TRUE(r.err.empty());
  for (const char* word : {"decode HEX|FILE", "roundtrip HEX|FILE", "sim iiwa|lwr4", "--port P", "--period-ms T",
                           "--seconds S", "0x2006", "0x1005", "0x245142", "0x34001", "Exit status", "30200", "49938"}) {
    EXPECT_THAT(r.out, HasSubstr(word));
  }
}

// sim lwr4 against a conforming remote side (UdpEndpoint + lwr4::Session in a thread here):
// no violation, no observation, command mode entered once, every measurement answered;
// against one that sends the measured position back in monitor mode (as FRILibrary does):
// no violation, the observation named; against one that jumps in command mode: exit code 1
// and the violation named.
enum class RemoteSide { kConforming, kMirrorsMeasured, kJumps };

int serve_lwr4(UdpEndpoint& endpoint, const std::atomic<bool>& stop, RemoteSide how) {
  lwr4::SessionConfig config;
  config.lower_limit.fill(-2.9);
  config.upper_limit.fill(2.9);
  lwr4::Session session(config);
  std::array<std::uint8_t, 2048> in{};
  std::array<std::uint8_t, lwr4::kCommandSize> out{};
  lwr4::Measurement m;
  lwr4::Command reply;
  int replies = 0;
  while (!stop.load()) {
    std::size_t size = 0;
    if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
    if (lwr4::decode_measurement(in.data(), size, m) != lwr4::CodecStatus::kOk) continue;
    session.on_measurement(m, 0);
    if (!session.reply_due()) continue;
    JointCommand<7> hold;  // CommandMode::kNone: the session mirrors
    (void)session.make_reply(hold, reply);
    if (how == RemoteSide::kMirrorsMeasured && m.state != lwr4::State::kCommand) {
      for (std::size_t k = 0; k < 7; ++k) reply.joint_position[k] = m.measured_joint_position[k];
    }
    if (how == RemoteSide::kJumps && m.state == lwr4::State::kCommand) reply.joint_position[0] += 0.3F;
    if (lwr4::encode_command(reply, out.data(), out.size()) == lwr4::CodecStatus::kOk &&
        endpoint.reply(out.data(), out.size()) == UdpStatus::kOk) {
      ++replies;
    }
  }
  return replies;
}

UdpStatus open_client(UdpEndpoint& endpoint) {
  UdpConfig u;
  u.bind_address = "127.0.0.1";
  u.controller_address = "127.0.0.1";  // any port: the tool's controller port is ephemeral
  return endpoint.open(u);
}

TEST(ConcertoFriTool, SimLwr4ChecksARemoteSide) {
  for (const RemoteSide how : {RemoteSide::kConforming, RemoteSide::kMirrorsMeasured, RemoteSide::kJumps}) {
    SCOPED_TRACE(static_cast<int>(how));
    UdpEndpoint endpoint;
    ASSERT_EQ(open_client(endpoint), UdpStatus::kOk);
    std::atomic<bool> stop{false};
    int replies = 0;
    std::thread client([&] { replies = serve_lwr4(endpoint, stop, how); });
    // 10 ms: well above a busy machine's scheduling jitter, so the ramp and command mode
    // go as on an idle one.
    const test::ToolRun r = run({"sim", "lwr4", "--port", std::to_string(endpoint.bound_port()), "--period-ms", "10",
                                 "--seconds", "0.6"});
    stop.store(true);
    client.join();
    EXPECT_THAT(r.out,
                HasSubstr("sending to 127.0.0.1:" + std::to_string(endpoint.bound_port()) + " every 10 ms, 60 messages"));
    EXPECT_EQ(printed(r.out, "messages"), "60");
    // The tool counts the replies it read; the client may send its last one after the tool
    // stopped listening.
    const int read = std::stoi(printed(r.out, "replies"));
    EXPECT_LE(read, replies);
    EXPECT_GE(read, 58);
    switch (how) {
      case RemoteSide::kConforming:
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(printed(r.out, "violations"), "0");
        EXPECT_EQ(printed(r.out, "observations"), "0");
        EXPECT_EQ(printed(r.out, "command mode entries"), "1");
        break;
      case RemoteSide::kMirrorsMeasured:
        EXPECT_EQ(r.exit_code, 0) << r.err;
        EXPECT_EQ(printed(r.out, "violations"), "0");
        EXPECT_NE(printed(r.out, "observations"), "0");
        EXPECT_THAT(printed(r.out, "first observation"), HasSubstr("monitor mode: jntPos is not cmdJntPos + cmdJntPosFriOffset"));
        break;
      case RemoteSide::kJumps:
        EXPECT_EQ(r.exit_code, 1) << r.err;
        EXPECT_NE(printed(r.out, "violations"), "0");
        EXPECT_THAT(printed(r.out, "first violation"), HasSubstr("command mode: an axis moved more than max_axis_delta"));
        break;
    }
  }
}

// sim iiwa against UdpEndpoint + iiwa::Session: the whole walk with no violation.
TEST(ConcertoFriTool, SimIiwaChecksAClient) {
  UdpEndpoint endpoint;
  ASSERT_EQ(open_client(endpoint), UdpStatus::kOk);
  std::atomic<bool> stop{false};
  std::thread client([&] {
    iiwa::SessionConfig c;
    c.lower_limit.fill(-2.9);
    c.upper_limit.fill(2.9);
    c.max_torque.fill(10.0);
    auto session = std::make_unique<iiwa::Session>(c);
    std::array<std::uint8_t, kMaxDatagramSize> in{};
    std::array<std::uint8_t, kMaxDatagramSize> out{};
    auto reply = std::make_unique<CommandMessage>();
    while (!stop.load()) {
      std::size_t size = 0;
      if (endpoint.receive(in.data(), in.size(), size, 5) != UdpStatus::kOk) continue;
      if (session->on_datagram(in.data(), size, 0) != iiwa::MessageNote::kReplyDue) continue;
      JointCommand<iiwa::kJoints> hold;
      (void)session->make_reply(hold, *reply);
      const EncodeResult e = encode_command(*reply, out.data(), out.size());
      if (e.ok()) (void)endpoint.reply(out.data(), e.size);
    }
  });
  const test::ToolRun r = run({"sim", "iiwa", "--port", std::to_string(endpoint.bound_port()), "--period-ms", "10",
                               "--seconds", "1"});
  stop.store(true);
  client.join();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(printed(r.out, "messages"), "100");
  EXPECT_EQ(printed(r.out, "violations"), "0");
  EXPECT_EQ(printed(r.out, "observations"), "0");
  EXPECT_EQ(printed(r.out, "replies"), "90");  // all but the 10 in IDLE
}

}  // namespace
}  // namespace concerto::fri
