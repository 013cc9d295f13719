ctamp_add_module(pddl SOURCES
  pddl/error.cpp pddl/ast.cpp pddl/lexer.cpp pddl/parser.cpp pddl/validator.cpp)
ctamp_add_module(task SOURCES
  task/grounder.cpp task/ground_task.cpp task/heuristics.cpp task/lmcut.cpp task/search.cpp task/goal_agenda.cpp
  PUBLIC_DEPS ctamp::pddl)

add_library(ctamp_ctamp INTERFACE)
add_library(ctamp::ctamp ALIAS ctamp_ctamp)
set_target_properties(ctamp_ctamp PROPERTIES EXPORT_NAME ctamp)
target_link_libraries(ctamp_ctamp INTERFACE ctamp::pddl ctamp::task)

if(NOT CTAMP_SYMBOLIC_ONLY)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(fcl REQUIRED)
  find_package(assimp REQUIRED)
  find_package(urdfdom REQUIRED)
  find_package(yaml-cpp REQUIRED)

  # FCL, assimp, urdfdom and yaml-cpp stay out of public headers: private links.
  ctamp_add_module(geometry SOURCES geometry/shapes.cpp geometry/mesh.cpp geometry/collision_world.cpp
    PUBLIC_DEPS Eigen3::Eigen PRIVATE_DEPS fcl assimp::assimp)
  ctamp_add_module(robot SOURCES robot/urdf_loader.cpp robot/robot_model.cpp robot/self_collision.cpp robot/reachability.cpp robot/kinematics.cpp robot/base_poses.cpp robot/srdf.cpp robot/proof_cache.cpp
    PUBLIC_DEPS ctamp::geometry PRIVATE_DEPS urdfdom::urdfdom_model)
  ctamp_add_module(io SOURCES io/scene.cpp io/scene_robot.cpp io/world_builder.cpp
    PUBLIC_DEPS ctamp::robot PRIVATE_DEPS yaml-cpp)
  target_link_libraries(ctamp_ctamp INTERFACE ctamp::geometry ctamp::robot ctamp::io)
endif()

if(NOT CTAMP_SYMBOLIC_ONLY)
  # OMPL's config gives no target and lists Boost dev libraries that may be
  # absent (deps.md): an imported target on libompl.so alone, which already
  # links the Boost runtime.
  find_package(ompl REQUIRED)
  if(NOT TARGET ctamp_ompl)
    find_library(CTAMP_OMPL_LIBRARY NAMES ompl HINTS ${OMPL_LIBRARY_DIRS} REQUIRED)
    add_library(ctamp_ompl INTERFACE)
    target_include_directories(ctamp_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
    target_link_libraries(ctamp_ompl INTERFACE ${CTAMP_OMPL_LIBRARY})
  endif()
  ctamp_add_module(motion SOURCES motion/trajectory.cpp motion/effort.cpp motion/ompl_planner.cpp
    motion/robot_motion.cpp motion/base_grid.cpp motion/crossing_route.cpp motion/swept_check.cpp
    PUBLIC_DEPS ctamp::robot PRIVATE_DEPS $<BUILD_INTERFACE:ctamp_ompl>)
  target_link_libraries(ctamp_ctamp INTERFACE ctamp::motion)
endif()

if(NOT CTAMP_SYMBOLIC_ONLY)
  ctamp_add_module(tamp SOURCES tamp/solver.cpp tamp/engine.cpp tamp/task_call.cpp tamp/goal.cpp tamp/plan_goal.cpp tamp/skills/drive.cpp tamp/skills/routes.cpp tamp/skills/fetch.cpp tamp/skills/carry.cpp tamp/skills/builtin.cpp tamp/skill_context.cpp tamp/root_search.cpp tamp/traverse.cpp tamp/plan_check.cpp tamp/session.cpp tamp/query.cpp tamp/plan_sweep.cpp
                 tamp/alternatives/relocate.cpp tamp/alternatives/slide.cpp tamp/alternatives/clear_surface.cpp tamp/alternatives/put_down.cpp
                 PUBLIC_DEPS ctamp::motion ctamp::io ctamp::task)
  ctamp_add_module(execution SOURCES execution/conditional.cpp execution/simulated_world.cpp execution/executor.cpp
    PUBLIC_DEPS ctamp::tamp)
  target_link_libraries(ctamp_ctamp INTERFACE ctamp::tamp ctamp::execution)

  # The plan viewer (plan.html); three.js is read from disk when a page is written.
  find_package(nlohmann_json REQUIRED)
  include(${CMAKE_CURRENT_SOURCE_DIR}/viewer/web.cmake)
  ctamp_viewer_web(${CMAKE_CURRENT_BINARY_DIR}/viewer_web.cpp)
  ctamp_add_module(viewer SOURCES viewer/plan_html.cpp viewer/page_parts.cpp viewer/plan_frames.cpp viewer/execution_html.cpp viewer/plan_svg.cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_web.cpp
    PUBLIC_DEPS ctamp::execution PRIVATE_DEPS $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
  target_include_directories(ctamp_viewer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/viewer)
  # The page's parts are longer than the 4095 characters ISO C++ promises for a literal.
  set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/viewer_web.cpp PROPERTIES COMPILE_OPTIONS -Wno-overlength-strings)
  target_link_libraries(ctamp_ctamp INTERFACE ctamp::viewer)
endif()
