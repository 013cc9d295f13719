# ctamp-plan --execute end to end: runs the NAMO example with a dropped board
# and a new obstacle, then checks the exit code and execution.json (outcome,
# replans, events, accounting) and that execution.svg was written.
#   cmake -DPLAN=<ctamp-plan> -DEXAMPLES=<examples dir> -DOUT=<dir> -P cli_execute.cmake
file(REMOVE_RECURSE "${OUT}")
execute_process(
  COMMAND "${PLAN}" "${EXAMPLES}/namo/long_detour.yaml" --execute
          --faults "${EXAMPLES}/replanning/dropped_and_blocked.yaml" --out "${OUT}"
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ctamp-plan --execute exited ${rc}\n${out}\n${err}")
endif()
if(NOT EXISTS "${OUT}/execution.svg")
  message(FATAL_ERROR "no execution.svg")
endif()
file(READ "${OUT}/execution.json" j)
string(JSON outcome GET "${j}" outcome)
string(JSON replans GET "${j}" replans)
string(JSON accounted GET "${j}" objects_accounted_for)
string(JSON nevents LENGTH "${j}" events)
string(JSON nfaults LENGTH "${j}" faults)
string(JSON executed GET "${j}" executed_effort)
string(JSON planned GET "${j}" planned_effort)
if(NOT outcome STREQUAL "succeeded" OR NOT replans EQUAL 2 OR NOT accounted OR nfaults LESS 2 OR nevents LESS 4)
  message(FATAL_ERROR "unexpected execution.json: outcome ${outcome}, replans ${replans}, accounted ${accounted}, "
                      "${nfaults} faults, ${nevents} events\n${out}")
endif()
if(NOT executed GREATER planned)
  message(FATAL_ERROR "the faults should cost effort: executed ${executed}, planned ${planned}")
endif()
foreach(i RANGE 1)
  string(JSON injected GET "${j}" faults ${i} injected)
  if(NOT injected)
    message(FATAL_ERROR "fault ${i} was not injected:\n${j}")
  endif()
endforeach()
# A faults file with an error is bad input: exit 2 and the file:line:col of the key.
file(WRITE "${OUT}/bad.yaml" "faults:\n  - {type: drop, at: 3}\n")
execute_process(COMMAND "${PLAN}" "${EXAMPLES}/namo/long_detour.yaml" --execute --faults "${OUT}/bad.yaml"
                RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 2 OR NOT err2 MATCHES "bad.yaml:2:22: faults\\[0\\]\\.at")
  message(FATAL_ERROR "bad faults file: exit ${rc2}, stderr: ${err2}")
endif()
