# Helpers for the project's own tests, examples and benchmarks.

# romrl_add_test(<name> SOURCES <files...> [LIBS <targets...>] [LABELS <labels...>] [TIMEOUT <s>])
# One Catch2 executable per component, registered with ctest as one test each.
function(romrl_add_test name)
  cmake_parse_arguments(A "" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE romrl_catch_main romrl::romrl romrl_warnings ${A_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  _romrl_link_instances(${name} "${A_LIBS}")
  add_test(NAME ${name} COMMAND ${name})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  set_tests_properties(${name} PROPERTIES TIMEOUT ${A_TIMEOUT} LABELS "${A_LABELS}")
endfunction()

# romrl_add_example(<name> SOURCES <files...> [LIBS <targets...>])
function(romrl_add_example name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE romrl::romrl romrl_warnings ${A_LIBS})
  _romrl_link_instances(${name} "${A_LIBS}")
  # Every example lands in <build>/bin, where the README and .ci/main look for it.
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
endfunction()

# romrl_add_benchmark(<name> SOURCES <files...> [LIBS <targets...>])
# Built, never run by the tests; run with --benchmark_format=json.
function(romrl_add_benchmark name)
  cmake_parse_arguments(A "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_link_libraries(${name} PRIVATE romrl::romrl romrl_warnings benchmark::benchmark ${A_LIBS})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/benchmarks ${PROJECT_SOURCE_DIR}/tests)
  _romrl_link_instances(${name} "${A_LIBS}")
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endfunction()

# romrl_add_cli_tests(<target> <label> "<name>|<arg>|...|<regex>" ...)
# One ctest per case, <target>_cli_<name>: runs the example with the args and expects exit
# status 2 and output matching the regex (tests/support/expect_exit.cmake): bad input is
# one clear message, before anything is built or simulated.
function(romrl_add_cli_tests target label)
  foreach(case IN LISTS ARGN)
    string(REPLACE "|" ";" _c "${case}")
    list(GET _c 0 _name)
    list(GET _c -1 _want)
    list(LENGTH _c _n)
    math(EXPR _nargs "${_n} - 2")
    list(SUBLIST _c 1 ${_nargs} _args)
    string(REPLACE ";" "|" _args "${_args}")
    add_test(NAME ${target}_cli_${_name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${target}> "-DARGS=${_args}" -DEXPECT_RC=2
                     "-DEXPECT_OUT=${_want}" -P ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.cmake)
    set_tests_properties(${target}_cli_${_name} PROPERTIES TIMEOUT 120 LABELS ${label})
  endforeach()
endfunction()

# The project's own Simbody programs use the compiled instances (ROMRL_EXPLICIT_INSTANTIATION).
function(_romrl_link_instances name libs)
  if(TARGET romrl_instances AND "romrl::sim" IN_LIST libs)
    target_link_libraries(${name} PRIVATE romrl_instances)
  endif()
endfunction()

# Adds every immediate subfolder that has a CMakeLists.txt, in sorted order, so a new
# component folder joins the build without editing a shared list.
function(romrl_add_subdirectories)
  file(GLOB _dirs LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
  list(SORT _dirs)
  foreach(dir IN LISTS _dirs)
    if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${dir}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
      add_subdirectory(${dir})
    endif()
  endforeach()
endfunction()
