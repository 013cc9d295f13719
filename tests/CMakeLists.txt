find_package(GTest REQUIRED)
include(GoogleTest)

set(CTAMP_BENCH_DIR "${PROJECT_SOURCE_DIR}/../shared/benchmarks" CACHE PATH "The shared benchmark inputs")
set(CTAMP_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# ctamp_add_gtest(NAME SOURCES ... LIBS ...)
function(ctamp_add_gtest name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main ctamp_build_flags)
  target_compile_definitions(${name} PRIVATE
    CTAMP_BENCH_DIR="${CTAMP_BENCH_DIR}" CTAMP_TEST_DATA_DIR="${CTAMP_TEST_DATA_DIR}"
    CTAMP_PDDL_DIR="${CTAMP_PDDL_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

ctamp_add_gtest(test_pddl_parser SOURCES pddl/test_parser.cpp pddl/test_parse_errors.cpp LIBS ctamp::pddl)
ctamp_add_gtest(test_pddl_validator SOURCES pddl/test_validator.cpp LIBS ctamp::pddl)
