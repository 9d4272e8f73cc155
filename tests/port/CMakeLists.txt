concerto_add_test(port_types_test port_types_test.cpp)

# KUKA FRI 1.0 (LWR4): every documented offset, sizes and ids, the force/torque reorder.
concerto_add_test(fri_lwr4_codec_test fri_lwr4_codec_test.cpp)
target_link_libraries(fri_lwr4_codec_test PRIVATE concerto_fri)

# The FRI 1.0 client contract: counters, mirror, start without a jump, step and limit guards.
concerto_add_test(fri_lwr4_session_test fri_lwr4_session_test.cpp)
target_link_libraries(fri_lwr4_session_test PRIVATE concerto_fri)

# KUKA Sunrise FRI (iiwa): golden datagrams decoded and re-encoded byte for byte, malformed input rejected with its reason.
concerto_add_test(fri_iiwa_codec_test fri_iiwa_codec_test.cpp)
target_link_libraries(fri_iiwa_codec_test PRIVATE concerto_fri)

# The FRI UDP endpoint on loopback: controller only, replies, timeout, oversized datagrams.
concerto_add_test(fri_udp_endpoint_test fri_udp_endpoint_test.cpp)
target_link_libraries(fri_udp_endpoint_test PRIVATE concerto_fri)
