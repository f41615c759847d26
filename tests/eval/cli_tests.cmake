# The evaluate binary's command line: bad input is one clear message and exit status 2,
# before anything is simulated; --replay-cell writes one cell's replay.
# Included from examples/evaluate/CMakeLists.txt (the target must exist first).
if(TARGET evaluate)
  set(_theta ${PROJECT_SOURCE_DIR}/data/theta/theta0_lip_monomial2.csv)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/evaluate_cli)
  romrl_add_cli_tests(evaluate eval
      "missing_theta|--theta|${PROJECT_SOURCE_DIR}/tests/train/data/no_such_file.csv|--out|${_out}|cannot open"
      "short_theta|--theta|${PROJECT_SOURCE_DIR}/tests/train/data/theta_89.csv|--out|${_out}|89"
      "replay_cell_two_numbers|--theta|${_theta}|--out|${_out}|--replay-cell|0.1,0|three numbers"
      "replay_cell_steep|--theta|${_theta}|--out|${_out}|--replay-cell|0.1,0,0.9|incline"
      "replay_without_cell|--theta|${_theta}|--out|${_out}|--replay|x.html|needs --replay-cell")
  # One real cell (2 s) replayed: the verdict printed, the page written.
  add_test(NAME evaluate_cli_replay_cell
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:evaluate>
                   "-DARGS=--theta|${_theta}|--out|${_out}|--duration|2|--settle|1|--replay-cell|0.1,0.45,0|--replay|${_out}/cell.html"
                   -DEXPECT_RC=0 "-DEXPECT_OUT=cell stride \\+0.100 m, turning \\+0.450 rad/s.*replay: .*cell.html \\([0-9]+ frames"
                   -P ${PROJECT_SOURCE_DIR}/tests/support/expect_exit.cmake)
  set_tests_properties(evaluate_cli_replay_cell PROPERTIES TIMEOUT 300 LABELS eval)
endif()
if(TARGET evaluate)
  add_test(NAME evaluate_cli_other_tolerances_refused
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:evaluate> -DTHETA=${PROJECT_SOURCE_DIR}/data/theta/theta0_lip_monomial2.csv
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/evaluate_judging -P ${PROJECT_SOURCE_DIR}/tests/eval/judging_folder.cmake)
  set_tests_properties(evaluate_cli_other_tolerances_refused PROPERTIES TIMEOUT 300 LABELS eval)
endif()
