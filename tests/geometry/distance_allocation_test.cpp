// Allocation-freedom of the distance nodes: every node (capsules, spheres, sphere and
// capsule, closest points) over many cycles of both robots allocates nothing; the
// counter's positive control proves it counts.
#include <cmath>
#include <cstdint>
#include <memory>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "concerto/geometry/capsule_distance.hpp"
#include "concerto/geometry/segment_closest_points.hpp"
#include "concerto/geometry/sphere_capsule_distance.hpp"
#include "concerto/geometry/sphere_distance.hpp"
#include "expr/random_operands.hpp"
#include "support/allocation_counter.hpp"

namespace concerto::test {
namespace {

constexpr int kCycles = 5000;
using V3 = Eigen::Vector3d;

TEST(DistanceAllocation, CounterCountsAHeapAllocation) {
  std::uint64_t allocations = 0;
  {
    CountingScope scope;
    auto p = std::make_unique<double[]>(16);
    escape(p.get());
    allocations = scope.allocations();
  }
  EXPECT_GE(allocations, 1u);
}

TEST(DistanceAllocation, DistanceNodesOfBothRobotsAllocateNothing) {
  TestContext ctx = make_context();  // configuration, outside the counted cycles
  const auto iiwa_a = expr::apply(expr::link_frame<Iiwa>(3), V3(0.0, 0.0, -0.1));
  const auto iiwa_b = expr::apply(expr::link_frame<Iiwa>(3), V3(0.0, 0.0, 0.2));
  const auto lwr_a = expr::apply(expr::link_frame<Lwr>(5), V3(0.0, 0.05, 0.0));
  const auto lwr_b = expr::apply(expr::link_frame<Lwr>(5), V3(0.0, 0.05, 0.25));
  const auto capsules = geometry::capsule_distance(iiwa_a, iiwa_b, 0.08, lwr_a, lwr_b, 0.06);
  const auto spheres = geometry::sphere_distance(iiwa_b, 0.1, lwr_b, 0.05);
  const auto mixed = geometry::sphere_capsule_distance(iiwa_b, 0.1, lwr_a, lwr_b, 0.06);
  Rng rng(731);
  double checksum = 0.0;
  std::uint64_t allocations = 0;
  {
    CountingScope scope;
    for (int cycle = 0; cycle < kCycles; ++cycle) {
      Eigen::Matrix<double, 7, 1> q;
      for (int j = 0; j < 7; ++j) q(j) = uniform(rng, -1.5, 1.5);
      ctx.set_values<Iiwa>(q);
      ctx.set_values<Lwr>(-q);
      const auto rc = capsules.eval(ctx);
      const auto rs = spheres.eval(ctx);
      const auto rm = mixed.eval(ctx);
      const auto cp = geometry::segment_closest_points(q.head<3>(), q.tail<3>(), -q.head<3>(), q.segment<3>(2));
      checksum += rc.value + rc.jacobian.sum() + rs.value + rs.jacobian.sum() + rm.value + rm.jacobian.sum() +
                  cp.distance;
    }
    allocations = scope.allocations();
  }
  EXPECT_EQ(allocations, 0u) << "heap allocations in " << kCycles << " cycles";
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace concerto::test
