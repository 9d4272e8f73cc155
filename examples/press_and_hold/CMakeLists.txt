# A user-defined skill (press_and_hold.hpp) in a sequence on concerto's shipped iiwa 14, in
# a small simulation it writes itself. Uses concerto only as an installed package.
cmake_minimum_required(VERSION 3.22)
project(concerto_press_and_hold LANGUAGES CXX)

find_package(concerto REQUIRED)

add_executable(press_and_hold main.cpp)
target_compile_features(press_and_hold PRIVATE cxx_std_20)
# concerto::robots: "concerto/robots/kuka_iiwa14.hpp" (and concerto::concerto under it).
target_link_libraries(press_and_hold PRIVATE concerto::robots)
