find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(evaluate SOURCES evaluate.cpp LIBS romrl::sim CLI11::CLI11)
target_include_directories(evaluate PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/eval/cli_tests.cmake)
endif()
if(TARGET romrl_mujoco)
  target_link_libraries(evaluate PRIVATE romrl::mujoco)  # --simulator mujoco
endif()
