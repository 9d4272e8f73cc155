# Allocation-freedom (DESIGN.md section 6): a binary whose global allocation entry points
# count, proving the expression and kinematics cycle never touches the heap.

# The counter, for every suite that asserts zero allocations (expressions here; the QP
# solver and the controller link it the same way). An OBJECT library on purpose: its
# replacements of operator new and malloc must be in the executable itself, and an object
# file is always linked, where a static archive member would only be pulled in when some
# symbol happened to need it.
add_library(concerto_allocation_counter OBJECT ${PROJECT_SOURCE_DIR}/tests/support/allocation_counter.cpp)
target_include_directories(concerto_allocation_counter PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(concerto_allocation_counter PRIVATE concerto_warnings)

# The counter's own positive controls: each entry point counted exactly once, other
# threads' allocations, nesting, the abort switch; also in the ThreadSanitizer build.
concerto_add_test(allocation_counter_test THREADED allocation_counter_test.cpp)
target_link_libraries(allocation_counter_test PRIVATE concerto_allocation_counter Threads::Threads)

concerto_add_test(expression_allocation_test expression_allocation_test.cpp)
target_link_libraries(expression_allocation_test PRIVATE concerto_allocation_counter)
