# libFuzzer targets for the datagram decoders, built in the clang sanitizer configuration
# (ASan+UBSan, no recover) and run by CTest for a bounded time each: a crash, a sanitizer
# report or a failed round trip (__builtin_trap) fails the test.
set(CONCERTO_FUZZ_SECONDS 60 CACHE STRING "how long CTest runs each fuzzer, in seconds")

# The codec's own sources are compiled into the fuzzer (not linked from concerto_fri), so
# libFuzzer's coverage instrumentation sees the code it explores.
function(concerto_add_fuzzer name)
  add_executable(${name} ${ARGN})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/port)
  target_link_libraries(${name} PRIVATE concerto_core concerto_warnings)
  add_test(NAME fuzz.${name} COMMAND ${name} -max_total_time=${CONCERTO_FUZZ_SECONDS} -rss_limit_mb=2048 -print_final_stats=1)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endfunction()

concerto_add_fuzzer(fri_iiwa_fuzzer fri_iiwa_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/fri/iiwa_codec.cpp)
concerto_add_fuzzer(fri_lwr4_fuzzer fri_lwr4_fuzzer.cpp ${PROJECT_SOURCE_DIR}/port/fri/lwr4_codec.cpp)
