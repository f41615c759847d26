# The parallel rollout evaluators: threads (always) and MPI ranks × threads (when MPI is found).
romrl_add_test(test_rollout_evaluator SOURCES rollout_evaluator_test.cpp LABELS learn_mpi TIMEOUT 120)

if(NOT TARGET romrl_mpi OR NOT MPIEXEC_EXECUTABLE)
  message(STATUS "romrl: MPI not found, test_mpi_evaluator and install_consumer_mpi are not built")
  return()
endif()

# Not Catch2: both ranks run one main, rank 0 checks, rank 1 serves.
add_executable(test_mpi_evaluator mpi_evaluator_test.cpp)
target_link_libraries(test_mpi_evaluator PRIVATE romrl::mpi romrl_warnings)
target_include_directories(test_mpi_evaluator PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# 2 ranks on any machine, however few its cores (OpenMPI refuses more ranks than cores unless told),
# and unbound, so each rank's threads may use every core (OpenMPI binds a rank to one core by default).
set(_romrl_oversubscribe "")
execute_process(COMMAND ${MPIEXEC_EXECUTABLE} --version OUTPUT_VARIABLE _romrl_mpiexec_version ERROR_QUIET)
if(_romrl_mpiexec_version MATCHES "Open MPI|OpenRTE")
  set(_romrl_oversubscribe --oversubscribe --bind-to none)
endif()
add_test(NAME test_mpi_evaluator
  COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${_romrl_oversubscribe} ${MPIEXEC_PREFLAGS}
          $<TARGET_FILE:test_mpi_evaluator> ${MPIEXEC_POSTFLAGS})
# CI runs as root, which OpenMPI refuses unless both variables are set.
set_tests_properties(test_mpi_evaluator PROPERTIES TIMEOUT 60 LABELS "learn_mpi;mpi"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1"
  # Under the sanitizers (the asan preset sets ASAN_OPTIONS; others ignore it): the slow
  # unwinder, because OpenMPI's allocations through libc (vasprintf) lose their callers with
  # frame pointers, and LeakSanitizer's suppressions need the caller's library.
  ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::fast_unwind_on_malloc=0")

# The installed package's mpi component: find_package(romrl COMPONENTS mpi) and romrl::mpi.
add_test(NAME install_consumer_mpi
  COMMAND ${CMAKE_COMMAND}
    -DROMRL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${PROJECT_SOURCE_DIR}/tests/install/run_install_test.cmake)
set_tests_properties(install_consumer_mpi PROPERTIES TIMEOUT 600 LABELS "install;mpi"
  ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
