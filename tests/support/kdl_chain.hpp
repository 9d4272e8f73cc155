// A KDL::Chain built from a SerialChain the way kdl_parser builds one from a URDF, so tests
// and benchmarks can compare the kinematics against Orocos KDL. Not RT (allocates).
#pragma once

#include <string>

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>
#include <kdl/joint.hpp>
#include <kdl/segment.hpp>

#include "concerto/kinematics/serial_chain.hpp"

namespace concerto::test {

// One KDL segment per chain segment (fixed ones included, so KDL segment i + 1 ends at
// the child frame of chain segment i). The joint origin frame is F = Trans(xyz) * RPY
// (KDL's RPY is Rz(yaw) Ry(pitch) Rx(roll), as in URDF); a moving joint turns about, or
// slides along, F.M * axis through F.p (KDL normalises the axis), and the segment's tip
// at q = 0 is F.
template <int kMaxSegments>
KDL::Chain make_kdl_chain(const SerialChain<kMaxSegments>& chain) {
  KDL::Chain out;
  for (int i = 0; i < chain.segment_count; ++i) {
    const ChainSegment& s = chain.segments[static_cast<std::size_t>(i)];
    const KDL::Frame f(KDL::Rotation::RPY(s.rpy[0], s.rpy[1], s.rpy[2]), KDL::Vector(s.xyz[0], s.xyz[1], s.xyz[2]));
    const std::string name = "segment_" + std::to_string(i);
    if (s.type == JointType::kFixed) {
      out.addSegment(KDL::Segment(name, KDL::Joint(name, KDL::Joint::None), f));
    } else {
      const KDL::Vector axis(s.axis[0], s.axis[1], s.axis[2]);
      const KDL::Joint::JointType type = s.type == JointType::kPrismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis;
      out.addSegment(KDL::Segment(name, KDL::Joint(name, f.p, f.M * axis, type), f));
    }
  }
  return out;
}

}  // namespace concerto::test
