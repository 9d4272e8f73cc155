# concerto::concerto: the header-only core plus the code that is not a template and not
# real-time (file formats, diagnostics).
add_library(concerto STATIC
  chain_file.cpp
  qp_file.cpp
  text_file.cpp
)
add_library(concerto::concerto ALIAS concerto)
set_target_properties(concerto PROPERTIES EXPORT_NAME concerto)
target_link_libraries(concerto PUBLIC concerto_core PRIVATE $<BUILD_INTERFACE:concerto_warnings>)
