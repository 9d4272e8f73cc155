// Encode and decode time per FRI datagram (target <= 1 us each on this kind of machine,
// issue 6): the FRI 1.0 (LWR4) measurement and command.
#include <array>
#include <cstdint>
#include <random>

#include <benchmark/benchmark.h>

#include "fri/lwr4_codec.hpp"

namespace {

using namespace concerto::fri::lwr4;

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

}  // namespace

BENCHMARK_MAIN();
