// A measured or estimated wrench, with the one convention used everywhere in concerto:
// the wrench the environment applies to the robot, at the flange origin, in flange axes.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "concerto/port/sample_status.hpp"

namespace concerto {

// Convention (stated once, for every port and skill):
//  - it is the wrench exerted BY the environment (a person, a contact) ON the robot: a
//    person pushing the flange along +x of the flange gives force.x() > 0;
//  - force in N, torque in N m, the torque taken about the flange origin;
//  - both expressed in flange coordinates (rotate with the flange rotation to get base
//    coordinates, see in_base()).
// A force/torque sensor port converts its own frame and sign into this before handing
// the sample over.
struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // N
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // N m, about the flange origin
  std::int64_t stamp_ns = 0;                         // when it was measured, monotonic clock
  bool valid = false;

  [[nodiscard]] Eigen::Matrix<double, 6, 1> vector() const noexcept {
    Eigen::Matrix<double, 6, 1> w;
    w << force, torque;
    return w;
  }

  // The same wrench expressed in base coordinates, given the flange rotation (columns:
  // flange axes in base coordinates); still about the flange origin.
  [[nodiscard]] Wrench in_base(const Eigen::Matrix3d& flange_rotation) const noexcept {
    return {flange_rotation * force, flange_rotation * torque, stamp_ns, valid};
  }

  // The same wrench with its torque taken about another point; `offset` is the vector
  // from the present reference point to that point, in the wrench's coordinates (m).
  [[nodiscard]] Wrench about_point(const Eigen::Vector3d& offset) const noexcept {
    return {force, torque - offset.cross(force), stamp_ns, valid};
  }

  [[nodiscard]] SampleStatus check(std::int64_t now_ns, std::int64_t max_age_ns) const noexcept {
    if (!valid) return SampleStatus::kInvalid;
    if (!force.allFinite() || !torque.allFinite()) return SampleStatus::kNotFinite;
    if (!is_fresh(stamp_ns, now_ns, max_age_ns)) return SampleStatus::kStale;
    return SampleStatus::kOk;
  }
};

}  // namespace concerto
