# Hardware I/O backends (DESIGN.md section 2): they know nothing of skills. Each port folder
# holds its production library and, in sim/, the simulated controllers, drives and buses for
# tests and demos as their own library, never linked into the production one:
#   concerto::fri            fri/            KUKA FRI: LWR4 (FRI 1.0) and LBR iiwa (Sunrise) codecs, sessions, UDP, the dual-arm link
#   concerto::fri_sim        fri/sim/        the simulated Sunrise and KRC, their arm and their faulty link
#   concerto::socketcan      socketcan/      SocketCAN transport, the CANopen CiA 301 / 402 master
#   concerto::socketcan_sim  socketcan/sim/  the simulated CiA 402 drive and the in-process bus
#
# Include spelling, the same in-tree and installed: "fri/..." and "socketcan/..." (sims
# "fri/sim/..." and "socketcan/sim/..."), namespaces concerto::fri and concerto::socketcan.
# In-tree the include directory is this folder; installed it is
# <includedir>/concerto/ports, a directory that holds only fri/ and socketcan/, so the two
# prefixes are all a consumer's include path gains. (Not <includedir>/concerto/port: that
# folder holds the shared data types, and putting it on the path would expose them as bare
# "wrench.hpp" and the like.)
set(CONCERTO_PORT_INCLUDEDIR ${CMAKE_INSTALL_INCLUDEDIR}/concerto/ports)

# concerto_port_library(NAME ALIAS_NAME source...): a port's static library, its headers
# included as above, exported as concerto::ALIAS_NAME.
function(concerto_port_library name alias_name)
  add_library(${name} STATIC ${ARGN})
  add_library(concerto::${alias_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${alias_name})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/port>
                                            $<INSTALL_INTERFACE:${CONCERTO_PORT_INCLUDEDIR}>)
  target_link_libraries(${name} PRIVATE $<BUILD_INTERFACE:concerto_warnings>)
  install(TARGETS ${name} EXPORT concertoTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# concerto_port_headers(SUBDIR): installs this folder's headers as "SUBDIR/..." (sim/ apart).
function(concerto_port_headers subdir)
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CONCERTO_PORT_INCLUDEDIR}/${subdir}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "sim" EXCLUDE)
endfunction()

add_subdirectory(fri)
add_subdirectory(socketcan)
