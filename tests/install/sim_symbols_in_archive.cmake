# Lists the symbols of the simulations (the simulated Sunrise, KRC, arm and drive, the
# faulty link, the in-process bus) defined in the static library ARCHIVE, by `nm -C`.
# EXPECT=none fails when there is one (a simulation compiled into a production port
# library); EXPECT=some fails when there is none (the positive control on the sim library:
# the check sees what it looks for).
set(pattern "Simulated[A-Za-z]*|FaultyLink|InProcessBus")
execute_process(COMMAND ${NM} -C --defined-only ${ARCHIVE} RESULT_VARIABLE rc OUTPUT_VARIABLE symbols ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "nm failed (${rc}) on ${ARCHIVE}: ${err}")
endif()
string(REGEX MATCHALL "[^\n]*(${pattern})[^\n]*" hits "${symbols}")
list(LENGTH hits count)
if(EXPECT STREQUAL "none" AND count GREATER 0)
  list(SUBLIST hits 0 5 first)
  list(JOIN first "\n  " shown)
  message(FATAL_ERROR "${ARCHIVE} defines ${count} simulation symbols, e.g.\n  ${shown}")
elseif(EXPECT STREQUAL "some" AND count EQUAL 0)
  message(FATAL_ERROR "${ARCHIVE} defines no symbol matching ${pattern}: the check would not see a simulation")
endif()
message(STATUS "${ARCHIVE}: ${count} simulation symbols (expected ${EXPECT})")
