# QP solver tests: the Maros-Meszaros reference problems, seeded random problems checked by
# their KKT conditions, warm starts against cold solves, allocation-freedom of the solves,
# badly scaled data and the settings' check.

concerto_add_test(maros_meszaros_test maros_meszaros_test.cpp)
concerto_add_test(random_kkt_test random_kkt_test.cpp)
concerto_add_test(warm_start_test warm_start_test.cpp)
concerto_add_test(soft_rows_test soft_rows_test.cpp)

# Links the counter's object file so its replacements of the allocation entry points are in
# this executable (see tests/alloc/CMakeLists.txt).
concerto_add_test(qp_allocation_test qp_allocation_test.cpp)
target_link_libraries(qp_allocation_test PRIVATE concerto_allocation_counter)

# Reduced reproductions of solver failures, with their data files in data/.
concerto_add_test(solver_regression_test solver_regression_test.cpp)
target_compile_definitions(solver_regression_test PRIVATE CONCERTO_QP_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data")

# Strict priority levels against an independent null-space computation.
concerto_add_test(hierarchical_solver_test hierarchical_solver_test.cpp)
target_link_libraries(hierarchical_solver_test PRIVATE concerto_allocation_counter)

# Data whose magnitudes run far apart: never optimal beyond a tolerance; the normal range solved.
concerto_add_test(scaling_test scaling_test.cpp)

# QpSettings::check() and the solvers' refusal of settings outside their ranges.
concerto_add_test(qp_settings_test qp_settings_test.cpp)

# The controller's own QPs (bench/data/control_qp): optimal, and in no more iterations than pinned.
concerto_add_test(control_qp_files_test control_qp_files_test.cpp)
target_compile_definitions(control_qp_files_test PRIVATE CONCERTO_CONTROL_QP_DATA_DIR="${PROJECT_SOURCE_DIR}/bench/data/control_qp")

# The QPs of a control cycle by their structure (eTaSL's slack form): the work a solve takes.
concerto_add_test(control_qp_test control_qp_test.cpp)
