// Per-cycle cost of an FRI client (ns per cycle), from the received bytes to the reply's
// bytes, with the arm being commanded: the Sunrise FRI (iiwa) session in COMMANDING_ACTIVE
// and the FRI 1.0 (LWR4) session in command mode with every drive powered, each decoding
// the controller's datagram, accepting it, guarding the controller's next position and
// encoding the reply. The set point moves every cycle by less than max_step and stays
// inside the limits, so every reply takes the real path (kAsCommanded, checked each cycle)
// rather than a rejection or a clamp. A third benchmark is one update of the iiwa's flange
// wrench estimator, which a force-controlled cycle adds on top of the session.
#include <array>
#include <cstddef>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <Eigen/SVD>
#include <benchmark/benchmark.h>

#include "concerto/kinematics/chain_kinematics.hpp"
#include "concerto/sensing/flange_wrench_estimator.hpp"
#include "fri/iiwa_codec.hpp"
#include "fri/iiwa_session.hpp"
#include "fri/little_endian.hpp"
#include "fri/lwr4_codec.hpp"
#include "fri/lwr4_session.hpp"
#include "fri/protobuf_wire.hpp"
#include "concerto/robots/kuka_iiwa14.hpp"
#include "concerto/robots/kuka_lwr4.hpp"

namespace {

using namespace concerto;

constexpr std::int64_t kMs = 1'000'000;  // ns, one FRI send period at 1 kHz

// The arm's pose in every benchmark (rad, joints 1..7): inside both arms' limits by more
// than the set point's swing, and away from the iiwa's singularities (checked below).
constexpr std::array<double, 7> kArmPose{0.2, 0.5, -0.3, -1.1, 0.4, 0.9, -0.2};

// The controller's set point: a triangle wave about the pose where commanding began, up by
// kStepRad per cycle for kHalfPeriodCycles cycles, then down as many. Every reply moves
// each joint by one step (a quarter of max_step) and the swing (0.1 rad) never reaches a
// limit, so no guard ever changes the command.
class TriangleSetPoint {
 public:
  static constexpr double kStepRad = 0.0005;
  static constexpr int kHalfPeriodCycles = 200;

  // The next cycle's offset from the start pose (rad).
  double next() noexcept {
    phase_ = phase_ + 1 == 2 * kHalfPeriodCycles ? 0 : phase_ + 1;
    const int steps_up = phase_ <= kHalfPeriodCycles ? phase_ : 2 * kHalfPeriodCycles - phase_;
    return kStepRad * steps_up;
  }

