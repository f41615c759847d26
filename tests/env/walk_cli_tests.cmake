# The walk binary's command line: bad input is the library's message and exit status 2,
# before anything is built or simulated. Included from examples/walk/CMakeLists.txt.
if(TARGET walk)
  set(_d ${PROJECT_SOURCE_DIR}/tests/train/data)
  romrl_add_cli_tests(walk walk
      "missing_theta|--theta|${_d}/no_such_file.csv|cannot open"
      "text_theta|--theta|${_d}/theta_text.csv|not a number"
      "short_theta|--theta|${_d}/theta_89.csv|89 numbers"
      "bad_simulator|--simulator|gazebo|simulator"
      "bad_height|--height|2|height"
      "steep|--incline|0.75|incline"
      "tuning_is_walk_lab|--set|wsoft=1|not expected"
      "replay_unwritable|--replay|${CMAKE_CURRENT_BINARY_DIR}/no_such_dir/walk.html|cannot write")
endif()
