# concerto::socketcan_sim: the drives' side of CANopen for tests and demos: a simulated
# CiA 402 drive (NMT, SDO server, PDOs, heartbeat, EMCY, the 402 state machine, cyclic
# position, velocity and torque) and the in-process bus (fixed queues, injected faults) that
# stands in for a CAN interface. Headers "socketcan/sim/...".
concerto_port_library(concerto_socketcan_sim socketcan_sim
  simulated_drive.cpp)
target_link_libraries(concerto_socketcan_sim PUBLIC concerto_socketcan)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CONCERTO_PORT_INCLUDEDIR}/socketcan/sim FILES_MATCHING PATTERN "*.hpp")
