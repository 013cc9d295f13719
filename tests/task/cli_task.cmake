# ctamp-task end to end: the plan in IPC format with its cost, and each exit
# code of the command line (0 plan, 10 proven unsolvable, 12 limit reached,
# 2 bad input naming file, line and column); the plan file passes ctamp-validate.
#   cmake -DTASK=<ctamp-task> -DVALIDATE=<ctamp-validate> -DOUT=<dir> -P cli_task.cmake
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
file(WRITE "${OUT}/domain.pddl" "(define (domain graph)
  (:requirements :strips :typing :action-costs)
  (:types node)
  (:predicates (at ?n - node) (edge ?a ?b - node) (seen ?n - node))
  (:functions (total-cost) - number (w ?a ?b - node) - number)
  (:action go :parameters (?a ?b - node)
    :precondition (and (at ?a) (edge ?a ?b))
    :effect (and (not (at ?a)) (at ?b) (seen ?b) (increase (total-cost) (w ?a ?b)))))
")
# The cheapest route s-r-t costs 2; s-t directly costs 10.
file(WRITE "${OUT}/route.pddl" "(define (problem route) (:domain graph)
  (:objects s p q r t - node)
  (:init (at s) (edge s p) (edge p q) (edge q t) (edge s r) (edge r t) (edge s t)
         (= (w s p) 3) (= (w p q) 3) (= (w q t) 3) (= (w s r) 1) (= (w r t) 1) (= (w s t) 10)
         (= (total-cost) 0))
  (:goal (at t))
  (:metric minimize (total-cost)))
")
# One-way edges: t is seen only by leaving s for good.
file(WRITE "${OUT}/oneway.pddl" "(define (problem oneway) (:domain graph)
  (:objects s t - node)
  (:init (at s) (edge s t) (= (w s t) 1) (= (total-cost) 0))
  (:goal (and (seen t) (at s)))
  (:metric minimize (total-cost)))
")
file(WRITE "${OUT}/broken.pddl" "(define (problem broken) (:domain graph)
  (:objects s t - node)
  (:init (at s) (edge s t)
  (:goal (at t)))
")

execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/route.pddl" --search astar --plan-file "${OUT}/plan.txt"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "astar on route: exit ${rc}\n${out}\n${err}")
endif()
if(NOT out MATCHES "\\(go s r\\)\n\\(go r t\\)\n; cost = 2 \\(total-cost\\)")
  message(FATAL_ERROR "astar on route: expected the plan (go s r) (go r t) of cost 2:\n${out}")
endif()
foreach(stat "; status = solved" "; expansions = " "; search memory = ")
  string(FIND "${out}" "${stat}" at)
  if(at LESS 0)
    message(FATAL_ERROR "no '${stat}' in the output:\n${out}")
  endif()
endforeach()
execute_process(COMMAND "${VALIDATE}" "${OUT}/domain.pddl" "${OUT}/route.pddl" "${OUT}/plan.txt"
                RESULT_VARIABLE vrc OUTPUT_VARIABLE vout ERROR_VARIABLE verr)
if(NOT vrc EQUAL 0)
  message(FATAL_ERROR "the plan file does not validate: exit ${vrc}\n${vout}\n${verr}")
endif()

# The default (FF's) and the anytime mode also find a plan; anytime ends at the optimum, proven.
foreach(search ff anytime)
  execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/route.pddl" --search ${search} --time-limit 30
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${search} on route: exit ${rc}\n${out}\n${err}")
  endif()
  if(search STREQUAL "anytime" AND (NOT out MATCHES "; cost = 2 " OR out MATCHES "stopped"))
    message(FATAL_ERROR "anytime on route: expected cost 2, proven before the time limit:\n${out}")
  endif()
endforeach()

execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/oneway.pddl"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 10 OR NOT out MATCHES "unsolvable")
  message(FATAL_ERROR "oneway: expected exit 10 (unsolvable), got ${rc}\n${out}\n${err}")
endif()

execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/route.pddl" --search astar --heuristic blind
                        --max-expansions 1
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 12 OR NOT out MATCHES "limit reached")
  message(FATAL_ERROR "one expansion: expected exit 12 (limit reached), got ${rc}\n${out}\n${err}")
endif()

# A deadline that has passed before grounding begins: the grounding itself stops.
execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/route.pddl" --time-limit 1e-9
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 12 OR NOT out MATCHES "limit reached: time limit reached while grounding")
  message(FATAL_ERROR "a passed deadline: expected exit 12 while grounding, got ${rc}\n${out}\n${err}")
endif()

execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/broken.pddl"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "broken.pddl:[0-9]+:[0-9]+")
  message(FATAL_ERROR "broken problem: expected exit 2 and file:line:col, got ${rc}\n${out}\n${err}")
endif()
execute_process(COMMAND "${TASK}" "${OUT}/domain.pddl" "${OUT}/route.pddl" --search bogus
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "bogus")
  message(FATAL_ERROR "unknown search: expected exit 2 naming it, got ${rc}\n${out}\n${err}")
endif()
