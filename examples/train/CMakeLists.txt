find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
romrl_add_example(train SOURCES train.cpp LIBS romrl::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
# With MPI, `mpirun -np R build/bin/train …` spreads the rollouts over R ranks; a plain
# run never initializes MPI.
if(TARGET romrl_mpi)
  target_link_libraries(train PRIVATE romrl::mpi)  # ROMRL_HAVE_MPI
endif()
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/train/cli_tests.cmake)
endif()
# The commit that built train goes into every generation's row (the `commit` column):
# a run resumed across builds says which build ran which generation.
set(_build_id_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_target(train_build_id
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${_build_id_dir}/romrl_build_id.h
          -P ${PROJECT_SOURCE_DIR}/cmake/build_id.cmake
  BYPRODUCTS ${_build_id_dir}/romrl_build_id.h
  COMMENT "" VERBATIM)
add_dependencies(train train_build_id)
target_include_directories(train PRIVATE ${_build_id_dir})
