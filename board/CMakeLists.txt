# Complete targets: applications, the cell's simulation, real-time set-up and host tools.
# The robot descriptions (robots/, concerto::robots) are added by the top level whether or
# not the board is built: they are part of the installed package.

# The dual-arm compressor assembly cell (board/README.md) and its simulation: the library
# the demo, its integration test and the latency tool share.
add_library(concerto_board_assembly STATIC cell/dual_arm_cell.cpp sim/assembly_arm.cpp apps/assembly_recorder.cpp
            apps/assembly_simulation.cpp apps/output_folder.cpp apps/qp_dump.cpp)
target_include_directories(concerto_board_assembly PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(concerto_board_assembly PUBLIC concerto concerto_robots PRIVATE concerto_warnings)

# A 7-joint arm on CiA 402 drives over three CAN buses (issue 7's board), in simulation.
add_library(concerto_board_can_arm STATIC apps/can_arm_simulation.cpp)
target_include_directories(concerto_board_can_arm PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(concerto_board_can_arm PUBLIC concerto concerto_robots concerto_socketcan_sim PRIVATE concerto_warnings)

# The same assembly over KUKA FRI: each arm behind a simulated controller on loopback UDP,
# the cycle clocked by the iiwa's packets (concerto-demo --port fri).
add_library(concerto_board_fri_assembly STATIC apps/fri_assembly.cpp)
target_include_directories(concerto_board_fri_assembly PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(concerto_board_fri_assembly PUBLIC concerto_board_assembly concerto_fri_sim Threads::Threads
                      PRIVATE concerto_warnings)

# Real-time set-up and pacing (Linux): the latency tool and the hardware runners.
add_library(concerto_board_rt STATIC rt/realtime_setup.cpp)
target_include_directories(concerto_board_rt PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(concerto_board_rt PUBLIC Threads::Threads PRIVATE concerto_warnings)

# concerto-demo: the main job (./scripts/demo).
add_executable(concerto-demo apps/dual_arm_demo.cpp)
target_link_libraries(concerto-demo PRIVATE concerto_board_assembly concerto_board_fri_assembly concerto_board_can_arm
                      concerto_board_rt concerto_warnings Threads::Threads)

add_subdirectory(tools)
