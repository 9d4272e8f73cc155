// The contact of a rotor held by the gripper with its housing's bore: radial walls with a
// small clearance, a press fit along the bore, and the seat at the bottom.
#pragma once

#include <algorithm>
#include <cmath>

#include <Eigen/Core>

namespace concerto::board {

// The bore: axis along base z through (x, y) of `entry`, entry plane at entry.z(), the rotor
// inserted downward. For the rotor's tip p (m, base) with depth d = entry.z - p.z and its
// downward speed v (m/s), the force on the rotor (N, base; so on the robot holding it):
//   radial: -k (r - c) e_r where r = |p_xy - entry_xy| exceeds the clearance c (d > 0)
//     and the tip is within the bore's chamfer ring (r < c + chamfer width); further out the
//     tip is on the housing's top (r < housing radius: axial k d only) or beside it (none);
//   axial (+z, against the insertion): the fit's resistance F0 min(1, d / chamfer) +
//     b max(v, 0) (a chamfer of stiffness F0 / chamfer >= 10 kN/m, then friction), and the
//     seat k (d - seat_depth) beyond it.
struct InsertionContact {
  Eigen::Vector3d entry = Eigen::Vector3d::Zero();  // m, base coordinates
  double clearance = 0.0005;     // m, radial
  double stiffness = 20000.0;    // N/m, walls and seat
  double fit_force = 7.0;        // F0, N
  double chamfer = 0.0004;       // m: F0 / chamfer = 17.5 kN/m
  double friction = 150.0;       // b, N s/m
  double seat_depth = 0.0325;    // m below the entry plane
  double chamfer_width = 0.002;  // m, radial, around the bore
  double housing_radius = 0.06;  // m

  [[nodiscard]] Eigen::Vector3d force(const Eigen::Vector3d& tip, double downward_speed) const noexcept {
    const double d = entry.z() - tip.z();
    Eigen::Vector3d f = Eigen::Vector3d::Zero();
    if (d <= 0.0) return f;
    const Eigen::Vector2d radial = tip.head<2>() - entry.head<2>();
    const double r = radial.norm();
    if (r >= housing_radius) return f;
    if (r >= clearance + chamfer_width) {
      f.z() = stiffness * d;  // on the housing's top face
      return f;
    }
    if (r > clearance) f.head<2>() = -stiffness * (r - clearance) * radial / r;
    f.z() = fit_force * std::min(1.0, d / chamfer) + friction * std::max(downward_speed, 0.0);
    if (d > seat_depth) f.z() += stiffness * (d - seat_depth);
    return f;
  }
  [[nodiscard]] double depth(const Eigen::Vector3d& tip) const noexcept { return entry.z() - tip.z(); }
};

}  // namespace concerto::board
