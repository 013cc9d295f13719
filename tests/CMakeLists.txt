find_package(GTest REQUIRED)
include(GoogleTest)

# The shared benchmark inputs live beside the checkout (../shared), as in CI.
if(DEFINED ENV{CTAMP_SHARED_DIR})
  set(_bench_default "$ENV{CTAMP_SHARED_DIR}/benchmarks")
else()
  get_filename_component(_bench_default "${PROJECT_SOURCE_DIR}/../shared/benchmarks" ABSOLUTE)
endif()
set(CTAMP_BENCH_DIR "${_bench_default}" CACHE PATH "The shared benchmark inputs")
if(NOT EXISTS "${CTAMP_BENCH_DIR}/ipc/instances.tsv")
  message(WARNING "ctamp: ${CTAMP_BENCH_DIR}/ipc not found: the benchmark-based tests will fail. "
                  "Put shared/ beside the checkout or set CTAMP_SHARED_DIR.")
endif()
set(CTAMP_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# Debian's interpreter, whose packages (python3-numpy, python3-pytest, python3-jsonschema)
# scripts/deps.sh installs, before any other on the PATH (pyenv, a venv) unless one is
# asked for: it runs the Python tests, the schema check and the browser test.
if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter)

# ctamp_add_gtest(NAME SOURCES ... LIBS ...)
function(ctamp_add_gtest name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    set(T_LABEL unit)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ctamp_build_flags)
  target_compile_definitions(${name} PRIVATE
    CTAMP_BENCH_DIR="${CTAMP_BENCH_DIR}" CTAMP_TEST_DATA_DIR="${CTAMP_TEST_DATA_DIR}"
    CTAMP_PDDL_DIR="${CTAMP_PDDL_SOURCE_DIR}")
  # The robot models' proofs are cached in the build tree, not the user's home.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${T_LABEL}
                       ENVIRONMENT "CTAMP_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
endfunction()

ctamp_add_gtest(test_pddl_parser SOURCES pddl/test_parser.cpp pddl/test_parse_errors.cpp LIBS ctamp::pddl)
ctamp_add_gtest(test_pddl_validator SOURCES pddl/test_validator.cpp LIBS ctamp::pddl)

