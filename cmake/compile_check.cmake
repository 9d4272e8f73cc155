# Runs one compile of SOURCE (a compile-fail test or its twin) and checks the outcome.
# -DCOMPILER=... -DSOURCE=... -DFLAGS="a;b" -DEXPECT=fail|pass [-DMESSAGE=regex] [-DALSO=regex]
#   [-DMAX_LINE=n] [-DMAX_BYTES=n]
# A failing compile's first error line must hold MESSAGE (the rule is the first thing the
# user reads, not a consequence of it), and the whole diagnostic ALSO where given (e.g. the
# names of what broke the rule, as the checking template's arguments print them). Where
# given, the first error is on one of the diagnostic's first MAX_LINE lines, and the whole
# diagnostic (stdout and stderr) holds at most MAX_BYTES bytes.
execute_process(COMMAND ${COMPILER} ${FLAGS} -fsyntax-only ${SOURCE}
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
set(all "${out}${err}")
if(EXPECT STREQUAL "pass")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "expected ${SOURCE} to compile, it did not:\n${all}")
  endif()
  message(STATUS "compiled as expected: ${SOURCE}")
else()
  if(rc EQUAL 0)
    message(FATAL_ERROR "expected ${SOURCE} to fail to compile, it compiled")
  endif()
  string(REGEX MATCH "[^\n]*error:[^\n]*" first_error "${all}")
  if(NOT first_error MATCHES "${MESSAGE}")
    message(FATAL_ERROR "${SOURCE}: the first error does not state the rule '${MESSAGE}':\n${first_error}\n\n${all}")
  endif()
  if(DEFINED MAX_LINE)
    string(FIND "${all}" "${first_error}" first_error_at)
    string(SUBSTRING "${all}" 0 ${first_error_at} before_first_error)
    string(REGEX MATCHALL "\n" newlines "${before_first_error}")
    list(LENGTH newlines first_error_line)
    math(EXPR first_error_line "${first_error_line} + 1")
    if(first_error_line GREATER MAX_LINE)
      message(FATAL_ERROR "${SOURCE}: the first error is on line ${first_error_line} of the diagnostic, not within its first ${MAX_LINE}:\n${all}")
    endif()
  endif()
  if(DEFINED MAX_BYTES)
    string(LENGTH "${all}" all_bytes)
    if(all_bytes GREATER MAX_BYTES)
      message(FATAL_ERROR "${SOURCE}: the diagnostic holds ${all_bytes} bytes, more than ${MAX_BYTES}:\n${all}")
    endif()
  endif()
  if(DEFINED ALSO AND NOT all MATCHES "${ALSO}")
    message(FATAL_ERROR "${SOURCE} failed with the rule but its diagnostic lacks '${ALSO}':\n${all}")
  endif()
  message(STATUS "failed as expected with '${MESSAGE}': ${SOURCE}")
endif()
