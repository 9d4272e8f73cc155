# The dual-arm compressor assembly in simulation, end to end (board/apps).
concerto_add_test(concerto_board_assembly_test assembly_test.cpp)
target_link_libraries(concerto_board_assembly_test PRIVATE concerto_board_assembly concerto_allocation_counter)

# The 7-joint arm on three CAN buses: bring-up, the joint motion through the drives, the hold.
concerto_add_test(concerto_board_can_arm_test can_arm_test.cpp)
target_link_libraries(concerto_board_can_arm_test PRIVATE concerto_board_can_arm concerto_allocation_counter)
