# Bad input to the programs, checked from outside (label cli). The programs are defined after
# tests/ (examples/, tools/), so the tests are registered when the top directory is done.
#
# cli_flags_<program>: every numeric flag rejects nan, ±inf, -1 (where out of range), 1e308,
# "" and words with exit status 2 and one line naming the flag and its range, before
# anything is built or written (check_flags.cmake; the table in flags.cmake).
# cli_model_file_<program>: a missing or malformed model file gives exit 2 and one line
# naming it, in every program that builds the Cassie (check_model_file.cmake).
function(_romrl_add_cli_checks check timeout)
  foreach(program IN LISTS ARGN)
    if(TARGET ${program})
      add_test(NAME cli_${check}_${program}
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> -DPROGRAM=${program}
                       -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCRATCH=${PROJECT_BINARY_DIR}/tests/cli/${check}_${program}
                       -P ${PROJECT_SOURCE_DIR}/tests/cli/check_${check}.cmake)
      set_tests_properties(cli_${check}_${program} PROPERTIES TIMEOUT ${timeout} LABELS cli)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _romrl_add_cli_checks flags 120
               train evaluate walk walk_lab stand replay turned_pelvis plan_once cmaes_example warmup_study
               selection_signal landscape_study)
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _romrl_add_cli_checks model_file 180
               train evaluate walk walk_lab stand replay turned_pelvis warmup_study landscape_study)
