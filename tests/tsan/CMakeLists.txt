# The ThreadSanitizer build's positive control (only with CONCERTO_SANITIZE_THREAD): a
# deliberate data race whose report must appear, naming the racing function and its file,
# or the test fails; labelled `threaded` and built with the threaded suites, so the TSan
# step of ./scripts/test --tsan cannot pass with an uninstrumented build or a silent TSan.
find_package(Threads REQUIRED)
add_executable(concerto_tsan_data_race_control data_race_control.cpp)
target_link_libraries(concerto_tsan_data_race_control PRIVATE Threads::Threads concerto_warnings)
add_dependencies(concerto_threaded_tests concerto_tsan_data_race_control)
add_test(NAME tsan.reports_a_deliberate_data_race COMMAND concerto_tsan_data_race_control)
# The report's first line, then a frame of the racing function in this file (TSan prints
# both accesses' stacks); the exit status is TSan's (66 after a report), not checked here.
set_tests_properties(tsan.reports_a_deliberate_data_race PROPERTIES LABELS threaded
  PASS_REGULAR_EXPRESSION "WARNING: ThreadSanitizer: data race.*unsynchronized_increment.*data_race_control\\.cpp")
