find_package(CLI11 REQUIRED)
set(CTAMP_BENCH_IPC_DIR "${PROJECT_SOURCE_DIR}/../shared/benchmarks/ipc" CACHE PATH "IPC benchmark folder")

add_executable(pddl_bench pddl_bench.cpp)
target_link_libraries(pddl_bench PRIVATE ctamp::task ctamp_build_flags)
target_compile_definitions(pddl_bench PRIVATE CTAMP_DEFAULT_IPC_DIR="${CTAMP_BENCH_IPC_DIR}")

add_executable(task_bench task_bench.cpp)
target_link_libraries(task_bench PRIVATE ctamp::pddl CLI11::CLI11 ctamp_build_flags)
target_compile_definitions(task_bench PRIVATE CTAMP_DEFAULT_IPC_DIR="${CTAMP_BENCH_IPC_DIR}"
                           CTAMP_TASK_EXE="$<TARGET_FILE:ctamp-task>"
                           CTAMP_CONTAINERS_GENERATOR="${CMAKE_CURRENT_SOURCE_DIR}/gen_containers.py"
                           CTAMP_CONTAINERS_DIR="${CMAKE_CURRENT_BINARY_DIR}/containers")
add_dependencies(task_bench ctamp-task)

if(TARGET ctamp::geometry)
  find_package(fcl REQUIRED)
  add_executable(geometry_bench geometry_bench.cpp)
  target_link_libraries(geometry_bench PRIVATE ctamp::geometry fcl ctamp_build_flags)
endif()

if(TARGET ctamp::motion)
  add_executable(motion_bench motion_bench.cpp)
  target_link_libraries(motion_bench PRIVATE ctamp::motion CLI11::CLI11 ctamp_build_flags)
  target_compile_definitions(motion_bench PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()

if(TARGET ctamp::tamp)
  add_executable(tamp_bench tamp_bench.cpp tamp_bench_scenes.cpp)
  target_link_libraries(tamp_bench PRIVATE ctamp::tamp CLI11::CLI11 ctamp_build_flags)
  target_compile_definitions(tamp_bench PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()

if(TARGET ctamp::execution)
  add_executable(fault_bench fault_bench.cpp)
  target_link_libraries(fault_bench PRIVATE ctamp::execution CLI11::CLI11 ctamp_build_flags)
  target_compile_definitions(fault_bench PRIVATE CTAMP_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
endif()
