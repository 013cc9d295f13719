# A project that uses an installed ctamp, as a user's would.
cmake_minimum_required(VERSION 3.16)
project(ctamp_consumer LANGUAGES CXX)
find_package(ctamp 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE ctamp::ctamp)
target_compile_definitions(consumer PRIVATE CTAMP_PDDL_DIR="${ctamp_PDDL_DIR}")
enable_testing()
add_test(NAME consumer_runs COMMAND consumer)
