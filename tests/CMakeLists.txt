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

# One folder per component (tests/<component>/CMakeLists.txt), plus the install test.
romrl_add_subdirectories()
