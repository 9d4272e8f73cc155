# Hardware I/O backends (DESIGN.md section 2): they know nothing of skills. Headers are
# included as "fri/...", namespace concerto::fri.

# KUKA FRI: the LWR4 (FRI 1.0, fixed little-endian datagrams) and the LBR iiwa (Sunrise
# FRI, protobuf) codecs and sessions. Allocation-free; no exceptions on the cycle path.
add_library(concerto_fri STATIC fri/lwr4_codec.cpp fri/lwr4_session.cpp fri/udp_endpoint.cpp)
add_library(concerto::fri ALIAS concerto_fri)
target_include_directories(concerto_fri PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/port>)
target_link_libraries(concerto_fri PUBLIC concerto_core PRIVATE concerto_warnings)

# Sunrise FRI (LBR iiwa): the hand-written protobuf codec and the client session.
target_sources(concerto_fri PRIVATE fri/iiwa_codec.cpp fri/iiwa_session.cpp)

# The faulty UDP link both simulated controllers send through, for tests and the demo (not RT).
target_sources(concerto_fri PRIVATE fri/faulty_link.cpp)

# A simulated Sunrise controller over UDP for tests and the demo (not RT).
target_sources(concerto_fri PRIVATE fri/simulated_sunrise.cpp)

# A simulated KRC (LWR4, FRI 1.0) over UDP for tests and the demo (not RT).
target_sources(concerto_fri PRIVATE fri/simulated_krc.cpp)

# An iiwa and an LWR4 in one control cycle, clocked by the iiwa's packets or a local timer.
target_sources(concerto_fri PRIVATE fri/dual_arm_link.cpp)
add_subdirectory(socketcan)
