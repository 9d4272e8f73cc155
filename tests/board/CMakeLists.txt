# The dual-arm compressor assembly in simulation, end to end (board/apps).
concerto_add_test(concerto_board_assembly_test assembly_test.cpp)
target_link_libraries(concerto_board_assembly_test PRIVATE concerto_board_assembly concerto_allocation_counter)

# The 7-joint arm on three CAN buses: bring-up, the joint motion through the drives, the hold.
concerto_add_test(concerto_board_can_arm_test can_arm_test.cpp)
target_link_libraries(concerto_board_can_arm_test PRIVATE concerto_board_can_arm concerto_allocation_counter)

# The same assembly over KUKA FRI in real time (loopback UDP, simulated Sunrise and KRC):
# about 20 s of wall time, run alone so the simulated controllers get their CPU.
add_executable(concerto_board_fri_assembly_test fri_assembly_test.cpp)
target_link_libraries(concerto_board_fri_assembly_test PRIVATE concerto_board_fri_assembly concerto_allocation_counter
                      concerto_test_support GTest::gtest_main)
gtest_discover_tests(concerto_board_fri_assembly_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                     PROPERTIES RUN_SERIAL TRUE LABELS realtime)

# Whether a robot on FRI takes this cycle's command: its session's accepts_commands() (the
# iiwa's RobotInfo: safety NORMAL, drives ACTIVE; the LWR4's power bits) and the cycle's timing.
concerto_add_test(concerto_board_fri_robot_hold_test fri_robot_hold_test.cpp)
target_link_libraries(concerto_board_fri_robot_hold_test PRIVATE concerto_board_fri_assembly)

# The include arrows run one way, cell <- sim: no file of board/cell includes "sim/...".
add_test(NAME board.cell_does_not_include_sim
         COMMAND ${CMAKE_COMMAND} -DFOLDER=${PROJECT_SOURCE_DIR}/board/cell -DFORBIDDEN=sim/
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/include_direction.cmake)

# The real-time set-up of a control thread: done, or refused with a warning.
concerto_add_test(concerto_board_realtime_setup_test realtime_setup_test.cpp)
target_link_libraries(concerto_board_realtime_setup_test PRIVATE concerto_board_rt)

# The golden trace of the in-process assembly (seed 1): every cycle's commands of both arms
# within 1e-9 rad of the recorded ones (golden_trace_test.cpp says how it is regenerated).
set(concerto_golden_archive ${CMAKE_CURRENT_SOURCE_DIR}/data/assembly_golden_seed1.tar.xz)
set(concerto_golden_dir ${CMAKE_CURRENT_BINARY_DIR}/golden)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${concerto_golden_archive})
file(ARCHIVE_EXTRACT INPUT ${concerto_golden_archive} DESTINATION ${concerto_golden_dir})
add_executable(concerto_board_golden_trace_test golden_trace_test.cpp)
target_link_libraries(concerto_board_golden_trace_test PRIVATE concerto_board_assembly concerto_test_support GTest::gtest)
target_compile_definitions(concerto_board_golden_trace_test PRIVATE
                           CONCERTO_GOLDEN_TRACE="${concerto_golden_dir}/assembly_golden_seed1.txt")
gtest_discover_tests(concerto_board_golden_trace_test DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60)

# The run's record in memory fixed at construction, whatever the duration (1 s to endless).
concerto_add_test(concerto_board_assembly_recorder_test assembly_recorder_test.cpp)
target_link_libraries(concerto_board_assembly_recorder_test PRIVATE concerto_board_fri_assembly
                      concerto_allocation_counter)

# concerto-demo as a process: refused durations, a short run's summary, lost outputs (a QP
# dump that never came, RLIMIT_FSIZE, /dev/full, gnuplot failing or absent), a second demo
# on one folder, and one whole run (--duration 1e9) in bounded memory.
if(TARGET concerto-demo)
  concerto_add_test(concerto_demo_cli_test demo_cli_test.cpp)
  target_link_libraries(concerto_demo_cli_test PRIVATE concerto_allocation_counter)
  target_compile_definitions(concerto_demo_cli_test PRIVATE CONCERTO_DEMO_PATH="$<TARGET_FILE:concerto-demo>")
  add_dependencies(concerto_demo_cli_test concerto-demo)
endif()

# --dump-qp's capture of listed cycles (no allocation in the loop) and eTaSL's slack
# formulation of the cell's cycles: sizes, H, slack columns, its optimum's x the native one's.
concerto_add_test(concerto_board_qp_dump_test qp_dump_test.cpp)
target_link_libraries(concerto_board_qp_dump_test PRIVATE concerto_board_assembly concerto_allocation_counter)
