# File-format suites: the QP text reader and writer, and the concerto-qp host tool.
concerto_add_test(qp_file_test qp_file_test.cpp)
target_link_libraries(qp_file_test PRIVATE concerto_allocation_counter)  # the reader's memory, bounded

if(TARGET concerto-qp)
  concerto_add_test(concerto_qp_test concerto_qp_test.cpp)
  target_compile_definitions(concerto_qp_test PRIVATE CONCERTO_QP_PATH="$<TARGET_FILE:concerto-qp>")
  add_dependencies(concerto_qp_test concerto-qp)
endif()
