find_package(Catch2 2 REQUIRED)

# Catch2's main is compiled once and shared by every test executable.
add_library(romrl_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(romrl_catch_main PUBLIC Catch2::Catch2)

# Counts heap allocations (replaces global operator new and interposes malloc and its
# family) for the "no allocation in hot loops" checks; link it into a test executable that uses support/alloc_counter.hpp.
add_library(romrl_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(romrl_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The quick subset that CI also runs under the sanitizers (CMakePresets.json, preset asan;
# docs/contributing.md, Sanitizers): romrl_asan_subset(TESTS <test>... [TARGETS <target>...])
# labels the tests `asan` and makes the target `asan_tests` build the executables they run
# (TARGETS; by default the tests' own names), so
#   cmake --build build-asan --target asan_tests && ctest --test-dir build-asan -L asan
# builds and runs only those. Call it next to the tests' definition (same directory).
add_custom_target(asan_tests)
function(romrl_asan_subset)
  cmake_parse_arguments(A "" "" "TESTS;TARGETS" ${ARGN})
  if(NOT A_TARGETS)
    set(A_TARGETS ${A_TESTS})
  endif()
  set_property(TEST ${A_TESTS} APPEND PROPERTY LABELS asan)
  add_dependencies(asan_tests ${A_TARGETS})
endfunction()

# docs/architecture.md's layering rules over include/ (tools/check_layers.sh), and that the
# check finds a planted break, exiting 1 (tests/support/expect_exit.cmake): a fixture tree
# whose core/ includes env/, one whose sim/ includes control/'s umbrella and core/ romrl.hpp,
# and one that breaks each "never" rule.
find_program(ROMRL_BASH bash)
if(ROMRL_BASH)
  add_test(NAME check_layers COMMAND ${ROMRL_BASH} ${PROJECT_SOURCE_DIR}/tools/check_layers.sh ${PROJECT_SOURCE_DIR})
  function(_romrl_check_layers_finds name fixture pattern)
    add_test(NAME ${name}
             COMMAND ${CMAKE_COMMAND} -DEXE=${ROMRL_BASH}
                     "-DARGS=${PROJECT_SOURCE_DIR}/tools/check_layers.sh|${CMAKE_CURRENT_SOURCE_DIR}/support/${fixture}"
                     -DEXPECT_RC=1 "-DEXPECT_OUT=${pattern}" -P ${CMAKE_CURRENT_SOURCE_DIR}/support/expect_exit.cmake)
    set_tests_properties(${name} PROPERTIES LABELS "layers" TIMEOUT 60)
  endfunction()
  _romrl_check_layers_finds(check_layers_finds_a_break layers_fixture "core/breaks_the_rule.hpp includes romrl/env/")
  _romrl_check_layers_finds(check_layers_finds_an_umbrella layers_umbrella_fixture
    "core/includes_everything.hpp includes romrl.hpp .*sim/breaks_the_rule.hpp includes romrl/control.hpp .the umbrella of control/")
  _romrl_check_layers_finds(check_layers_finds_never_rules layers_never_fixture
    "rom/includes_simbody.hpp includes Simbody's headers.*include/romrl.hpp reaches romrl/rom/reaches_simbody.hpp -> romrl/robot/detail/simbody.hpp.*include/romrl/sim.hpp reaches romrl/sim/simulator_kind.hpp -> romrl/sim/mujoco.hpp.*learn/reaches_sim.hpp reaches romrl/env/walks.hpp -> romrl/sim/simulator.hpp")
  set_tests_properties(check_layers PROPERTIES LABELS "layers" TIMEOUT 60)
  # The explicit-instantiation list: each group declared once and defined once.
  add_test(NAME check_instances COMMAND ${ROMRL_BASH} ${PROJECT_SOURCE_DIR}/tools/check_instances.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(check_instances PROPERTIES LABELS "layers" TIMEOUT 60)
endif()

# No function over 80 lines in include/, examples/ or tools/ (tools/long_functions.py,
# docs/contributing.md), and that the check finds one (a planted 91-line function).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_long_functions COMMAND ${Python3_EXECUTABLE} tools/long_functions.py 80 include examples tools
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  add_test(NAME check_long_functions_finds_one
           COMMAND ${Python3_EXECUTABLE} tools/long_functions.py 80 tests/support/long_function_fixture
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(check_long_functions check_long_functions_finds_one PROPERTIES LABELS "layers" TIMEOUT 60)
  set_tests_properties(check_long_functions_finds_one PROPERTIES
                       PASS_REGULAR_EXPRESSION "91 tests/support/long_function_fixture/too_long.hpp:4 tooLong")
endif()

# One folder per component (tests/<component>/CMakeLists.txt), plus the install test.
romrl_add_subdirectories()
