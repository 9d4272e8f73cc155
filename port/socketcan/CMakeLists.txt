# SocketCAN and CANopen (CiA 301 / CiA 402) for joint drives: the frame transports (CAN_RAW
# socket, in-process test bus), the master, the drive state machine and a simulated drive.
# Headers are included as "socketcan/...", namespace concerto::socketcan. Allocation-free and
# noexcept on the cycle path; see ../shared/can/CANOPEN.md for the protocol facts.
add_library(concerto_socketcan STATIC
  error_frame.cpp
  frame_transport.cpp
  master_config.cpp
  sdo_client.cpp
  simulated_drive.cpp
  socketcan_transport.cpp)
add_library(concerto::socketcan ALIAS concerto_socketcan)
target_include_directories(concerto_socketcan PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/port>)
target_link_libraries(concerto_socketcan PUBLIC concerto_core PRIVATE concerto_warnings)
