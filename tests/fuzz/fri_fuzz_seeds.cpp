// Writes the seed corpora of the FRI fuzzers, so no binary seeds live in the repository:
// the golden Sunrise FRI datagrams of ../shared/fri/golden_position_mode.txt (when the
// file is there), messages of every field made by the codecs, and session runs walking
// every session state. Each seed is checked to decode before it is written.
//   fri_fuzz_seeds GOLDEN_FILE OUT_DIR  ->  OUT_DIR/<fuzzer>/<seed>.bin
// Exit code 0 when every seed was written and decodes. Not RT.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "fri/iiwa_codec.hpp"
#include "fri/lwr4_codec.hpp"
#include "fri_session_fuzz_input.hpp"
#include "port/fri_golden.hpp"

namespace {

using namespace concerto::fri;
using Bytes = std::vector<std::uint8_t>;

int failures = 0;

void write_seed(const std::filesystem::path& dir, const std::string& name, const Bytes& bytes) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / (name + ".bin"), std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::cerr << "cannot write " << (dir / name).string() << "\n";
    ++failures;
  }
}

void expect(bool ok, const std::string& what) {
  if (!ok) {
    std::cerr << "seed does not decode: " << what << "\n";
    ++failures;
  }
}

template <typename Message, typename Encode>
Bytes encoded(const Message& m, Encode encode) {
  Bytes out(kMaxDatagramSize);
  const EncodeResult r = encode(m, out.data(), out.size());
  expect(r.ok(), "encoding failed");
  out.resize(r.size);
  return out;
}

BoundedName name_of(const std::string& text) {
  BoundedName n;
  for (char c : text) n.chars[n.length++] = c;
  return n;
}

// One monitoring message of every field, in a given session state and command mode.
MonitoringMessage full_monitoring(std::uint32_t sequence, SessionState state, ClientCommandMode mode) {
  MonitoringMessage m;
  m.header = {kMonitoringMessageId, sequence, sequence > 0 ? sequence - 1 : 0};
  m.has_robot_info = true;
  m.robot_info = {true, 7, true, SafetyState::kNormal, {}, 7, true, OperationMode::kAutomatic, true,
                  ControlMode::kJointImpedance};
  m.robot_info.drive_state.fill(DriveState::kActive);
  m.has_monitor_data = true;
  MessageMonitorData& d = m.monitor_data;
  d.has_measured_joint_position = d.has_measured_torque = d.has_commanded_joint_position = true;
  d.has_commanded_torque = d.has_external_torque = d.has_timestamp = true;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) {
    d.measured_joint_position[k] = 0.1 * static_cast<double>(k) + 0.001;
    d.commanded_joint_position[k] = 0.1 * static_cast<double>(k);
    d.measured_torque[k] = 2.0 * static_cast<double>(k);
    d.external_torque[k] = -0.5 * static_cast<double>(k);
  }
  d.read_io_request_count = 1;
  d.read_io_request[0] = {name_of("Media.In1"), IOType::kBoolean, IODirection::kInput, true, 1, false, 0.0};
  d.timestamp = {1797272426, 123456789};
  m.has_connection_info = true;
  m.connection_info = {state, ConnectionQuality::kExcellent, true, 1, true, 1};
  if (state == SessionState::kCommandingWait || state == SessionState::kCommandingActive) {
    m.has_ipo_data = true;
    m.ipo_data.has_joint_position = true;
    m.ipo_data.joint_position = d.commanded_joint_position;
    m.ipo_data.has_client_command_mode = true;
    m.ipo_data.client_command_mode = mode;
    m.ipo_data.has_overlay_type = true;
    m.ipo_data.overlay_type = OverlayType::kJoint;
    m.ipo_data.has_tracking_performance = true;
    m.ipo_data.tracking_performance = 1.0;
  }
  m.requested_transformations_count = 1;
  m.requested_transformations[0].name = name_of("tool");
  m.requested_transformations[0].matrix_count = 12;
  m.requested_transformations[0].matrix[0] = 1.0;
  m.has_end_of_message_data = true;
  m.end_of_message_data = {true, 400, true, {true, -12345}};
  return m;
}

