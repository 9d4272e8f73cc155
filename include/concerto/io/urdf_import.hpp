// URDF import: the serial chain from a named base link to a named tip link of any URDF
// (parsed by urdfdom) into a SerialChain with its joint limits, accelerations from a yaml.
#pragma once

// not RT: importing a URDF allocates (strings, the parsed model, the yaml tree); call it at
// configuration time, or offline through the concerto-urdf tool (a constexpr header).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "concerto/kinematics/serial_chain.hpp"

namespace concerto::io {

// Capacity of an imported chain, counting fixed segments (one per URDF joint on the path
// from the base to the tip), as a chain file's (kChainFileMaxSegments), so a chain printed
// as a table always reads back.
inline constexpr int kUrdfMaxSegments = 32;
// A URDF file above this is refused before it is parsed: a robot description is tens of
// KiB (meshes are separate files); 16 MiB leaves room for generated ones with inline
// comments and still bounds what a wrong path (a log, an image) can cost.
inline constexpr std::int64_t kUrdfMaxBytes = std::int64_t{16} << 20;
// A joint_limits.yaml above this is refused before it is read (a few KiB per robot).
inline constexpr std::int64_t kJointLimitsMaxBytes = std::int64_t{1} << 20;

// What the import reports. Every error comes with a message naming the file and the link,
// joint or yaml line concerned.
enum class UrdfStatus : std::uint8_t {
  kOk,
  kFileNotFound,        // no file at the URDF's or the yaml's path
  kFileUnreadable,      // not a regular file, reading it failed, or above its size cap
  kParseError,          // the URDF is not a URDF urdfdom accepts (XML, structure, numbers)
  kLinkNotFound,        // the base or the tip link is not in the model
  kTipNotBelowBase,     // the tip is the base, or the base is not among the tip's ancestors
  kTooManySegments,     // more than kUrdfMaxSegments joints on the path
  kTooManyJoints,       // more moving joints on the path than the caller's capacity
  kUnsupportedJoint,    // a floating, planar, mimic or unknown-type joint on the path
  kBadJoint,            // a joint on the path with a zero axis, NaN, reversed or negative limits
  kNoMovingJoint,       // the path holds fixed joints only
  kLimitsParseError,    // the joint_limits.yaml does not parse or is not in the ros2_control form
  kBadLimit,            // an acceleration limit that is not a number, NaN, or not positive
  kMissingLimit,        // a moving joint without a velocity or acceleration limit, limits wanted
  kUnknownJoint,        // an explicit acceleration names a joint that is not on the path
};

[[nodiscard]] const char* to_string(UrdfStatus status) noexcept;

// Whether the chain must carry every limit. kRequired (the default): each moving joint on
// the path needs a velocity limit (URDF <limit velocity=...>, which urdfdom requires for
// revolute and prismatic joints but not for continuous ones) and an acceleration limit
// (the yaml or UrdfChainRequest::acceleration_max), and one missing is kMissingLimit naming
// the joint: there is never a silent default. kNotWanted: the caller says it will not use
// them (kinematics only): a missing velocity is +inf and no accelerations are read.
enum class LimitsWanted : std::uint8_t { kRequired, kNotWanted };

// What to import.
//   joint_limits_file: a ros2_control joint_limits.yaml, either
//       joint_limits:
//         <joint name>: {has_acceleration_limits: true, max_acceleration: 5.0, ...}
//     or the same map under <node>: ros__parameters: (a ROS 2 parameter file). Only the
//     accelerations are taken (rad/s^2 or m/s^2): a joint whose has_acceleration_limits is
//     not true has none, as ros2_control reads it. Positions and velocities come from the
//     URDF, which is the robot's description; entries for joints not on the path are ignored.
//   acceleration_max: explicit accelerations by URDF joint name; they win over the file. A
//     name that is not a moving joint on the path is kUnknownJoint (a typo must not pass).
//   max_joints: the capacity the chain is meant for (ChainKinematics<kMaxDof>'s kMaxDof);
//     more moving joints on the path are kTooManyJoints.
struct UrdfChainRequest {
  std::string base_link;  // not RT
  std::string tip_link;  // not RT
  std::filesystem::path joint_limits_file;  // empty: none
  std::vector<std::pair<std::string, double>> acceleration_max;  // not RT
  LimitsWanted limits = LimitsWanted::kRequired;
  int max_joints = kUrdfMaxSegments;
};

// The imported chain: chain->segments[i] is URDF joint names[i] on the path from the base to
// the tip (fixed ones included, in URDF convention, as in a chain table); its origin rpy is
// recovered from urdfdom's quaternion. The limits have the shape the robots in board/robots
// carry: lower, upper and velocity in each moving segment (rad, rad/s; m, m/s), a continuous
// joint as a revolute one with lower -inf and upper +inf (as the chain-table reader stores
// it), and acceleration_max[j] for moving joint j (empty when limits are not wanted), so
// that task::JointLimits is filled from joint(j)->lower, ->upper, ->velocity and
// acceleration_max[j] (board/cell/dual_arm_cell.cpp does it for the board's robots).
// continuous[j] says whether moving joint j is a URDF continuous joint.
struct UrdfChainResult {
  UrdfStatus status = UrdfStatus::kOk;
  std::optional<SerialChain<kUrdfMaxSegments>> chain;
  std::vector<std::string> names;         // one per segment: the URDF joint's name (not RT)
  std::vector<std::string> joint_names;   // one per moving joint, in joint order (not RT)
  std::vector<double> acceleration_max;   // rad/s^2 or m/s^2, one per moving joint (not RT)
  std::vector<bool> continuous;           // one per moving joint (not RT)
  std::string robot_name;                 // the URDF <robot name=...> (not RT)
  std::string error;  // "<source>: <reason>" ("<source>:<line>: <reason>" for the yaml) (not RT)

  [[nodiscard]] bool ok() const noexcept { return status == UrdfStatus::kOk; }
};

// urdfdom reports its parse errors through console_bridge's process-wide output handler; the
// import installs its own for the duration of the parse to carry them into `error`, so do not
// import on two threads at once (nor while another thread swaps that handler).
//
// Imports from the URDF file at `path` (`source` in messages is the path as given).
[[nodiscard]] UrdfChainResult read_urdf_chain(const std::filesystem::path& path, const UrdfChainRequest& request);
// Imports from URDF text; `source` names it in messages.
[[nodiscard]] UrdfChainResult parse_urdf_chain(const std::string& urdf, const UrdfChainRequest& request,  // not RT
                                               const std::string& source = "<urdf>");  // not RT

}  // namespace concerto::io
