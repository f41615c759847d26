find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(walk_lab SOURCES walk_lab.cpp LIBS romrl::sim CLI11::CLI11)
target_include_directories(walk_lab PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # common/walk_run.hpp
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/env/walk_lab_cli_tests.cmake)
endif()
if(TARGET romrl_mujoco)
  target_link_libraries(walk_lab PRIVATE romrl::mujoco)  # --simulator mujoco, --mujoco KEY=VALUE
endif()
