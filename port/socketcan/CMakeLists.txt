# concerto::socketcan: SocketCAN and CANopen (CiA 301 / CiA 402) for joint drives: the
# CAN_RAW frame transport, error frames, SDO client, the master's configuration check, the
# master and the drive state machine (header-only). Namespace concerto::socketcan.
# Allocation-free and noexcept on the cycle path; see ../shared/can/CANOPEN.md for the
# protocol facts.
concerto_port_library(concerto_socketcan socketcan
  error_frame.cpp
  frame_transport.cpp
  master_config.cpp
  sdo_client.cpp
  socketcan_transport.cpp)
target_link_libraries(concerto_socketcan PUBLIC concerto_core)
concerto_port_headers(socketcan)

add_subdirectory(sim)  # concerto::socketcan_sim