 private:
  int phase_ = 0;
};

constexpr double kMaxStepRad = 4 * TriangleSetPoint::kStepRad;

// ---- Sunrise FRI (iiwa) ----------------------------------------------------------------

// What the controller sends while the client commands: robot, monitor, connection and IPO
// data, 7 joints in each joint field, every counter and time stamp set.
fri::MonitoringMessage commanding_active_monitoring() {
  fri::MonitoringMessage m;
  m.header.message_identifier = fri::kMonitoringMessageId;
  m.has_robot_info = true;
  fri::RobotInfo& robot = m.robot_info;
  robot.has_number_of_joints = true;
  robot.number_of_joints = fri::iiwa::kJoints;
  robot.has_safety_state = true;
  robot.safety_state = fri::SafetyState::kNormal;
  robot.drive_state.fill(fri::DriveState::kActive);
  robot.drive_state_count = fri::kIiwaJointCount;
  robot.has_operation_mode = true;
  robot.operation_mode = fri::OperationMode::kAutomatic;
  robot.has_control_mode = true;
  robot.control_mode = fri::ControlMode::kPosition;
  m.has_monitor_data = true;
  fri::MessageMonitorData& d = m.monitor_data;
  d.has_measured_joint_position = d.has_measured_torque = d.has_commanded_joint_position = true;
  d.has_commanded_torque = d.has_external_torque = d.has_timestamp = true;
  for (std::size_t k = 0; k < fri::kIiwaJointCount; ++k) {
    d.measured_joint_position[k] = kArmPose[k] + 1e-4;  // rad: a tracking error of 0.1 mrad
    d.commanded_joint_position[k] = kArmPose[k];
    d.measured_torque[k] = 12.0 - 1.5 * static_cast<double>(k);  // N m, mostly gravity
    d.commanded_torque[k] = d.measured_torque[k];
    d.external_torque[k] = 0.05 * static_cast<double>(k) - 0.1;  // N m, sensor offsets
  }
  d.timestamp = {1'700'000'000, 123'456'789};
  m.has_connection_info = true;
  m.connection_info = {fri::SessionState::kCommandingActive, fri::ConnectionQuality::kExcellent, true, 1, true, 1};
  m.has_ipo_data = true;
  fri::MessageIpoData& ipo = m.ipo_data;
  ipo.has_joint_position = true;
  ipo.joint_position = kArmPose;
  ipo.has_client_command_mode = true;
  ipo.client_command_mode = fri::ClientCommandMode::kPosition;
  ipo.has_overlay_type = true;
  ipo.overlay_type = fri::OverlayType::kJoint;
  ipo.has_tracking_performance = true;
  ipo.tracking_performance = 1.0;
  return m;
}

// A monitoring datagram encoded once whose sequenceCounter is then rewritten in place each
// cycle. The session drops a counter that is not newer than the last one (serial
// arithmetic), so every cycle needs a fresh one; re-encoding the whole message would time
// the controller's encoder too, and a ring of pre-encoded datagrams goes back by its length
// at every wrap, which the session takes for a duplicate (within kReorderWindow) or a
// controller restart (beyond). The counter is a varint, and every value in
// [2^28, 2^32) takes exactly 5 bytes: inside that range a new counter overwrites the old
// one without moving any other byte: 5 byte stores per cycle instead of an encoding.
class IiwaMonitoringStream {
 public:
  static constexpr std::uint32_t kFirstCounter = 1u << 28;
  static constexpr std::uint32_t kLastCounter = 0xFFFF'FFFFu;
  static constexpr std::size_t kCounterBytes = 5;

  // Encodes `m` and finds its counter's bytes: the only bytes that differ between the
  // encodings with the first and the last counter of the range, which must be 5 adjacent
  // ones. False if they are not, or if the datagram does not decode back to `m`'s counter.
  bool prepare(fri::MonitoringMessage m) noexcept {
    m.header.sequence_counter = kLastCounter;
    const fri::EncodeResult last = fri::encode_monitoring(m, bytes_.data(), bytes_.size());
    const std::array<std::uint8_t, fri::kMaxDatagramSize> last_bytes = bytes_;
    m.header.sequence_counter = kFirstCounter;
    const fri::EncodeResult first = fri::encode_monitoring(m, bytes_.data(), bytes_.size());
    if (!last.ok() || !first.ok() || last.size != first.size) return false;
    size_ = first.size;
    std::size_t begin = 0;
    while (begin < size_ && bytes_[begin] == last_bytes[begin]) ++begin;
    std::size_t end = size_;
    while (end > begin && bytes_[end - 1] == last_bytes[end - 1]) --end;
    if (end - begin != kCounterBytes) return false;
    counter_offset_ = begin;
    next_counter_ = kFirstCounter;
    fri::MonitoringMessage check;
    const std::uint8_t* probe = next();
    return fri::decode_monitoring(probe, size_, check) == fri::DecodeStatus::kOk &&
           check.header.sequence_counter == kFirstCounter;
  }

  // The datagram with the next counter (one more than the last one handed out).
  const std::uint8_t* next() noexcept {
    fri::WireWriter counter(bytes_.data() + counter_offset_, kCounterBytes);
    (void)counter.write_varint(next_counter_++);
    return bytes_.data();
  }

  [[nodiscard]] std::size_t size() const noexcept { return size_; }
  // Cycles the range holds before the counter would need a 6th byte (Google Benchmark
  // stops at 10^9 iterations, well inside it).
  static constexpr std::uint64_t kCycles = std::uint64_t{kLastCounter} - kFirstCounter;

 private:
  std::array<std::uint8_t, fri::kMaxDatagramSize> bytes_{};
  std::size_t size_ = 0;
  std::size_t counter_offset_ = 0;
  std::uint32_t next_counter_ = kFirstCounter;
};

fri::iiwa::SessionConfig iiwa_config() {
  fri::iiwa::SessionConfig c;
  for (int j = 0; j < fri::iiwa::kJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    c.lower_limit[k] = robots::kKukaIiwa14.joint(j)->lower;
    c.upper_limit[k] = robots::kKukaIiwa14.joint(j)->upper;
  }
  c.max_step = kMaxStepRad;
  c.max_torque.fill(50.0);  // N m; unused in POSITION mode
  return c;
}

// One client cycle of the iiwa in COMMANDING_ACTIVE (ns): the counter patch, on_datagram
// (decode and accept), the next set point, make_reply (step and limit guards) and the
// reply's encoding. The first cycle starts commanding from the IPO position, like the
// real session's first COMMANDING_ACTIVE message.
void BM_IiwaSessionCycle(benchmark::State& state) {
  const fri::iiwa::SessionConfig config = iiwa_config();
  IiwaMonitoringStream stream;
  if (fri::iiwa::validate(config) != fri::iiwa::ConfigStatus::kOk) {
    state.SkipWithError("invalid session configuration");
    return;
  }
  if (!stream.prepare(commanding_active_monitoring())) {
    state.SkipWithError("the sequenceCounter is not 5 patchable bytes of the datagram");
    return;
  }
  if (static_cast<std::uint64_t>(state.max_iterations) > IiwaMonitoringStream::kCycles) {
    state.SkipWithError("more iterations than 5-byte sequence counters");
    return;
  }
  fri::iiwa::Session session(config);
  JointCommand<fri::iiwa::kJoints> desired;
  desired.mode = CommandMode::kPosition;
  TriangleSetPoint set_point;
  fri::CommandMessage reply;
  std::array<std::uint8_t, fri::kMaxDatagramSize> reply_bytes{};
  std::size_t reply_size = 0;
  std::int64_t now_ns = 0;
  for (auto _ : state) {
    now_ns += kMs;
    const fri::iiwa::MessageNote message = session.on_datagram(stream.next(), stream.size(), now_ns);
    const double offset = set_point.next();
    for (std::size_t k = 0; k < fri::kIiwaJointCount; ++k) desired.position[k] = kArmPose[k] + offset;
    const fri::iiwa::ReplyNote note = session.make_reply(desired, reply);
    const fri::EncodeResult encoded = fri::encode_command(reply, reply_bytes.data(), reply_bytes.size());
    if (message != fri::iiwa::MessageNote::kReplyDue || note != fri::iiwa::ReplyNote::kAsCommanded || !encoded.ok()) {
      state.SkipWithError(message != fri::iiwa::MessageNote::kReplyDue ? fri::iiwa::to_string(message)
                          : note != fri::iiwa::ReplyNote::kAsCommanded  ? fri::iiwa::to_string(note)
                                                                      : fri::to_string(encoded.status));
      break;
    }
    reply_size = encoded.size;
    benchmark::DoNotOptimize(reply_bytes.data());
    benchmark::ClobberMemory();
  }
  state.counters["monitoring_bytes"] = static_cast<double>(stream.size());
  state.counters["command_bytes"] = static_cast<double>(reply_size);
}
BENCHMARK(BM_IiwaSessionCycle);

// ---- FRI 1.0 (LWR4) --------------------------------------------------------------------

// What the KRC sends in command mode with every drive powered: every field set, the
// commanded position (plus the FRI offset) at the arm's pose.
fri::lwr4::Measurement command_mode_measurement() {
  using namespace fri::lwr4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> noise(-0.01F, 0.01F);
  Measurement m;
  m.state = State::kCommand;
  m.quality = Quality::kPerfect;
  m.control = ControlStrategy::kJointImpedance;
  m.power = static_cast<std::uint16_t>((1u << kJoints) - 1u);  // one bit per drive
  m.timestamp = 1234.5F;
  m.desired_measurement_period = m.desired_command_period = 0.001F;
  m.statistics = {1.0F, 0.0002F, 0.00001F, 0.0F, 0};
  for (float& v : m.krl.real) v = noise(rng);
  for (std::size_t k = 0; k < static_cast<std::size_t>(kJoints); ++k) {
    m.temperature[k] = 35.0F;
    m.measured_joint_position[k] = static_cast<float>(kArmPose[k]) + noise(rng);
    m.commanded_joint_position[k] = static_cast<float>(kArmPose[k]);
    m.measured_joint_torque[k] = 10.0F + noise(rng);
    m.estimated_external_joint_torque[k] = noise(rng);
    m.gravity[k] = 10.0F;
  }
  for (float& v : m.measured_cartesian_pose) v = noise(rng);
  for (float& v : m.commanded_cartesian_pose) v = noise(rng);
  for (float& v : m.estimated_external_tcp_wrench) v = noise(rng);
  for (float& v : m.jacobian) v = noise(rng);
  for (float& v : m.mass_matrix) v = noise(rng);
  return m;
}

// WIRE.md section 2: the header's u16 sendSeqCount at byte 0. The session's stale check
// is 16-bit serial arithmetic, so one more each cycle is always newer, across the wrap too.
constexpr std::size_t kLwr4SendSequenceOffset = 0;

fri::lwr4::SessionConfig lwr4_config() {
  fri::lwr4::SessionConfig c;
  for (int j = 0; j < fri::lwr4::kJoints; ++j) {
    const auto k = static_cast<std::size_t>(j);
    c.lower_limit[k] = robots::kKukaLwr4.joint(j)->lower;
    c.upper_limit[k] = robots::kKukaLwr4.joint(j)->upper;
  }
  c.max_step = kMaxStepRad;
  return c;
}

// One remote-side cycle of the LWR4 in command mode (ns): the counter patch, decoding the
// 916-byte measurement, on_measurement, the next set point, make_reply (step and limit
// guards) and encoding the 376-byte command.
void BM_Lwr4SessionCycle(benchmark::State& state) {
  using namespace fri::lwr4;
  std::array<std::uint8_t, kMeasurementSize> measurement_bytes{};
  const Measurement sent = command_mode_measurement();
  Measurement decoded;
  if (encode_measurement(sent, measurement_bytes.data(), measurement_bytes.size()) != CodecStatus::kOk ||
      decode_measurement(measurement_bytes.data(), measurement_bytes.size(), decoded) != CodecStatus::kOk) {
    state.SkipWithError("measurement does not round-trip");
    return;
  }
  fri::store_u16(measurement_bytes.data() + kLwr4SendSequenceOffset, 0xBEEF);
  if (decode_measurement(measurement_bytes.data(), measurement_bytes.size(), decoded) != CodecStatus::kOk ||
      decoded.header.send_sequence != 0xBEEF) {
    state.SkipWithError("sendSeqCount is not at the offset patched");
    return;
  }
  Session session(lwr4_config());
  // Start where the KRC holds the arm: the mirror, cmdJntPos + cmdJntPosFriOffset.
  std::array<double, kJoints> start{};
  for (std::size_t k = 0; k < start.size(); ++k) {
    start[k] = static_cast<double>(sent.commanded_joint_position[k]) + sent.commanded_joint_position_offset[k];
  }
  JointCommand<kJoints> desired;
  desired.mode = CommandMode::kPosition;
  TriangleSetPoint set_point;
  Command reply;
  std::array<std::uint8_t, kCommandSize> command_bytes{};
  std::uint16_t sequence = 0;
  std::int64_t now_ns = 0;
  for (auto _ : state) {
    now_ns += kMs;
    fri::store_u16(measurement_bytes.data() + kLwr4SendSequenceOffset, ++sequence);
    const CodecStatus in = decode_measurement(measurement_bytes.data(), measurement_bytes.size(), decoded);
    session.on_measurement(decoded, now_ns);
    const bool due = session.reply_due();
    const double offset = set_point.next();
    for (std::size_t k = 0; k < start.size(); ++k) desired.position[k] = start[k] + offset;
    const ReplyNote note = session.make_reply(desired, reply);
    const CodecStatus out = encode_command(reply, command_bytes.data(), command_bytes.size());
    if (in != CodecStatus::kOk || !due || note != ReplyNote::kAsCommanded || out != CodecStatus::kOk) {
      state.SkipWithError(in != CodecStatus::kOk                ? to_string(in)
                          : !due                                ? "measurement dropped as stale"
                          : note != ReplyNote::kAsCommanded     ? "reply not as commanded"
                                                                : to_string(out));
      break;
    }
    benchmark::DoNotOptimize(command_bytes.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Lwr4SessionCycle);

// ---- Flange wrench estimation (iiwa14) -------------------------------------------------

// Seeded torque samples cycled through in the timed loop (a power of two: the index wraps
// with a mask), so every update sees new torques and nothing is folded at compile time.
constexpr std::size_t kTorqueSamples = 64;

// One FlangeWrenchEstimator<7> update (ns) after its tare: the bias removed, the damped
// pseudo-inverse (J J' + lambda^2 I, a 6 x 6 Cholesky), the rotation into flange
// coordinates and the low-pass. The Jacobian and the flange rotation come from the iiwa14's
// chain kinematics at kArmPose and are re-read every cycle (DoNotOptimize), as they would
// be after the kinematics update of a real cycle; that update itself is not timed here.
void BM_FlangeWrenchEstimate(benchmark::State& state) {
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Vector7 = Eigen::Matrix<double, 7, 1>;
  ChainKinematics<7> kinematics;
  if (kinematics.configure(robots::kKukaIiwa14) != ChainStatus::kOk) {
    state.SkipWithError("iiwa14 chain does not configure");
    return;
  }
  kinematics.update(Eigen::Map<const Eigen::Matrix<double, 7, 1>>(kArmPose.data()));
  Eigen::Matrix<double, 6, 7> jacobian = kinematics.flange_jacobian();
  Eigen::Matrix3d rotation = kinematics.flange().rotation;
  // Away from singularities as the estimator's accuracy bound defines it: s_min >= 0.1 m.
  if (Eigen::JacobiSVD<Eigen::Matrix<double, 6, 7>>(jacobian).singularValues()(5) < 0.1) {
    state.SkipWithError("kArmPose is near a singularity of the iiwa14");
    return;
  }

  FlangeWrenchEstimatorSettings settings;
  settings.sample_period_s = 0.001;  // s, the FRI cycle at 1 kHz
  FlangeWrenchEstimator<7> estimator;
  if (estimator.configure(settings) != FlangeWrenchConfigStatus::kOk) {
    state.SkipWithError("estimator settings rejected");
    return;
  }
  Vector7 rest_torque;  // N m: the sensor offsets the tare removes
  rest_torque << -0.1, -0.05, 0.0, 0.05, 0.1, 0.15, 0.2;
  std::int64_t stamp_ns = 0;
  while (!estimator.tared()) {
    stamp_ns += kMs;
    (void)estimator.update(rest_torque, jacobian, rotation, stamp_ns);
  }

  // Contact wrenches in base coordinates up to 20 N and 2 N m per axis, as joint torques.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> force(-20.0, 20.0);
  std::uniform_real_distribution<double> moment(-2.0, 2.0);
  std::array<Vector7, kTorqueSamples> torques;
  for (Vector7& tau : torques) {
    Vector6 wrench;
    wrench << force(rng), force(rng), force(rng), moment(rng), moment(rng), moment(rng);
    tau = rest_torque + jacobian.transpose() * wrench;
  }

  std::size_t sample = 0;
  for (auto _ : state) {
    stamp_ns += kMs;
    sample = (sample + 1) & (kTorqueSamples - 1);
    benchmark::DoNotOptimize(jacobian);
    benchmark::DoNotOptimize(rotation);
    FlangeWrenchEstimate estimate = estimator.update(torques[sample], jacobian, rotation, stamp_ns);
    if (estimate.status != FlangeWrenchStatus::kOk) {
      state.SkipWithError(to_string(estimate.status));
      break;
    }
    benchmark::DoNotOptimize(estimate);
  }
}
BENCHMARK(BM_FlangeWrenchEstimate);

}  // namespace

BENCHMARK_MAIN();
