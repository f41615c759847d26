romrl_add_example(evaluate SOURCES evaluate.cpp LIBS romrl::sim)
if(ROMRL_BUILD_TESTS)
  include(${PROJECT_SOURCE_DIR}/tests/eval/cli_tests.cmake)
endif()
