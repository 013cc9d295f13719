# ctamp_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Defines library ctamp_<NAME> with alias ctamp::<NAME>, exported as ctamp::<NAME>.
set(CTAMP_MODULES "" CACHE INTERNAL "")
function(ctamp_add_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(ctamp_${name} ${M_SOURCES})
  add_library(ctamp::${name} ALIAS ctamp_${name})
  set_target_properties(ctamp_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ctamp_${name}
                        VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
  target_include_directories(ctamp_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(ctamp_${name} PUBLIC cxx_std_17)
  target_link_libraries(ctamp_${name} PUBLIC ${M_PUBLIC_DEPS}
                        PRIVATE ${M_PRIVATE_DEPS} $<BUILD_INTERFACE:ctamp_build_flags>)
  set(CTAMP_MODULES ${CTAMP_MODULES} ctamp_${name} CACHE INTERNAL "")
endfunction()
