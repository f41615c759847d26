find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(cmaes_example SOURCES main.cpp LIBS CLI11::CLI11)
target_include_directories(cmaes_example PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
if(ROMRL_BUILD_TESTS)
  # The main job's default run must succeed (it reaches fTarget = 1e-8 in < 0.1 s).
  add_test(NAME cmaes_example_default COMMAND cmaes_example --every 0)
  set_tests_properties(cmaes_example_default PROPERTIES TIMEOUT 60 LABELS optim)
endif()
