# Leak check of the command-line tools (scripts/leakcheck.sh): LeakSanitizer, ASan and UBSan
# over IPC benchmarks, the examples and malformed inputs, with the expected exit statuses.
# Registered only in sanitizer builds (-DCTAMP_SANITIZE=ON); label `leakcheck`.
if(CTAMP_SANITIZE)
  find_program(CTAMP_BASH bash)
  find_program(CTAMP_TIMEOUT timeout)
  if(NOT CTAMP_BASH OR NOT CTAMP_TIMEOUT)
    message(WARNING "ctamp: bash or timeout not found: the leakcheck tests are not added")
    return()
  endif()
  set(_leakcheck_groups validate task)
  if(TARGET ctamp-plan)
    list(APPEND _leakcheck_groups plan)
  endif()
  foreach(_group IN LISTS _leakcheck_groups)
    add_test(NAME leakcheck_${_group}
             COMMAND ${CTAMP_BASH} ${PROJECT_SOURCE_DIR}/scripts/leakcheck.sh ${PROJECT_BINARY_DIR} ${_group})
    set_tests_properties(leakcheck_${_group} PROPERTIES
      LABELS leakcheck TIMEOUT 1500
      ENVIRONMENT "CTAMP_IPC_DIR=${CTAMP_BENCH_DIR}/ipc")
  endforeach()
endif()
