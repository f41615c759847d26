# The walk binary's command line: bad input is the library's message and exit status 2,
# before anything is built or simulated. Included from examples/walk/CMakeLists.txt.
if(TARGET walk)
  set(_d ${PROJECT_SOURCE_DIR}/tests/train/data)
  foreach(case IN ITEMS
      "missing_theta|--theta|${_d}/no_such_file.csv|cannot open"
      "text_theta|--theta|${_d}/theta_text.csv|not a number"
      "short_theta|--theta|${_d}/theta_89.csv|89 numbers"
      "bad_simulator|--simulator|mujoco|simulator"
      "bad_height|--height|2|height"
      "steep|--incline|0.75|incline"
      "replay_unwritable|--replay|${CMAKE_CURRENT_BINARY_DIR}/no_such_dir/walk.html|cannot write")
    string(REPLACE "|" ";" _c "${case}")
    list(GET _c 0 _name)
    list(GET _c -1 _want)
    list(SUBLIST _c 1 2 _args)
    string(REPLACE ";" "|" _args "${_args}")
    add_test(NAME walk_cli_${_name}
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:walk> "-DARGS=${_args}" -DEXPECT_RC=2 "-DEXPECT_OUT=${_want}"
                     -P ${PROJECT_SOURCE_DIR}/tests/train/expect_exit.cmake)
    set_tests_properties(walk_cli_${_name} PROPERTIES TIMEOUT 120 LABELS walk)
  endforeach()
endif()
