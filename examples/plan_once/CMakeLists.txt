find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(plan_once SOURCES plan_once.cpp LIBS CLI11::CLI11)
target_include_directories(plan_once PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)  # common/cli.hpp