# ---- packaging: install into a scratch prefix, then build and run a consumer project.
option(CTAMP_PACKAGE_TESTS "Add the install/consumer and module-isolation tests" ON)
if(CTAMP_PACKAGE_TESTS AND CTAMP_INSTALL)
  set(_prefix ${CMAKE_CURRENT_BINARY_DIR}/scratch-prefix)
  add_test(NAME package_install
           COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${_prefix})
  set_tests_properties(package_install PROPERTIES FIXTURES_SETUP ctamp_installed LABELS package)
  add_test(NAME package_consumer
           COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer-build
                   --build-generator ${CMAKE_GENERATOR}
                   --build-options -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_BUILD_TYPE=Release
                   --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
  set_tests_properties(package_consumer PROPERTIES FIXTURES_REQUIRED ctamp_installed LABELS package)
  if(NOT CTAMP_SYMBOLIC_ONLY)
    # The installed tool runs from the prefix alone (RPATH), on an installed example.
    add_test(NAME package_installed_tool
             COMMAND ${CMAKE_COMMAND} -E env --unset=LD_LIBRARY_PATH ${_prefix}/${CMAKE_INSTALL_BINDIR}/ctamp-plan
                     ${_prefix}/${CMAKE_INSTALL_DATADIR}/ctamp/examples/namo/short_detour.yaml)
    set_tests_properties(package_installed_tool PROPERTIES FIXTURES_REQUIRED ctamp_installed LABELS package
                         PASS_REGULAR_EXPRESSION "solved: total effort")
    # examples/custom_skill: a skill of one's own, from a project against the installed package.
    add_test(NAME package_custom_skill
             COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${PROJECT_SOURCE_DIR}/examples/custom_skill
                     ${CMAKE_CURRENT_BINARY_DIR}/custom-skill-build
                     --build-generator ${CMAKE_GENERATOR}
                     --build-options -DCMAKE_PREFIX_PATH=${_prefix} -DCMAKE_BUILD_TYPE=Release
                     --test-command ${CMAKE_CTEST_COMMAND} --output-on-failure)
    set_tests_properties(package_custom_skill PROPERTIES FIXTURES_REQUIRED ctamp_installed LABELS package)
  endif()

  # pddl and task must build with none of OMPL, FCL, urdfdom or assimp findable.
  add_test(NAME symbolic_modules_build_alone
           COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DBIN=${CMAKE_CURRENT_BINARY_DIR}/symbolic-only
                   -DGEN=${CMAKE_GENERATOR} -P ${CMAKE_CURRENT_SOURCE_DIR}/symbolic_only.cmake)
  set_tests_properties(symbolic_modules_build_alone PROPERTIES LABELS package TIMEOUT 900)
endif()
ctamp_add_gtest(test_task SOURCES task/test_grounder.cpp task/test_search.cpp task/test_cost_view.cpp task/test_conditional.cpp LIBS ctamp::task)
add_test(NAME cli_task COMMAND ${CMAKE_COMMAND} -DTASK=$<TARGET_FILE:ctamp-task>
         -DVALIDATE=$<TARGET_FILE:ctamp-validate> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_task
         -P ${CMAKE_CURRENT_SOURCE_DIR}/task/cli_task.cmake)
set_tests_properties(cli_task PROPERTIES LABELS unit TIMEOUT 120)
# Inputs found by the fuzz targets (fuzz/), through the targets' own code paths.
ctamp_add_gtest(test_fuzz_regressions_pddl SOURCES pddl/test_fuzz_regressions.cpp LIBS ctamp::task)
target_include_directories(test_fuzz_regressions_pddl PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)

if(TARGET ctamp::geometry)
  ctamp_add_gtest(test_geometry SOURCES geometry/test_geometry.cpp LIBS ctamp::geometry)
endif()

if(TARGET ctamp::io)
  ctamp_add_gtest(test_scene SOURCES io/test_scene.cpp io/test_world_builder.cpp LIBS ctamp::io)
  target_compile_definitions(test_scene PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  ctamp_add_gtest(test_fuzz_regressions_io SOURCES io/test_fuzz_regressions.cpp LIBS ctamp::io)
  target_include_directories(test_fuzz_regressions_io PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
endif()

if(TARGET ctamp::robot)
  ctamp_add_gtest(test_robot SOURCES robot/test_robot.cpp robot/test_srdf.cpp LIBS ctamp::robot)
  target_compile_definitions(test_robot PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()

if(TARGET ctamp::motion)
  ctamp_add_gtest(test_motion SOURCES motion/test_timing.cpp motion/test_planner.cpp motion/test_robot_motion.cpp motion/test_base_grid.cpp motion/test_crossing_route.cpp motion/test_swept_check.cpp
                  LIBS ctamp::motion)
  target_compile_definitions(test_motion PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()

if(TARGET ctamp::tamp)
  # Whole planning runs: integration tests. Under the sanitizers only one runs (scripts/test.sh):
  # the others run out of their wall-clock budgets there (docs/robustness.md).
  ctamp_add_gtest(test_goal SOURCES tamp/test_goal.cpp tamp/test_traverse.cpp tamp/test_problem_builder.cpp LIBS ctamp::tamp)
  target_compile_definitions(test_goal PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  ctamp_add_gtest(test_tamp SOURCES tamp/test_namo.cpp tamp/test_goals_plan.cpp tamp/test_skills.cpp tamp/test_slide.cpp tamp/test_session.cpp LIBS ctamp::tamp LABEL integration)
  target_compile_definitions(test_tamp PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  ctamp_add_gtest(test_execution SOURCES execution/test_execution.cpp execution/test_other_robot.cpp
                  LIBS ctamp::execution LABEL integration)
  target_compile_definitions(test_execution PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  add_test(NAME cli_execute COMMAND ${CMAKE_COMMAND} -DPLAN=$<TARGET_FILE:ctamp-plan>
           -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_execute
           -P ${CMAKE_CURRENT_SOURCE_DIR}/execution/cli_execute.cmake)
  set_tests_properties(cli_execute PROPERTIES LABELS integration)
  ctamp_add_gtest(test_viewer SOURCES viewer/test_viewer.cpp LIBS ctamp::viewer LABEL integration)
  find_package(nlohmann_json REQUIRED)
  target_link_libraries(test_viewer PRIVATE nlohmann_json::nlohmann_json)
  target_compile_definitions(test_viewer PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  # The viewer in a real browser (Debian's chromium and libjs-three).
  find_program(CTAMP_CHROMIUM NAMES chromium chromium-browser)
  if(CTAMP_CHROMIUM AND EXISTS /usr/share/javascript/three/three.min.js)
    add_test(NAME viewer_browser COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/viewer/browser_test.py
             $<TARGET_FILE:ctamp-plan> ${CTAMP_CHROMIUM} ${PROJECT_SOURCE_DIR}/examples ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
    set_tests_properties(viewer_browser PROPERTIES LABELS integration TIMEOUT 600
                         ENVIRONMENT "CTAMP_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
  else()
    message(WARNING "ctamp: chromium or libjs-three not found: the viewer's browser test is not added (Debian: chromium libjs-three)")
  endif()
  add_test(NAME cli_plan COMMAND ${CMAKE_COMMAND} -DPLAN=$<TARGET_FILE:ctamp-plan>
           -DEXAMPLES=${PROJECT_SOURCE_DIR}/examples -DOUT=${CMAKE_CURRENT_BINARY_DIR}/cli_plan
           -P ${CMAKE_CURRENT_SOURCE_DIR}/tamp/cli_plan.cmake)
  set_tests_properties(cli_plan PROPERTIES LABELS integration)
endif()
include(${CMAKE_CURRENT_SOURCE_DIR}/leakcheck.cmake)

# The Python module (src/python) with pytest, when both are there.
if(CTAMP_PYTHON_MODULE_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest EQUAL 0)
    add_test(NAME python_bindings
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_bindings PROPERTIES LABELS integration TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${CTAMP_PYTHON_MODULE_DIR};CTAMP_EXAMPLES_DIR=${PROJECT_SOURCE_DIR}/examples;CTAMP_PLAN=$<TARGET_FILE:ctamp-plan>;CTAMP_BENCH_DIR=${CTAMP_BENCH_DIR}")
  else()
    message(WARNING "ctamp: pytest or numpy not found: the Python tests are not added (Debian: python3-pytest python3-numpy)")
  endif()
endif()

# Every example's solution.json against docs/solution.schema.json (python3-jsonschema).
if(TARGET ctamp-plan)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import jsonschema" RESULT_VARIABLE _no_jsonschema OUTPUT_QUIET ERROR_QUIET)
  if(_no_jsonschema EQUAL 0)
    add_test(NAME solution_schema
             COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/schema/validate_solutions.py
                     $<TARGET_FILE:ctamp-plan> ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/solution_schema)
    set_tests_properties(solution_schema PROPERTIES LABELS integration TIMEOUT 900
                         ENVIRONMENT "CTAMP_CACHE_DIR=${CMAKE_BINARY_DIR}/test_cache")
  else()
    message(WARNING "ctamp: python3-jsonschema not found: solution.json is not checked against its schema")
  endif()
endif()
