find_package(CLI11 CONFIG REQUIRED)
romrl_add_example(replay SOURCES replay.cpp LIBS romrl::sim CLI11::CLI11)
