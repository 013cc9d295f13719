# Command-line tools; installed to <prefix>/bin.
find_package(CLI11 REQUIRED)

add_executable(ctamp-validate ctamp_validate.cpp)
target_link_libraries(ctamp-validate PRIVATE ctamp::pddl ctamp_build_flags)

add_executable(ctamp-task ctamp_task.cpp)
target_link_libraries(ctamp-task PRIVATE ctamp::task CLI11::CLI11 ctamp_build_flags)

set(apps ctamp-validate ctamp-task)

if(TARGET ctamp::tamp)
  find_package(nlohmann_json REQUIRED)
  add_executable(ctamp-plan ctamp_plan.cpp solution_json.cpp)
  target_link_libraries(ctamp-plan PRIVATE ctamp::tamp ctamp::execution ctamp::viewer CLI11::CLI11 nlohmann_json::nlohmann_json ctamp_build_flags)
  list(APPEND apps ctamp-plan)
endif()
set(CTAMP_APPS ${apps} PARENT_SCOPE)
