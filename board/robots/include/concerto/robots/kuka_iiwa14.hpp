// The KUKA LBR iiwa 14 R820 as data: base (lbr_link_0) to flange (lbr_link_ee), from the
// joint table of lbr_fri_ros2_stack (iiwa14 xacro + joint_limits.yaml), URDF convention.
#pragma once

#include "concerto/kinematics/serial_chain.hpp"

namespace concerto::robots {

// Limits: positions in rad, velocities in rad/s (KUKA's datasheet values).
inline constexpr SerialChain<8> kKukaIiwa14{
    {{
        {JointType::kRevolute, {0, 0, 0.1475}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         1.4835298641951802},
        {JointType::kRevolute, {0, -0.01, 0.2125}, {0, 0, 0}, {0, 1, 0}, -2.0943951023931953, 2.0943951023931953,
         1.4835298641951802},
        {JointType::kRevolute, {0, 0.01, 0.228}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         1.7453292519943295},
        {JointType::kRevolute, {0, 0.0105, 0.192}, {0, 0, 0}, {0, -1, 0}, -2.0943951023931953, 2.0943951023931953,
         1.3089969389957472},
        {JointType::kRevolute, {0, -0.0105, 0.2075}, {0, 0, 0}, {0, 0, 1}, -2.9670597283903604, 2.9670597283903604,
         2.2689280275926285},
        {JointType::kRevolute, {0, -0.0707, 0.1925}, {0, 0, 0}, {0, 1, 0}, -2.0943951023931953, 2.0943951023931953,
         2.3561944901923448},
        {JointType::kRevolute, {0, 0.0707, 0.091}, {0, 0, 0}, {0, 0, 1}, -3.0543261909900763, 3.0543261909900763,
         2.3561944901923448},
        {JointType::kFixed, {0, 0, 0.035}, {0, 0, 0}, {1, 0, 0}, 0, 0, 0},
    }},
    8};

}  // namespace concerto::robots
