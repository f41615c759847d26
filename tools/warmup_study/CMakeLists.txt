find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
romrl_add_example(warmup_study SOURCES warmup_study.cpp LIBS romrl::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(warmup_study PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # common/cli.hpp
