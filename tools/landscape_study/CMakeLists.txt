find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
romrl_add_example(landscape_study SOURCES landscape_study.cpp LIBS romrl::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(landscape_study PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # common/cli.hpp
