# concerto: composable reactive robot skills, solved as one QP per control cycle.
cmake_minimum_required(VERSION 3.22)
project(concerto VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CONCERTO_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CONCERTO_BUILD_BENCH "Build the Google Benchmark and latency tools" ON)
option(CONCERTO_BUILD_BOARD "Build the board targets and host tools" ON)
# Off for a user's build (a newer compiler's new warning must not break it); CI turns it on
# (CONCERTO_WARNINGS_AS_ERRORS=ON in the environment of scripts/test and scripts/firmware).
option(CONCERTO_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CONCERTO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer (no recover)" OFF)
# ThreadSanitizer cannot share a binary with ASan; ./scripts/test --tsan builds with it only
# the suites labelled `threaded` (tests/CMakeLists.txt).
option(CONCERTO_SANITIZE_THREAD "Build with ThreadSanitizer" OFF)
set(CONCERTO_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "The shared reference folder (DESIGN.md, refdata/, fri/, can/); tests that need it skip where it is absent")

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

# Warnings for the project's own code only; Eigen comes in as a SYSTEM include.
add_library(concerto_warnings INTERFACE)
target_compile_options(concerto_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       $<$<BOOL:${CONCERTO_WARNINGS_AS_ERRORS}>:-Werror>)
if(CONCERTO_SANITIZE AND CONCERTO_SANITIZE_THREAD)
  message(FATAL_ERROR "CONCERTO_SANITIZE (ASan + UBSan) and CONCERTO_SANITIZE_THREAD (TSan) exclude each other")
endif()
if(CONCERTO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()
if(CONCERTO_SANITIZE_THREAD)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# concerto::core: the header-only control path (core, math, kinematics, expr, port data).
add_library(concerto_core INTERFACE)
add_library(concerto::core ALIAS concerto_core)
set_target_properties(concerto_core PROPERTIES EXPORT_NAME core)
target_include_directories(concerto_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(concerto_core INTERFACE Eigen3::Eigen)
target_compile_features(concerto_core INTERFACE cxx_std_20)

add_subdirectory(lib)      # concerto::concerto: core + file formats and diagnostics (not RT)
add_subdirectory(port)     # concerto::fri: hardware I/O backends
if(CONCERTO_BUILD_BOARD)
  add_subdirectory(board)
endif()
if(CONCERTO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONCERTO_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Installation and the package config behind find_package(concerto).
install(DIRECTORY include/concerto DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS concerto_core concerto EXPORT concertoTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# concerto::urdf (URDF import) where it was built; concertoConfig.cmake then finds its parsers.
set(CONCERTO_WITH_URDF OFF)
if(TARGET concerto_urdf)
  set(CONCERTO_WITH_URDF ON)
  install(TARGETS concerto_urdf EXPORT concertoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endif()
install(EXPORT concertoTargets NAMESPACE concerto:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concerto)
configure_package_config_file(cmake/concertoConfig.cmake.in ${PROJECT_BINARY_DIR}/concertoConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concerto)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/concertoConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/concertoConfig.cmake ${PROJECT_BINARY_DIR}/concertoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concerto)
