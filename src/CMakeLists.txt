ctamp_add_module(pddl SOURCES
  pddl/error.cpp pddl/ast.cpp pddl/lexer.cpp pddl/parser.cpp pddl/validator.cpp)
ctamp_add_module(task SOURCES
  task/grounder.cpp task/heuristics.cpp task/lmcut.cpp task/search.cpp
  PUBLIC_DEPS ctamp::pddl)

add_library(ctamp_ctamp INTERFACE)
add_library(ctamp::ctamp ALIAS ctamp_ctamp)
set_target_properties(ctamp_ctamp PROPERTIES EXPORT_NAME ctamp)
target_link_libraries(ctamp_ctamp INTERFACE ctamp::pddl ctamp::task)
