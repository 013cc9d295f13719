# Command-line tools; installed to <prefix>/bin.
add_executable(ctamp-validate ctamp_validate.cpp)
target_link_libraries(ctamp-validate PRIVATE ctamp::pddl ctamp_build_flags)
set(CTAMP_APPS ctamp-validate PARENT_SCOPE)
