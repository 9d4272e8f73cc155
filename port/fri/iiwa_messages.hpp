// The Sunrise FRI 1.x (LBR iiwa) messages as plain fixed-capacity structs: the
// controller's FRIMonitoringMessage and the client's FRICommandMessage, field for field
// as ../shared/fri/WIRE.md section 1 lists them. Every optional field has a has_ flag
// (proto2 presence: a set field is sent even when 0); required fields have none. Repeated
// fields are arrays with a count. Angles in rad, torques in Nm, forces in N, times as
// the controller's clock (s + ns). Encoding and decoding live in iiwa_codec.hpp.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace concerto::fri {

inline constexpr std::uint32_t kMonitoringMessageId = 0x245142;
inline constexpr std::uint32_t kCommandMessageId = 0x34001;

inline constexpr std::size_t kIiwaJointCount = 7;
inline constexpr std::size_t kCartesianVectorCapacity = 6;  // a wrench: 3 forces, 3 torques
inline constexpr std::size_t kTransformationMatrixCapacity = 12;  // a 3x4 homogeneous matrix
inline constexpr std::size_t kMaxTransformations = 5;
inline constexpr std::size_t kMaxIOValues = 10;
inline constexpr std::size_t kMaxNameLength = 64;
inline constexpr std::size_t kMaxDatagramSize = 1500;  // bytes: one Ethernet MTU, no fragments

// The enums carry the wire values; the codec stores what it reads, so a value this
// version does not name survives a decode/encode round trip unchanged.
enum class SessionState : std::int32_t {
  kIdle = 0,
  kMonitoringWait = 1,
  kMonitoringReady = 2,
  kCommandingWait = 3,
  kCommandingActive = 4,
};

enum class ConnectionQuality : std::int32_t { kPoor = 0, kFair = 1, kGood = 2, kExcellent = 3 };

enum class SafetyState : std::int32_t { kNormal = 0, kStop0 = 1, kStop1 = 2, kStop2 = 3 };

enum class OperationMode : std::int32_t { kTest1 = 0, kTest2 = 1, kAutomatic = 2 };

enum class DriveState : std::int32_t { kOff = 0, kTransitioning = 1, kActive = 2 };

enum class ControlMode : std::int32_t { kPosition = 0, kCartesianImpedance = 1, kJointImpedance = 2, kNone = 3 };

enum class ClientCommandMode : std::int32_t { kNone = 0, kPosition = 1, kWrench = 2, kTorque = 3 };

enum class OverlayType : std::int32_t { kNone = 0, kJoint = 1, kCartesian = 2 };

enum class IOType : std::int32_t { kBoolean = 0, kDigital = 1, kAnalog = 2 };

enum class IODirection : std::int32_t { kInput = 0, kOutput = 1 };

// A protobuf string of at most kMaxNameLength bytes, not NUL-terminated.
struct BoundedName {
  std::array<char, kMaxNameLength> chars{};
  std::size_t length = 0;

  [[nodiscard]] constexpr std::string_view view() const noexcept { return {chars.data(), length}; }
};

struct MessageHeader {
  std::uint32_t message_identifier = 0;
  std::uint32_t sequence_counter = 0;
  std::uint32_t reflected_sequence_counter = 0;
};

struct ConnectionInfo {
  SessionState session_state = SessionState::kIdle;
  ConnectionQuality quality = ConnectionQuality::kPoor;
  bool has_send_period = false;
  std::uint32_t send_period = 0;  // ms between monitoring messages
  bool has_receive_multiplier = false;
  std::uint32_t receive_multiplier = 0;  // the client answers every n-th message
};

struct RobotInfo {
  bool has_number_of_joints = false;
  std::int32_t number_of_joints = 0;
  bool has_safety_state = false;
  SafetyState safety_state = SafetyState::kNormal;
  std::array<DriveState, kIiwaJointCount> drive_state{};
  std::size_t drive_state_count = 0;
  bool has_operation_mode = false;
  OperationMode operation_mode = OperationMode::kTest1;
  bool has_control_mode = false;
  ControlMode control_mode = ControlMode::kPosition;
};

// A JointValues message: when present on the wire it must hold exactly one value per
// joint, so it is a plain array and its presence is the has_ flag of the field using it.
using JointValues = std::array<double, kIiwaJointCount>;

struct TimeStamp {
  std::uint32_t sec = 0;
  std::uint32_t nanosec = 0;
};

struct CartesianVector {
  std::array<double, kCartesianVectorCapacity> element{};
  std::size_t element_count = 0;
};

struct Transformation {
  BoundedName name;
  std::array<double, kTransformationMatrixCapacity> matrix{};
  std::size_t matrix_count = 0;
  bool has_timestamp = false;
  TimeStamp timestamp;
};

struct FriIOValue {
  BoundedName name;
  IOType type = IOType::kBoolean;
  IODirection direction = IODirection::kInput;
  bool has_digital_value = false;
  std::uint64_t digital_value = 0;
  bool has_analog_value = false;
  double analog_value = 0.0;
};

struct MessageMonitorData {
  bool has_measured_joint_position = false;
  JointValues measured_joint_position{};  // rad
  bool has_measured_torque = false;
  JointValues measured_torque{};  // Nm
  bool has_commanded_joint_position = false;
  JointValues commanded_joint_position{};  // rad
  bool has_commanded_torque = false;
  JointValues commanded_torque{};  // Nm
  bool has_external_torque = false;
  JointValues external_torque{};  // Nm, the controller's estimate
  std::array<FriIOValue, kMaxIOValues> read_io_request{};
  std::size_t read_io_request_count = 0;
  bool has_timestamp = false;
  TimeStamp timestamp;
};

struct MessageIpoData {
  bool has_joint_position = false;
  JointValues joint_position{};  // rad, the interpolator's set point
  bool has_client_command_mode = false;
  ClientCommandMode client_command_mode = ClientCommandMode::kNone;
  bool has_overlay_type = false;
  OverlayType overlay_type = OverlayType::kNone;
  bool has_tracking_performance = false;
  double tracking_performance = 0.0;  // 0..1
};

struct MessageCommandData {
  bool has_joint_position = false;
  JointValues joint_position{};  // rad
  bool has_cartesian_wrench_feed_forward = false;
  CartesianVector cartesian_wrench_feed_forward;  // N, Nm
  bool has_joint_torque = false;
  JointValues joint_torque{};  // Nm
  std::array<Transformation, kMaxTransformations> commanded_transformations{};
  std::size_t commanded_transformations_count = 0;
  std::array<FriIOValue, kMaxIOValues> write_io_request{};
  std::size_t write_io_request_count = 0;
};

struct Checksum {
  bool has_crc32 = false;
  std::int32_t crc32 = 0;
};

struct MessageEndOf {
  bool has_message_length = false;
  std::int32_t message_length = 0;
  bool has_message_checksum = false;
  Checksum message_checksum;
};

struct MonitoringMessage {
  MessageHeader header;
  bool has_robot_info = false;
  RobotInfo robot_info;
  bool has_monitor_data = false;
  MessageMonitorData monitor_data;
  bool has_connection_info = false;
  ConnectionInfo connection_info;
  bool has_ipo_data = false;
  MessageIpoData ipo_data;
  std::array<Transformation, kMaxTransformations> requested_transformations{};
  std::size_t requested_transformations_count = 0;
  bool has_end_of_message_data = false;
  MessageEndOf end_of_message_data;
};

struct CommandMessage {
  MessageHeader header;
  bool has_command_data = false;
  MessageCommandData command_data;
  bool has_end_of_message_data = false;
  MessageEndOf end_of_message_data;
};

}  // namespace concerto::fri