CommandMessage full_command() {
  CommandMessage c;
  c.header = {kCommandMessageId, 5, 1005};
  c.has_command_data = true;
  MessageCommandData& d = c.command_data;
  d.has_joint_position = d.has_cartesian_wrench_feed_forward = d.has_joint_torque = true;
  for (std::size_t k = 0; k < kIiwaJointCount; ++k) d.joint_position[k] = 0.1 * static_cast<double>(k);
  d.cartesian_wrench_feed_forward.element = {1, 2, 3, 0.1, 0.2, 0.3};
  d.cartesian_wrench_feed_forward.element_count = 6;
  d.joint_torque.fill(0.5);
  d.commanded_transformations_count = 1;
  d.commanded_transformations[0].name = name_of("goal");
  d.commanded_transformations[0].matrix_count = 12;
  d.commanded_transformations[0].has_timestamp = true;
  d.commanded_transformations[0].timestamp = {1, 2};
  d.write_io_request_count = 2;
  d.write_io_request[0] = {name_of("Gripper"), IOType::kDigital, IODirection::kOutput, true, 3, false, 0.0};
  d.write_io_request[1] = {name_of("Valve"), IOType::kAnalog, IODirection::kOutput, false, 0, true, 0.25};
  return c;
}

void iiwa_seeds(const std::filesystem::path& dir, const std::vector<concerto::test::GoldenDatagram>& golden) {
  for (std::size_t i = 0; i < golden.size(); ++i) {
    MonitoringMessage m;
    CommandMessage c;
    const bool ok = golden[i].is_monitoring()
                        ? decode_monitoring(golden[i].bytes.data(), golden[i].bytes.size(), m) == DecodeStatus::kOk
                        : decode_command(golden[i].bytes.data(), golden[i].bytes.size(), c) == DecodeStatus::kOk;
    expect(ok, golden[i].label);
    write_seed(dir, "golden_" + std::to_string(i), golden[i].bytes);
  }
  const SessionState states[] = {SessionState::kIdle, SessionState::kMonitoringWait, SessionState::kMonitoringReady,
                                 SessionState::kCommandingWait, SessionState::kCommandingActive};
  for (const SessionState state : states) {
    const Bytes bytes = encoded(full_monitoring(1000, state, ClientCommandMode::kTorque), encode_monitoring);
    MonitoringMessage m;
    expect(decode_monitoring(bytes.data(), bytes.size(), m) == DecodeStatus::kOk, "full monitoring");
    write_seed(dir, "monitoring_state_" + std::to_string(static_cast<int>(state)), bytes);
  }
  const Bytes command = encoded(full_command(), encode_command);
  CommandMessage c;
  expect(decode_command(command.data(), command.size(), c) == DecodeStatus::kOk, "full command");
  write_seed(dir, "command_every_field", command);
}

void lwr4_seeds(const std::filesystem::path& dir) {
  lwr4::Measurement m;
  m.header.send_sequence = 77;
  m.state = lwr4::State::kCommand;
  m.quality = lwr4::Quality::kPerfect;
  m.desired_measurement_period = m.desired_command_period = 0.002F;
  m.power = 0x7f;
  m.control = lwr4::ControlStrategy::kJointImpedance;
  for (std::size_t k = 0; k < 7; ++k) {
    m.measured_joint_position[k] = 0.1F * static_cast<float>(k);
    m.commanded_joint_position[k] = 0.1F * static_cast<float>(k);
    m.measured_joint_torque[k] = static_cast<float>(k);
  }
  Bytes bytes(lwr4::kMeasurementSize);
  expect(lwr4::encode_measurement(m, bytes.data(), bytes.size()) == lwr4::CodecStatus::kOk, "lwr4 measurement");
  lwr4::Measurement back;
  expect(lwr4::decode_measurement(bytes.data(), bytes.size(), back) == lwr4::CodecStatus::kOk, "lwr4 measurement");
  write_seed(dir, "measurement_command_mode", bytes);
  m.state = lwr4::State::kMonitor;
  m.quality = lwr4::Quality::kOk;
  expect(lwr4::encode_measurement(m, bytes.data(), bytes.size()) == lwr4::CodecStatus::kOk, "lwr4 measurement");
  write_seed(dir, "measurement_monitor_mode", bytes);
  lwr4::Command c;
  c.header.send_sequence = 78;
  c.header.reflected_sequence = 77;
  c.flags = lwr4::command_flags::kJointPosition | lwr4::command_flags::kJointStiffness;
  c.joint_position = m.commanded_joint_position;
  c.joint_stiffness.fill(1000.0F);
  Bytes command(lwr4::kCommandSize);
  expect(lwr4::encode_command(c, command.data(), command.size()) == lwr4::CodecStatus::kOk, "lwr4 command");
  lwr4::Command command_back;
  expect(lwr4::decode_command(command.data(), command.size(), command_back) == lwr4::CodecStatus::kOk, "lwr4 command");
  write_seed(dir, "command_joint_impedance", command);
}

