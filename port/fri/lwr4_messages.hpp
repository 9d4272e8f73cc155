// The two datagrams of KUKA FRI 1.0 (KRC and LWR4), as plain values: the measurement the
// KRC sends every cycle (916 bytes) and the command the remote side answers with (376
// bytes). Field meanings, units and offsets: ../shared/fri/WIRE.md section 2; the wire
// layout lives in lwr4_codec.cpp only.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace concerto::fri::lwr4 {

inline constexpr std::size_t kMeasurementSize = 916;  // bytes on the wire, exactly
inline constexpr std::size_t kCommandSize = 376;
inline constexpr std::uint16_t kMeasurementId = 0x2006;
inline constexpr std::uint16_t kCommandId = 0x1005;
inline constexpr int kJoints = 7;
inline constexpr std::uint16_t kDefaultPort = 49938;

enum class State : std::uint16_t { kOff = 0, kMonitor = 1, kCommand = 2 };
enum class Quality : std::uint16_t { kUnacceptable = 0, kBad = 1, kOk = 2, kPerfect = 3 };
enum class ControlStrategy : std::uint16_t { kOther = 0, kPosition = 1, kCartesianImpedance = 2, kJointImpedance = 3 };

// Which command fields the KRC uses; may change only in monitor mode.
namespace command_flags {
inline constexpr std::uint32_t kJointPosition = 0x1;
inline constexpr std::uint32_t kJointTorque = 0x4;
inline constexpr std::uint32_t kJointStiffness = 0x10;
inline constexpr std::uint32_t kJointDamping = 0x20;
inline constexpr std::uint32_t kCartesianPose = 0x100;
inline constexpr std::uint32_t kTcpWrench = 0x400;
inline constexpr std::uint32_t kCartesianStiffness = 0x1000;
inline constexpr std::uint32_t kCartesianDamping = 0x2000;
}  // namespace command_flags

struct Header {
  std::uint16_t send_sequence = 0;       // wraps at 2^16
  std::uint16_t reflected_sequence = 0;  // the other side's last send_sequence
  std::uint16_t packet_size = 0;         // bytes of the whole datagram
  std::uint16_t datagram_id = 0;
};

// Values exchanged with the KRL program.
struct KrlData {
  std::array<float, 16> real{};
  std::array<std::int32_t, 16> integer{};
  std::uint16_t boolean = 0;  // one bit per flag
};

struct Statistics {
  float answer_rate = 0.0F;  // 0..1
  float latency = 0.0F;      // s
  float jitter = 0.0F;       // s
  float miss_rate = 0.0F;    // 0..1
  std::uint32_t miss_counter = 0;
};

struct Measurement {
  Header header;
  KrlData krl;
  float timestamp = 0.0F;  // s
  State state = State::kOff;
  Quality quality = Quality::kUnacceptable;
  float desired_measurement_period = 0.0F;  // s
  float desired_command_period = 0.0F;      // s
  float safety_limits = 0.0F;
  Statistics statistics;
  std::uint16_t power = 0;  // one bit per drive
  ControlStrategy control = ControlStrategy::kOther;
  std::uint16_t error = 0;
  std::uint16_t warning = 0;
  std::array<float, kJoints> temperature{};
  std::array<float, kJoints> measured_joint_position{};  // rad
  std::array<float, 12> measured_cartesian_pose{};       // 3 x 4 row-major [R p], m
  std::array<float, kJoints> commanded_joint_position{};
  std::array<float, kJoints> commanded_joint_position_offset{};  // the FRI offset, rad
  std::array<float, 12> commanded_cartesian_pose{};
  std::array<float, 12> commanded_cartesian_pose_offset{};
  std::array<float, kJoints> measured_joint_torque{};            // N m
  std::array<float, kJoints> estimated_external_joint_torque{};  // N m
  std::array<float, 6> estimated_external_tcp_wrench{};  // as on the wire: Fx Fy Fz Tz Ty Tx (N, N m)
  std::array<float, 42> jacobian{};  // 6 x 7 row-major, as on the wire: rows X Y Z RZ RY RX
  std::array<float, 49> mass_matrix{};
  std::array<float, kJoints> gravity{};
};

struct Command {
  Header header;
  KrlData krl;
  std::uint32_t flags = 0;  // command_flags
  std::array<float, kJoints> joint_position{};  // rad
  std::array<float, 12> cartesian_pose{};
  std::array<float, kJoints> additional_joint_torque{};
  std::array<float, 6> additional_tcp_wrench{};  // wire order Fx Fy Fz Tz Ty Tx
  std::array<float, kJoints> joint_stiffness{};
  std::array<float, kJoints> joint_damping{};
  std::array<float, 6> cartesian_stiffness{};
  std::array<float, 6> cartesian_damping{};
};

}  // namespace concerto::fri::lwr4
