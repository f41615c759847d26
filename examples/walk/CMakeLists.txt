find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(walk SOURCES walk.cpp LIBS romrl::sim CLI11::CLI11)
target_include_directories(walk PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/env/walk_cli_tests.cmake)
endif()
if(TARGET romrl_mujoco)
  target_link_libraries(walk PRIVATE romrl::mujoco)  # --simulator mujoco
endif()
