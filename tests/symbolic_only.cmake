# Configures ctamp with the geometric dependencies made unfindable and builds
# the pddl and task libraries: proves they link nothing of OMPL, FCL, urdfdom, assimp.
file(REMOVE_RECURSE ${BIN})
execute_process(COMMAND ${CMAKE_COMMAND} -S ${SRC} -B ${BIN} -G ${GEN} -DCMAKE_BUILD_TYPE=Release
                        -DCTAMP_SYMBOLIC_ONLY=ON -DCTAMP_BUILD_TESTS=OFF -DCTAMP_BUILD_BENCH=OFF
                        -DCMAKE_DISABLE_FIND_PACKAGE_ompl=ON -DCMAKE_DISABLE_FIND_PACKAGE_fcl=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=ON -DCMAKE_DISABLE_FIND_PACKAGE_assimp=ON
                        -DCMAKE_DISABLE_FIND_PACKAGE_ccd=ON
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configure with CTAMP_SYMBOLIC_ONLY failed")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build ${BIN} --target ctamp_pddl ctamp_task RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "building ctamp_pddl and ctamp_task alone failed")
endif()
# The libraries must not depend on any geometric library at link level either.
file(GLOB libs ${BIN}/src/libctamp_pddl* ${BIN}/src/libctamp_task*)
foreach(lib ${libs})
  if(NOT IS_SYMLINK ${lib})
    execute_process(COMMAND ldd ${lib} OUTPUT_VARIABLE deps)
    foreach(bad ompl fcl urdfdom assimp ccd)
      if(deps MATCHES "lib${bad}")
        message(FATAL_ERROR "${lib} links lib${bad}")
      endif()
    endforeach()
  endif()
endforeach()
message(STATUS "pddl and task build alone")
