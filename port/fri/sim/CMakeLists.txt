# concerto::fri_sim: the robot controllers' side of FRI for tests and demos (not RT): a
# simulated Sunrise (LBR iiwa) and a simulated KRC (LWR4) over loopback UDP, each driving
# a simulated arm and sending through a faulty link (loss, bursts, duplicates, reordering,
# delay, garbling). Headers "fri/sim/...".
concerto_port_library(concerto_fri_sim fri_sim
  faulty_link.cpp
  simulated_krc.cpp
  simulated_sunrise.cpp)
target_link_libraries(concerto_fri_sim PUBLIC concerto_fri Threads::Threads)  # each runs on its own thread
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CONCERTO_PORT_INCLUDEDIR}/fri/sim FILES_MATCHING PATTERN "*.hpp")
