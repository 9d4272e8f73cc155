# Runs one compile of SOURCE (a compile-fail test or its twin) and checks the outcome.
# -DCOMPILER=... -DSOURCE=... -DFLAGS="a;b" -DEXPECT=fail|pass [-DMESSAGE=regex]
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
  if(NOT all MATCHES "${MESSAGE}")
    message(FATAL_ERROR "${SOURCE} failed to compile, but without the expected message '${MESSAGE}':\n${all}")
  endif()
  message(STATUS "failed as expected with '${MESSAGE}': ${SOURCE}")
endif()
