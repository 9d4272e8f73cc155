// The KUKA LWR4+ as data: lwr_base_link to lwr_7_link (the flange), from the joint table of
// CentroEPiaggio/kuka-lwr (kuka_lwr.urdf.xacro), URDF convention; A2, A4, A6 axes -y, +y, -y.
#pragma once

#include "concerto/kinematics/serial_chain.hpp"

namespace concerto::robots {

// Limits: positions in rad, velocities in rad/s.
inline constexpr SerialChain<7> kKukaLwr4{
    {{
        {JointType::kRevolute, {0, 0, 0.11}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         1.9198621771937625},
        {JointType::kRevolute, {0, 0, 0.2005}, {0, 0, 0}, {0, -1, 0}, -2.0943951023931953, 2.0943951023931953,
         1.9198621771937625},
        {JointType::kRevolute, {0, 0, 0.2}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         2.2340214425527418},
        {JointType::kRevolute, {0, 0, 0.2}, {0, 0, 0}, {0, 1, 0}, -2.0943951023931953, 2.0943951023931953,
         2.2340214425527418},
        {JointType::kRevolute, {0, 0, 0.2}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         3.5604716740684319},
        {JointType::kRevolute, {0, 0, 0.19}, {0, 0, 0}, {0, -1, 0}, -2.0943951023931953, 2.0943951023931953,
         3.211405823669566},
        {JointType::kRevolute, {0, 0, 0.078}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         3.211405823669566},
    }},
    7};

}  // namespace concerto::robots
