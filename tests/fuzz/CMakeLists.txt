# libFuzzer targets for the datagram decoders and the iiwa client session, built in the
# clang sanitizer configuration (ASan+UBSan, no recover) and run by CTest for a bounded
# time each: a crash, a sanitizer report or a failed invariant (__builtin_trap) fails the test.
# Four fuzzers at 45 s each: the 3 minutes the CI budget gives fuzzing.
set(CONCERTO_FUZZ_SECONDS 45 CACHE STRING "how long CTest runs each fuzzer, in seconds")

# The seed corpora are generated, not committed: fri_fuzz_seeds writes the golden Sunrise
# FRI datagrams (from CONCERTO_SHARED_DIR, when present), codec-made messages of every field
# and session runs into seeds/<fuzzer>/, as a CTest fixture every fuzzer test requires.
# Each fuzzer reads them and writes what it finds into its own corpus/<fuzzer>/.
set(CONCERTO_FUZZ_SEED_DIR ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_executable(fri_fuzz_seeds fri_fuzz_seeds.cpp)
target_include_directories(fri_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(fri_fuzz_seeds PRIVATE concerto_fri concerto_warnings)
add_test(NAME fuzz.seeds COMMAND fri_fuzz_seeds ${CONCERTO_SHARED_DIR_ABS}/fri/golden_position_mode.txt
                                 ${CONCERTO_FUZZ_SEED_DIR})
set_tests_properties(fuzz.seeds PROPERTIES LABELS fuzz FIXTURES_SETUP fri_fuzz_seeds)

# The code under test is compiled into the fuzzer (not linked from concerto_fri), so
# libFuzzer's coverage instrumentation sees the code it explores.
function(concerto_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/port)
  target_link_libraries(${name} PRIVATE concerto_core concerto_warnings)
  set(corpus ${CMAKE_CURRENT_BINARY_DIR}/corpus/${name})
  file(MAKE_DIRECTORY ${corpus})
  add_test(NAME fuzz.${name} COMMAND ${name} -max_total_time=${CONCERTO_FUZZ_SECONDS} -rss_limit_mb=2048
                                     -print_final_stats=1 ${corpus} ${CONCERTO_FUZZ_SEED_DIR}/${name})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600 FIXTURES_REQUIRED fri_fuzz_seeds)
endfunction()

concerto_add_fuzzer(fri_iiwa_fuzzer fri_iiwa_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/fri/iiwa_codec.cpp)
concerto_add_fuzzer(fri_lwr4_fuzzer fri_lwr4_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/fri/lwr4_codec.cpp)
concerto_add_fuzzer(fri_iiwa_session_fuzzer fri_iiwa_session_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/fri/iiwa_session.cpp
                    ${PROJECT_SOURCE_DIR}/port/fri/iiwa_codec.cpp)

# The CAN frame decoders of port/socketcan (error frames, EMCY, SDO responses, heartbeats,
# PDOs) on their own and through the CANopen master's receive path; the harness brings the
# master up against simulated drives itself, so it needs no seed corpus (and no fixture).
# Bounded like the others by CONCERTO_FUZZ_SECONDS (45 s by default).
add_executable(can_frame_fuzzer can_frame_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/socketcan/error_frame.cpp
               ${PROJECT_SOURCE_DIR}/port/socketcan/frame_transport.cpp ${PROJECT_SOURCE_DIR}/port/socketcan/master_config.cpp
               ${PROJECT_SOURCE_DIR}/port/socketcan/sdo_client.cpp ${PROJECT_SOURCE_DIR}/port/socketcan/sim/simulated_drive.cpp)
target_compile_options(can_frame_fuzzer PRIVATE -fsanitize=fuzzer)
target_link_options(can_frame_fuzzer PRIVATE -fsanitize=fuzzer)
target_compile_definitions(can_frame_fuzzer PRIVATE _GLIBCXX_ASSERTIONS)  # std::array bounds inside a frame
target_include_directories(can_frame_fuzzer PRIVATE ${PROJECT_SOURCE_DIR}/port)
target_link_libraries(can_frame_fuzzer PRIVATE concerto_core concerto_warnings)
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/corpus/can_frame_fuzzer)
add_test(NAME fuzz.can_frame_fuzzer COMMAND can_frame_fuzzer -max_total_time=${CONCERTO_FUZZ_SECONDS} -rss_limit_mb=2048
                                           -print_final_stats=1 ${CMAKE_CURRENT_BINARY_DIR}/corpus/can_frame_fuzzer)
set_tests_properties(fuzz.can_frame_fuzzer PROPERTIES LABELS fuzz TIMEOUT 600)
