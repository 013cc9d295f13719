# Command-line tools; installed to <prefix>/bin.
find_package(CLI11 REQUIRED)

add_executable(ctamp-validate ctamp_validate.cpp)
target_link_libraries(ctamp-validate PRIVATE ctamp::pddl ctamp_build_flags)

add_executable(ctamp-task ctamp_task.cpp)
target_link_libraries(ctamp-task PRIVATE ctamp::task CLI11::CLI11 ctamp_build_flags)

set(CTAMP_APPS ctamp-validate ctamp-task PARENT_SCOPE)
