# Kinematics suites: chain kinematics vs refdata and vs Orocos KDL at test time, the chain
# file reader, and the concerto-kin host tool.
find_package(orocos_kdl REQUIRED)

concerto_add_test(chain_kinematics_test chain_kinematics_test.cpp)
target_include_directories(chain_kinematics_test SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
target_link_libraries(chain_kinematics_test PRIVATE ${orocos_kdl_LIBRARIES})

concerto_add_test(chain_file_test chain_file_test.cpp)
target_link_libraries(chain_file_test PRIVATE concerto_allocation_counter)  # the reader's memory, bounded

if(TARGET concerto-kin)
  concerto_add_test(concerto_kin_test concerto_kin_test.cpp)
  target_compile_definitions(concerto_kin_test PRIVATE CONCERTO_KIN_PATH="$<TARGET_FILE:concerto-kin>")
  add_dependencies(concerto_kin_test concerto-kin)
endif()

# Base and tool as configuration (ChainModel / ChainFrames): a base equals a fixed first
# segment exactly, the tool frame and Jacobian against composition and differences.
concerto_add_test(chain_model_test chain_model_test.cpp)
