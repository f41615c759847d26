# Every numeric flag of every program rejects nan, ±inf, -1 (where out of range), 1e308, ""
# and words with exit status 2 and one line naming the flag and its range, before anything
# is built or written: one test per program (cli_flags_<program>, label cli), its table in
# flags.cmake. The programs are defined after tests/ (examples/, tools/), so the tests are
# registered when the top directory is done.
function(_romrl_add_cli_flag_tests)
  foreach(program train evaluate walk walk_lab stand replay turned_pelvis plan_once cmaes_example)
    if(TARGET ${program})
      add_test(NAME cli_flags_${program}
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> -DPROGRAM=${program}
                       -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCRATCH=${PROJECT_BINARY_DIR}/tests/cli/${program}
                       -P ${PROJECT_SOURCE_DIR}/tests/cli/check_flags.cmake)
      set_tests_properties(cli_flags_${program} PROPERTIES TIMEOUT 120 LABELS cli)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _romrl_add_cli_flag_tests)

# A missing or malformed model file: exit 2 and one line naming it, in every program that
# builds the Cassie (cli_model_file_<program>, label cli; check_model_file.cmake).
function(_romrl_add_cli_model_file_tests)
  foreach(program train evaluate walk walk_lab stand replay turned_pelvis)
    if(TARGET ${program})
      add_test(NAME cli_model_file_${program}
               COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:${program}> -DPROGRAM=${program}
                       -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DSCRATCH=${PROJECT_BINARY_DIR}/tests/cli/model_file_${program}
                       -P ${PROJECT_SOURCE_DIR}/tests/cli/check_model_file.cmake)
      set_tests_properties(cli_model_file_${program} PROPERTIES TIMEOUT 180 LABELS cli)
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL _romrl_add_cli_model_file_tests)
