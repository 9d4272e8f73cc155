# The dual-arm compressor assembly in simulation, end to end (board/apps).
concerto_add_test(concerto_board_assembly_test assembly_test.cpp)
target_link_libraries(concerto_board_assembly_test PRIVATE concerto_board_assembly concerto_allocation_counter)
