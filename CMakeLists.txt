cmake_minimum_required(VERSION 3.16)
project(ctamp VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Conditional task and motion planning that minimises execution effort")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(CTAMP_TOP_LEVEL ON)
else()
  set(CTAMP_TOP_LEVEL OFF)
endif()

option(CTAMP_BUILD_TESTS "Build the ctest suites" ${CTAMP_TOP_LEVEL})
option(CTAMP_BUILD_BENCH "Build the bench programs" ${CTAMP_TOP_LEVEL})
option(CTAMP_WERROR "Treat warnings as errors" OFF)
option(CTAMP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CTAMP_FUZZ "Build the libFuzzer targets in fuzz/ (clang only; instruments every ctamp library)" OFF)
option(CTAMP_SYMBOLIC_ONLY "Build only the pddl and task modules (no OMPL, FCL, urdfdom, assimp)" OFF)
option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(CTAMP_INSTALL "Generate the install target" ${CTAMP_TOP_LEVEL})
option(CTAMP_PYTHON "Build the Python module (pybind11) when Python and pybind11 are found" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/CtampHelpers.cmake)

# Build-only flags live in an INTERFACE target linked through BUILD_INTERFACE so
# that they never leak into the exported targets.
add_library(ctamp_build_flags INTERFACE)
target_compile_options(ctamp_build_flags INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${CTAMP_WERROR}>:-Werror>)
if(CTAMP_SANITIZE)
  target_compile_options(ctamp_build_flags INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ctamp_build_flags INTERFACE -fsanitize=address,undefined)
endif()
if(CTAMP_FUZZ)
  # libFuzzer needs clang; the libraries get coverage instrumentation
  # (fuzzer-no-link) and the sanitizers, the fuzz targets link -fsanitize=fuzzer.
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ctamp: CTAMP_FUZZ=ON needs clang (libFuzzer), but the C++ compiler is "
                        "${CMAKE_CXX_COMPILER_ID}. Configure a fresh build folder with "
                        "CC=clang CXX=clang++ (or run scripts/fuzz.sh).")
  endif()
  target_compile_options(ctamp_build_flags INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g)
  target_link_options(ctamp_build_flags INTERFACE -fsanitize=address,undefined)
endif()

# Installed tools and libraries find ctamp's own libraries relative to where
# they are, in whatever prefix they are installed to (the build tree keeps
# its own RPATH); the libraries need it too, for their ctamp dependencies.
file(RELATIVE_PATH CTAMP_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
if(NOT CMAKE_INSTALL_RPATH)
  set(CMAKE_INSTALL_RPATH "$ORIGIN;$ORIGIN/${CTAMP_BIN_TO_LIB}")
endif()

set(CTAMP_PDDL_SOURCE_DIR ${PROJECT_SOURCE_DIR}/pddl)
set(CTAMP_INSTALL_PDDL_DIR ${CMAKE_INSTALL_DATADIR}/ctamp/pddl)

add_subdirectory(src)
add_subdirectory(apps)
add_subdirectory(src/python)

if(CTAMP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CTAMP_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CTAMP_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CTAMP_SYMBOLIC_ONLY)
  set(CTAMP_CONFIG_DEPENDENCIES "")
else()
  # Eigen is public (in headers); the others are needed by static builds and
  # are cheap to find.
  set(CTAMP_CONFIG_DEPENDENCIES "find_dependency(Eigen3 3.3 NO_MODULE)
if(NOT @BUILD_SHARED_LIBS@)
  find_dependency(fcl)
  find_dependency(assimp)
  find_dependency(urdfdom)
  find_dependency(yaml-cpp)
endif()")
  string(CONFIGURE "${CTAMP_CONFIG_DEPENDENCIES}" CTAMP_CONFIG_DEPENDENCIES @ONLY)
endif()
if(CTAMP_INSTALL)
  include(cmake/CtampInstall.cmake)
endif()
