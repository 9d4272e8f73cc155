concerto_add_test(port_types_test port_types_test.cpp)

# KUKA FRI 1.0 (LWR4): every documented offset, sizes and ids, the force/torque reorder.
concerto_add_test(fri_lwr4_codec_test fri_lwr4_codec_test.cpp)
target_link_libraries(fri_lwr4_codec_test PRIVATE concerto_fri)
