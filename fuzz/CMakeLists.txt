# libFuzzer targets, one per input path (issue 8). Configured only with
# -DCTAMP_FUZZ=ON and clang; scripts/fuzz.sh builds and runs them.
set(CTAMP_FUZZ_TARGETS "" CACHE INTERNAL "")

function(ctamp_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${F_LIBS} ctamp_build_flags)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(CTAMP_FUZZ_TARGETS ${CTAMP_FUZZ_TARGETS} ${name} CACHE INTERNAL "")
endfunction()

ctamp_add_fuzzer(fuzz_pddl_domain LIBS ctamp::task)
ctamp_add_fuzzer(fuzz_pddl_problem LIBS ctamp::task)
ctamp_add_fuzzer(fuzz_plan LIBS ctamp::pddl)
if(TARGET ctamp::io)
  ctamp_add_fuzzer(fuzz_scene LIBS ctamp::io)
  ctamp_add_fuzzer(fuzz_urdf LIBS ctamp::robot)
endif()

add_custom_target(ctamp_fuzzers DEPENDS ${CTAMP_FUZZ_TARGETS})
