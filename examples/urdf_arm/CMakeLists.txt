# A single arm loaded from its URDF (six_axis_arm.urdf, joint_limits.yaml), with a tool and a
# payload, in a small simulation it writes itself. Uses concerto only as an installed package.
cmake_minimum_required(VERSION 3.22)
project(concerto_urdf_arm LANGUAGES CXX)

find_package(concerto REQUIRED)

add_executable(urdf_arm main.cpp)
target_compile_features(urdf_arm PRIVATE cxx_std_20)
# concerto::urdf: the URDF import (and concerto::concerto, the controller and the skills, under it).
target_link_libraries(urdf_arm PRIVATE concerto::urdf)
# Where the program finds its URDF and limits when run without an argument.
target_compile_definitions(urdf_arm PRIVATE URDF_ARM_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
