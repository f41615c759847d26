# Installs romrl into a temporary prefix, then configures, builds and runs a small
# consumer project against it with find_package(romrl CONFIG REQUIRED).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DROMRL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)
