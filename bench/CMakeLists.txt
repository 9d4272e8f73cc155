# Google Benchmark suites (build with CMAKE_BUILD_TYPE=Release to measure).
find_package(benchmark REQUIRED)
find_package(orocos_kdl REQUIRED)

# Kinematics: concerto's chain kinematics and expression evaluation vs Orocos KDL.
add_executable(kinematics_bench kinematics_bench.cpp)
target_include_directories(kinematics_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_include_directories(kinematics_bench SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(kinematics_bench PRIVATE benchmark::benchmark ${orocos_kdl_LIBRARIES} concerto concerto_robots
                      concerto_warnings)

# The QP solver under the protocol of ../shared/bench/README.md: closed loops of 64
# perturbed variants, regimes fb (f and row bounds change) and all (H and A too), cold
# and warm; prints median, p99, max, iterations, failures (a latency tool, not Google
# Benchmark: the protocol asks for the distribution of single solves).
add_executable(qp_protocol_bench qp_protocol_bench.cpp)
target_link_libraries(qp_protocol_bench PRIVATE concerto concerto_warnings)

# Strict priority levels on a controller-shaped problem whose data moves every cycle.
add_executable(hierarchy_bench hierarchy_bench.cpp)
target_link_libraries(hierarchy_bench PRIVATE concerto_core concerto_warnings)

# FRI codecs: encode and decode time per datagram.
add_executable(fri_codec_bench fri_codec_bench.cpp)
target_link_libraries(fri_codec_bench PRIVATE benchmark::benchmark concerto_fri concerto_warnings)

# FRI client cycles: one iiwa (COMMANDING_ACTIVE) and one LWR4 (command mode) session cycle
# from the received bytes to the reply's bytes, and one iiwa flange wrench estimate.
add_executable(fri_session_bench fri_session_bench.cpp)
target_link_libraries(fri_session_bench PRIVATE benchmark::benchmark concerto_fri concerto_robots concerto_warnings)

# concerto-fri-backlog: DualArmLink against the simulated Sunrise with each iiwa backlog
# policy (answer every due message in order, or only the newest), interleaved, optionally
# under load: replies on time, late and missing (board/README.md: the measurement behind
# the choice).
add_executable(concerto-fri-backlog fri_backlog.cpp)
target_link_libraries(concerto-fri-backlog PRIVATE concerto_fri_sim Threads::Threads concerto_warnings)

# Whole cycles of the nested skill composition of the skill-model issue: assembly and solve.
add_executable(skill_cycle_bench skill_cycle_bench.cpp)
target_include_directories(skill_cycle_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(skill_cycle_bench PRIVATE concerto concerto_robots concerto_warnings)

# CANopen master (port/socketcan): one cycle of a 7-joint arm's masters on 3 buses (3+2+2
# drives: drain, TPDO decode, heartbeats, CiA 402 state machines, SYNC and RPDO encode),
# with the bus replayed and, separately, with the simulated drives in the loop.
add_executable(canopen_master_bench canopen_master_bench.cpp)
target_link_libraries(canopen_master_bench PRIVATE benchmark::benchmark concerto_socketcan_sim concerto_warnings)

# concerto-latency: the dual-arm controller cycle in its busiest state, optionally paced at
# 1 kHz on a real-time thread, and with every sampled solve cold (the bound the warm start hides).
add_executable(concerto-latency cycle_latency.cpp)
target_link_libraries(concerto-latency PRIVATE concerto_board_assembly concerto_board_rt concerto_warnings)

# The solver on the QPs the cell's controller really solves (issue 17): the level QPs, the
# eTaSL-form sequence and the whole stacks of bench/data/control_qp (scripts/control_qp_data
# writes them), cold and warm, per file and group; heap allocations counted (the tests'
# counter, compiled in: its replacements of operator new must be in the executable).
add_executable(control_qp_bench control_qp_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_include_directories(control_qp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(control_qp_bench PRIVATE CONCERTO_CONTROL_QP_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data/control_qp")
target_link_libraries(control_qp_bench PRIVATE concerto concerto_warnings)
