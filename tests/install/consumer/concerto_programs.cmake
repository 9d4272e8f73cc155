# The consumer's programs, shared by the find_package consumer (this folder) and the
# add_subdirectory one (../subdirectory_consumer): the targets are the same either way.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# concerto::concerto (and the core under it): a one-joint chain's flange.
add_executable(concerto_consumer ${CMAKE_CURRENT_LIST_DIR}/main.cpp)
target_link_libraries(concerto_consumer PRIVATE concerto::concerto)

# concerto::robots: the shipped iiwa as "concerto/robots/kuka_iiwa14.hpp".
add_executable(concerto_consumer_robot ${CMAKE_CURRENT_LIST_DIR}/robot_main.cpp)
target_link_libraries(concerto_consumer_robot PRIVATE concerto::robots)

# concerto::fri with concerto::fri_sim: a Sunrise FRI session against the simulated Sunrise.
add_executable(concerto_consumer_fri ${CMAKE_CURRENT_LIST_DIR}/fri_main.cpp)
target_link_libraries(concerto_consumer_fri PRIVATE concerto::fri concerto::fri_sim)

# concerto::socketcan with concerto::socketcan_sim: the CANopen master and a simulated drive.
add_executable(concerto_consumer_can ${CMAKE_CURRENT_LIST_DIR}/can_main.cpp)
target_link_libraries(concerto_consumer_can PRIVATE concerto::socketcan concerto::socketcan_sim)
