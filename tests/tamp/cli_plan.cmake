# ctamp-plan on general goals end to end: the transport example's plan and its
# solution.json final_state (the can on table2's top, the hand empty, the base
# back at the start), the same plan from the same seed in two processes, and a
# misspelt goal name as bad input (exit 2, the scene file, its line, task.goal
# and the name).
#   cmake -DPLAN=<ctamp-plan> -DEXAMPLES=<examples dir> -DOUT=<dir> -P cli_plan.cmake
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${PLAN}" "${EXAMPLES}/transport/transport.yaml" --out "${OUT}"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "ctamp-plan on transport exited ${rc}\n${out}\n${err}")
endif()
file(READ "${OUT}/solution.json" j)
string(JSON status GET "${j}" status)
string(JSON held TYPE "${j}" final_state held)
string(JSON bx GET "${j}" final_state base 0)
string(JSON by GET "${j}" final_state base 1)
string(JSON cz GET "${j}" final_state objects can 2)
string(JSON cy GET "${j}" final_state objects can 1)
string(JSON mug1x GET "${j}" final_state objects mug1 0)
# table2's top: y in [1.95, 2.45] at 0.7 m; the can's centre 6 cm above it.
if(NOT status STREQUAL "solved" OR NOT held STREQUAL "NULL" OR cy LESS 1.95 OR cy GREATER 2.45 OR cz LESS 0.75
   OR cz GREATER 0.78)
  message(FATAL_ERROR "unexpected final_state: status ${status}, held ${held}, can y ${cy} z ${cz}\n${j}")
endif()
if(bx GREATER 0.1 OR bx LESS -0.1 OR by GREATER 0.1 OR by LESS -0.1)
  message(FATAL_ERROR "the base should end at the start (0, 0), ends at (${bx}, ${by})")
endif()
if(NOT mug1x EQUAL -2.2)
  message(FATAL_ERROR "a distractor moved: mug1 x ${mug1x}")
endif()
# One seed drives every random choice: two processes with the same seed give
# the same plan (the actions with their arguments, durations and efforts).
foreach(run a b)
  execute_process(COMMAND "${PLAN}" "${EXAMPLES}/rearrange/rearrange.yaml" --seed 7 --out "${OUT}/seed7${run}"
                  RESULT_VARIABLE rc_${run} OUTPUT_QUIET ERROR_QUIET)
  file(READ "${OUT}/seed7${run}/solution.json" j_${run})
  string(JSON actions_${run} GET "${j_${run}}" actions)
  string(JSON effort_${run} GET "${j_${run}}" total_effort)
endforeach()
if(NOT rc_a EQUAL 0 OR NOT actions_a STREQUAL actions_b OR NOT effort_a STREQUAL effort_b)
  message(FATAL_ERROR "seed 7 twice: exit ${rc_a}/${rc_b}, efforts ${effort_a} and ${effort_b}, the actions differ")
endif()
# A misspelt surface: bad input naming the file, the key and the name.
file(READ "${EXAMPLES}/transport/transport.yaml" scene)
string(REPLACE "../robots/" "${EXAMPLES}/robots/" scene "${scene}")
string(REPLACE "../../pddl/" "${EXAMPLES}/../pddl/" scene "${scene}")
string(REPLACE "(on can table2_top)" "(on can tabel2_top)" scene "${scene}")
file(WRITE "${OUT}/misspelt.yaml" "${scene}")
execute_process(COMMAND "${PLAN}" "${OUT}/misspelt.yaml" RESULT_VARIABLE rc2 OUTPUT_VARIABLE out2 ERROR_VARIABLE err2)
if(NOT rc2 EQUAL 2 OR NOT err2 MATCHES "misspelt.yaml:[0-9]+:[0-9]+: task.goal: unknown surface 'tabel2_top'")
  message(FATAL_ERROR "misspelt goal: exit ${rc2}, stderr: ${err2}")
endif()
