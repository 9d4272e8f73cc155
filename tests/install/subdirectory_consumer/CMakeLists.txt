# A project that brings concerto in as source, add_subdirectory(concerto): it gets the
# libraries only (tests, bench and board default OFF below a top-level project), needs only
# Eigen, and builds the same programs as the find_package consumer against the same target
# names.
cmake_minimum_required(VERSION 3.22)
project(concerto_subdirectory_consumer LANGUAGES CXX)
set(CONCERTO_SOURCE_DIR "" CACHE PATH "concerto's source tree")
add_subdirectory(${CONCERTO_SOURCE_DIR} concerto)
foreach(option IN ITEMS CONCERTO_BUILD_TESTS CONCERTO_BUILD_BENCH CONCERTO_BUILD_BOARD)
  if(${option})
    message(FATAL_ERROR "${option} is ON below a top-level project: it must default OFF there")
  endif()
endforeach()
include(${CMAKE_CURRENT_LIST_DIR}/../consumer/concerto_programs.cmake)
