find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
romrl_add_example(train SOURCES train.cpp LIBS romrl::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
# With MPI, `mpirun -np R build/bin/train …` spreads the rollouts over R ranks; a plain
# run never initializes MPI.
if(TARGET romrl_mpi)
  target_link_libraries(train PRIVATE romrl::mpi)
  target_compile_definitions(train PRIVATE ROMRL_WITH_MPI)
endif()
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/train/cli_tests.cmake)
endif()
