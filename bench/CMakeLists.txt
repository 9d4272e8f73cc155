# Google Benchmark suites (build with CMAKE_BUILD_TYPE=Release to measure).
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)

# Kinematics: concerto's chain kinematics and expression evaluation vs Orocos KDL.
add_executable(kinematics_bench kinematics_bench.cpp)
target_include_directories(kinematics_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_bench PRIVATE benchmark::benchmark ${orocos_kdl_LIBRARIES} concerto concerto_robots
                      concerto_warnings)
