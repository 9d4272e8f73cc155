// What the robot carries past its wrench sensor, as configuration: the payload's mass and
// centre of mass, and where the sensor sits on the flange.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

#include "concerto/core/frame.hpp"

namespace concerto {

// A rigid load on the flange (tool, gripper, workpiece) whose weight the wrench sensor
// measures. A payload of mass 0 is none.
struct Payload {
  double mass = 0.0;                                          // kg, >= 0 and finite
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();   // m, flange coordinates
};

// The point the compensated wrench's torque is taken about (its axes are the cell's).
enum class WrenchReference : std::uint8_t {
  kTcp,     // the tool centre point (ChainModel::set_tool): what a skill on the TCP expects
  kFlange,  // the flange origin: for skills specified on the flange (the paper's admittance)
};

// The compensation of one robot's wrench (configuration, WrenchCompensator::configure):
struct WrenchCompensationSettings {
  Payload payload;
  // The sensor's frame in the flange frame: the raw wrench is [F; tau] in sensor axes with
  // tau about the sensor origin. The identity for a port that already delivers the
  // concerto::Wrench convention (flange axes, about the flange origin).
  Frame sensor_in_flange;
  Eigen::Vector3d gravity = Eigen::Vector3d(0.0, 0.0, -9.81);  // m/s^2, cell coordinates
  // The robot's own controller already removes the load (Sunrise's load data, the KRC's
  // tool): its wrench is then taken as it comes, the payload's weight never removed twice.
  bool load_compensated_by_robot = false;
  WrenchReference about = WrenchReference::kTcp;
};

enum class WrenchCompensationConfigStatus : std::uint8_t {
  kOk,
  kBadMass,          // mass negative or not finite
  kBadCenterOfMass,  // a NaN or infinity in the centre of mass
  kBadSensorFrame,   // sensor frame not finite or its rotation not orthonormal (1e-9)
  kBadGravity,       // a NaN or infinity in the gravity vector
};

[[nodiscard]] constexpr const char* to_string(WrenchCompensationConfigStatus s) noexcept {
  switch (s) {
    case WrenchCompensationConfigStatus::kOk: return "ok";
    case WrenchCompensationConfigStatus::kBadMass: return "payload mass negative or not finite";
    case WrenchCompensationConfigStatus::kBadCenterOfMass: return "payload centre of mass not finite";
    case WrenchCompensationConfigStatus::kBadSensorFrame:
      return "sensor frame not finite or its rotation not orthonormal (1e-9)";
    case WrenchCompensationConfigStatus::kBadGravity: return "gravity vector not finite";
  }
  return "unknown";
}

[[nodiscard]] inline WrenchCompensationConfigStatus check(const WrenchCompensationSettings& s) noexcept {
  if (!std::isfinite(s.payload.mass) || s.payload.mass < 0.0) return WrenchCompensationConfigStatus::kBadMass;
  if (!s.payload.center_of_mass.allFinite()) return WrenchCompensationConfigStatus::kBadCenterOfMass;
  if (!is_rigid_transform(s.sensor_in_flange)) return WrenchCompensationConfigStatus::kBadSensorFrame;
  if (!s.gravity.allFinite()) return WrenchCompensationConfigStatus::kBadGravity;
  return WrenchCompensationConfigStatus::kOk;
}

}  // namespace concerto
