# A user's project that brings a skill of its own, built against an installed ctamp:
#   cmake -S examples/custom_skill -B build/custom_skill -DCMAKE_PREFIX_PATH=<prefix>
#   cmake --build build/custom_skill && build/custom_skill/custom_skill examples/custom_skill/wipe.yaml
cmake_minimum_required(VERSION 3.16)
project(ctamp_custom_skill LANGUAGES CXX)
find_package(ctamp 0.1 REQUIRED)
add_executable(custom_skill custom_skill.cpp)
target_compile_features(custom_skill PRIVATE cxx_std_17)
target_link_libraries(custom_skill PRIVATE ctamp::ctamp)
enable_testing()
add_test(NAME custom_skill_wipes COMMAND custom_skill ${CMAKE_CURRENT_SOURCE_DIR}/wipe.yaml)
set_tests_properties(custom_skill_wipes PROPERTIES PASS_REGULAR_EXPRESSION "goal met: 1 fact")
