# concerto::concerto: the header-only core plus the code that is not a template and not
# real-time (file formats, diagnostics).
add_library(concerto STATIC
  chain_file.cpp
  hierarchical_qp_file.cpp
  qp_file.cpp
  text_file.cpp
)
add_library(concerto::concerto ALIAS concerto)
set_target_properties(concerto PROPERTIES EXPORT_NAME concerto)
target_link_libraries(concerto PUBLIC concerto_core PRIVATE $<BUILD_INTERFACE:concerto_warnings>)

# concerto::urdf: URDF import (include/concerto/io/urdf_import.hpp), not RT. Built where
# Debian's urdfdom (liburdfdom-dev) and yaml-cpp (libyaml-cpp-dev) are found: both stay
# private, so a user links concerto::urdf and nothing of the parsers leaks into their build.
find_package(urdfdom QUIET)
find_package(yaml-cpp QUIET)
if(urdfdom_FOUND AND yaml-cpp_FOUND)
  add_library(concerto_urdf STATIC urdf_import.cpp)
  add_library(concerto::urdf ALIAS concerto_urdf)
  set_target_properties(concerto_urdf PROPERTIES EXPORT_NAME urdf)
  target_link_libraries(concerto_urdf PUBLIC concerto
                        PRIVATE urdfdom::urdfdom_model yaml-cpp $<BUILD_INTERFACE:concerto_warnings>)
  message(STATUS "concerto: urdfdom and yaml-cpp found, building concerto::urdf and concerto-urdf")
else()
  message(STATUS "concerto: urdfdom or yaml-cpp not found (liburdfdom-dev, libyaml-cpp-dev), no concerto::urdf")
endif()
