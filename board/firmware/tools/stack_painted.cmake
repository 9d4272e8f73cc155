# Reads the painted high-water mark of the QEMU run (OUTPUT) and hands it to the static
# stack analysis, which fails if the run used more than the bound or the budget.
file(STRINGS ${OUTPUT} line REGEX "^stack_painted_cycle_bytes [0-9]+")
if(NOT line)
  message(FATAL_ERROR "no stack_painted_cycle_bytes line in ${OUTPUT}")
endif()
string(REGEX REPLACE "^stack_painted_cycle_bytes ([0-9]+).*" "\\1" painted "${line}")
execute_process(COMMAND ${PYTHON} ${TOOLS}/stack_budget.py --elf ${ELF} --ci-dir ${CI_DIR} --entry SysTick_Handler
                        --budget 16384 --painted ${painted} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "stack check failed")
endif()
