# The train binary's command line: bad input is one clear message and exit status 2,
# before anything is built or simulated.
# Included from examples/train/CMakeLists.txt (the target must exist first).
set(_here ${PROJECT_SOURCE_DIR}/tests/train)
if(TARGET train)
  set(_d ${_here}/data)
  romrl_add_cli_tests(train train
      "text_theta|--theta0|${_d}/theta_text.csv|not a number"
      "short_theta|--theta0|${_d}/theta_89.csv|89"
      "missing_theta|--theta0|${_d}/no_such_file.csv|cannot open"
      "bad_generations|--generations|many|generations"
      "bad_rom|--rom|rbf|rom"
      "resume_nothing|--resume|${CMAKE_CURRENT_BINARY_DIR}/no_such_run|config.json"
      "check_without_resume|--check|--out|${CMAKE_CURRENT_BINARY_DIR}/no_such_run|needs --resume")

  # The committed runs (data/training/*/) stay resumable by every later build.
  add_test(NAME train_committed_runs_resume
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:train> -DROOT=${PROJECT_SOURCE_DIR}/data/training
                   -P ${_here}/check_committed_runs.cmake)
  set_tests_properties(train_committed_runs_resume PROPERTIES TIMEOUT 600 LABELS train)

  # A generation's best θ as an HTML replay (one real 1 s episode).
  add_test(NAME train_cli_replay_generation
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:train> -DOUT=${CMAKE_CURRENT_BINARY_DIR}
                   -DTHETA=${PROJECT_SOURCE_DIR}/data/theta/theta0_lip_monomial2.csv -P ${_here}/replay_generation.cmake)
  set_tests_properties(train_cli_replay_generation PROPERTIES TIMEOUT 300 LABELS train)

  # 2 MPI ranks × 1 thread give the same run as 1 process × 2 threads (real rollouts,
  # 2 generations of 6 candidates, 1 s episodes).
  if(TARGET romrl_mpi AND MPIEXEC_EXECUTABLE)
    set(_train_args "--generations|2|--population|6|--episode-steps|10|--warmup|0.5|--seed|3|--quiet|--no-compare")
    add_test(NAME train_mpi_matches_threads
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:train> "-DARGS=${_train_args}"
                     "-DLAUNCHER=${MPIEXEC_EXECUTABLE}|${MPIEXEC_NUMPROC_FLAG}|2|--oversubscribe|--bind-to|none"
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/mpi_runs -P ${_here}/compare_runs.cmake)
    # Under the sanitizers (ASAN_OPTIONS is theirs) the leak check is off for this program:
    # OpenMPI unloads its plugins before the check, so the allocations it keeps until exit
    # cannot be told from a leak (test_mpi_evaluator keeps them mapped and checks leaks).
    # Address and undefined-behaviour errors still fail it.
    set_tests_properties(train_mpi_matches_threads PROPERTIES TIMEOUT 600 LABELS "train;mpi"
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
      ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::detect_leaks=0")
  endif()
endif()
