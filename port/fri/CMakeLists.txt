# concerto::fri: KUKA FRI clients. The LWR4 (FRI 1.0, fixed little-endian datagrams) and
# the LBR iiwa (Sunrise FRI, hand-written protobuf) codecs and sessions, the UDP endpoint,
# and DualArmLink (an iiwa and an LWR4 in one control cycle, clocked by the iiwa's packets
# or a local timer). Allocation-free; no exceptions on the cycle path.
concerto_port_library(concerto_fri fri
  dual_arm_link.cpp
  iiwa_codec.cpp
  iiwa_session.cpp
  lwr4_codec.cpp
  lwr4_session.cpp
  udp_endpoint.cpp)
target_link_libraries(concerto_fri PUBLIC concerto_core)
concerto_port_headers(fri)

add_subdirectory(sim)  # concerto::fri_sim
