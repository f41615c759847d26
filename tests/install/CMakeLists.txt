# Installs romrl into a temporary prefix, moves the tree, then configures, builds and runs
# two small consumers against it with find_package(romrl CONFIG REQUIRED): CMA-ES
# (romrl::romrl) and the Cassie model, which reads the package's URDF (romrl::sim).
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DROMRL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DSIM_CONSUMER=ON
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 600 LABELS install)
