find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(stand SOURCES stand.cpp LIBS romrl::sim CLI11::CLI11)
target_include_directories(stand PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/sim/stand_cli_tests.cmake)
endif()