// A session run: every state in the order the controller walks them, in each command mode.
void session_seeds(const std::filesystem::path& dir, const std::vector<concerto::test::GoldenDatagram>& golden) {
  const SessionState walk[] = {SessionState::kMonitoringWait, SessionState::kMonitoringReady,
                               SessionState::kCommandingWait, SessionState::kCommandingActive,
                               SessionState::kCommandingActive, SessionState::kMonitoringReady, SessionState::kIdle};
  for (const ClientCommandMode mode : {ClientCommandMode::kPosition, ClientCommandMode::kTorque,
                                       ClientCommandMode::kWrench}) {
    Bytes run;
    std::uint32_t sequence = 1000;
    for (const SessionState state : walk) {
      for (int i = 0; i < 3; ++i) {
        const Bytes datagram = encoded(full_monitoring(sequence++, state, mode), encode_monitoring);
        concerto::fuzz::append_session_record(run, datagram, 1 /* kPosition */, static_cast<std::uint8_t>(130 + i));
      }
    }
    write_seed(dir, "walk_mode_" + std::to_string(static_cast<int>(mode)), run);
  }
  // The walk again with the session fuzzer's outputs in the controller's IO configuration
  // (Gripper_Close a boolean output, Lamp listed as an input), so its writes are exercised.
  Bytes io_run;
  std::uint32_t sequence = 2000;
  for (const SessionState state : walk) {
    for (int i = 0; i < 3; ++i) {
      MonitoringMessage m = full_monitoring(sequence++, state, ClientCommandMode::kPosition);
      MessageMonitorData& d = m.monitor_data;
      d.read_io_request[d.read_io_request_count++] = {name_of("Gripper_Close"), IOType::kBoolean, IODirection::kOutput,
                                                      true, 0, false, 0.0};
      d.read_io_request[d.read_io_request_count++] = {name_of("Lamp"), IOType::kBoolean, IODirection::kInput, true, 1,
                                                      false, 0.0};
      const Bytes datagram = encoded(m, encode_monitoring);
      concerto::fuzz::append_session_record(io_run, datagram, 1 /* kPosition */, static_cast<std::uint8_t>(129 + i));
    }
  }
  write_seed(dir, "walk_with_outputs", io_run);
  Bytes golden_run;
  for (const concerto::test::GoldenDatagram& g : golden) {
    if (g.is_monitoring()) concerto::fuzz::append_session_record(golden_run, g.bytes, 1, 128);
  }
  if (!golden_run.empty()) write_seed(dir, "golden_monitoring", golden_run);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: fri_fuzz_seeds GOLDEN_FILE OUT_DIR\n";
    return 2;
  }
  std::vector<concerto::test::GoldenDatagram> golden;
  if (std::filesystem::exists(argv[1])) {
    golden = concerto::test::read_golden(argv[1]);
    if (golden.empty()) {
      std::cerr << "no datagrams in " << argv[1] << "\n";
      ++failures;
    }
  } else {
    std::cerr << "note: " << argv[1] << " is absent; seeds from the codecs only\n";
  }
  const std::filesystem::path out(argv[2]);
  iiwa_seeds(out / "fri_iiwa_fuzzer", golden);
  lwr4_seeds(out / "fri_lwr4_fuzzer");
  session_seeds(out / "fri_iiwa_session_fuzzer", golden);
  std::cout << "seeds written to " << out.string() << (failures == 0 ? "" : " with failures") << "\n";
  return failures == 0 ? 0 : 1;
}
