find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
romrl_add_example(landscape_study SOURCES landscape_study.cpp LIBS romrl::sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(landscape_study PRIVATE ${PROJECT_SOURCE_DIR}/examples)  # common/cli.hpp
if(ROMRL_BUILD_TESTS)
  # --terms on one direction, one scale (3 θ × 9 tasks, a 6 s episode and a 10 s walk each):
  # the table row of the scale, every share a number (no nan: the LIP and its neighbours walk).
  add_test(NAME landscape_study_terms
           COMMAND landscape_study --terms --directions 1 --scales 4e-2 --workers 1)
  set_tests_properties(landscape_study_terms PROPERTIES LABELS tools TIMEOUT 300
    PASS_REGULAR_EXPRESSION "4e-02 +-?[0-9]+\\.[0-9]+ +-?[0-9]+\\.[0-9]+ +-?[0-9]+\\.[0-9]+ +[0-9]+\\.[0-9]+ ")
endif()
