// Encode and decode time per FRI datagram (target <= 1 us each on this kind of machine,
// issue 6): the FRI 1.0 (LWR4) measurement and command, and the Sunrise FRI (iiwa)
// monitoring message (as in a commanding session: monitor and ipo data, 7 joints each) and
// position command.
#include <array>
#include <cstdint>
#include <random>

#include <benchmark/benchmark.h>

#include "fri/iiwa_codec.hpp"
#include "fri/lwr4_codec.hpp"

namespace {

using namespace concerto::fri::lwr4;
namespace iiwa = concerto::fri;

// A measurement with every float field set, as the KRC sends it.
Measurement sample_measurement() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0F, 1.0F);
  Measurement m;
  m.header.send_sequence = 17;
  m.state = State::kCommand;
  m.quality = Quality::kPerfect;
  m.control = ControlStrategy::kJointImpedance;
  for (float& v : m.krl.real) v = u(rng);
  for (float& v : m.measured_joint_position) v = u(rng);
  for (float& v : m.measured_cartesian_pose) v = u(rng);
  for (float& v : m.commanded_joint_position) v = u(rng);
  for (float& v : m.measured_joint_torque) v = u(rng);
  for (float& v : m.estimated_external_joint_torque) v = u(rng);
  for (float& v : m.estimated_external_tcp_wrench) v = u(rng);
  for (float& v : m.jacobian) v = u(rng);
  for (float& v : m.mass_matrix) v = u(rng);
  return m;
}

void Lwr4DecodeMeasurement(benchmark::State& state) {
  std::array<std::uint8_t, kMeasurementSize> bytes{};
  if (encode_measurement(sample_measurement(), bytes.data(), bytes.size()) != CodecStatus::kOk) state.SkipWithError("encode");
  Measurement m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    const CodecStatus s = decode_measurement(bytes.data(), bytes.size(), m);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(Lwr4DecodeMeasurement);

void Lwr4EncodeMeasurement(benchmark::State& state) {
  const Measurement m = sample_measurement();
  std::array<std::uint8_t, kMeasurementSize> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(m);
    const CodecStatus s = encode_measurement(m, bytes.data(), bytes.size());
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(bytes.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Lwr4EncodeMeasurement);

void Lwr4EncodeCommand(benchmark::State& state) {
  Command c;
  c.flags = command_flags::kJointPosition;
  for (std::size_t j = 0; j < c.joint_position.size(); ++j) c.joint_position[j] = 0.1F * static_cast<float>(j);
  std::array<std::uint8_t, kCommandSize> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    const CodecStatus s = encode_command(c, bytes.data(), bytes.size());
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(bytes.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(Lwr4EncodeCommand);

void Lwr4DecodeCommand(benchmark::State& state) {
  Command c;
  c.flags = command_flags::kJointPosition;
  std::array<std::uint8_t, kCommandSize> bytes{};
  if (encode_command(c, bytes.data(), bytes.size()) != CodecStatus::kOk) state.SkipWithError("encode");
  Command out;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    const CodecStatus s = decode_command(bytes.data(), bytes.size(), out);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(out);
  }
}
BENCHMARK(Lwr4DecodeCommand);

iiwa::MonitoringMessage sample_monitoring() {
  iiwa::MonitoringMessage m;
  m.header.message_identifier = iiwa::kMonitoringMessageId;
  m.header.sequence_counter = 1025;
  m.has_robot_info = true;
  m.robot_info.has_number_of_joints = true;
  m.robot_info.number_of_joints = 7;
  m.robot_info.drive_state_count = 7;
  m.robot_info.drive_state.fill(iiwa::DriveState::kActive);
  m.has_monitor_data = true;
  iiwa::MessageMonitorData& d = m.monitor_data;
  d.has_measured_joint_position = d.has_measured_torque = d.has_commanded_joint_position = true;
  d.has_commanded_torque = d.has_external_torque = d.has_timestamp = true;
  for (std::size_t j = 0; j < 7; ++j) {
    d.measured_joint_position[j] = d.commanded_joint_position[j] = 0.1 * static_cast<double>(j);
    d.measured_torque[j] = d.external_torque[j] = 0.5 * static_cast<double>(j);
  }
  m.has_connection_info = true;
  m.connection_info.session_state = iiwa::SessionState::kCommandingActive;
  m.connection_info.quality = iiwa::ConnectionQuality::kExcellent;
  m.has_ipo_data = true;
  m.ipo_data.has_joint_position = true;
  m.ipo_data.joint_position = d.commanded_joint_position;
  return m;
}

void IiwaDecodeMonitoring(benchmark::State& state) {
  std::array<std::uint8_t, iiwa::kMaxDatagramSize> bytes{};
  const iiwa::EncodeResult encoded = iiwa::encode_monitoring(sample_monitoring(), bytes.data(), bytes.size());
  if (!encoded.ok()) state.SkipWithError("encode");
  iiwa::MonitoringMessage m;
  for (auto _ : state) {
    benchmark::DoNotOptimize(bytes.data());
    const iiwa::DecodeStatus s = iiwa::decode_monitoring(bytes.data(), encoded.size, m);
    benchmark::DoNotOptimize(s);
    benchmark::DoNotOptimize(m);
  }
  state.counters["bytes"] = static_cast<double>(encoded.size);
}
BENCHMARK(IiwaDecodeMonitoring);

void IiwaEncodeCommand(benchmark::State& state) {
  iiwa::CommandMessage c;
  c.header.message_identifier = iiwa::kCommandMessageId;
  c.has_command_data = true;
  c.command_data.has_joint_position = true;
  for (std::size_t j = 0; j < 7; ++j) c.command_data.joint_position[j] = 0.1 * static_cast<double>(j);
  std::array<std::uint8_t, iiwa::kMaxDatagramSize> bytes{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(c);
    const iiwa::EncodeResult r = iiwa::encode_command(c, bytes.data(), bytes.size());
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(IiwaEncodeCommand);

}  // namespace

BENCHMARK_MAIN();
