find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(selection_signal SOURCES selection_signal.cpp LIBS romrl::romrl CLI11::CLI11)
target_include_directories(selection_signal PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # common/cli.hpp
