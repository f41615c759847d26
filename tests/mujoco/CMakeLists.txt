# MujocoSimulator (romrl::mujoco), when MuJoCo is found: the generated model against
# CassieModel, the state map, standing, and a short walk beside the project's simulator.
if(NOT TARGET romrl_mujoco)
  message(STATUS "romrl: MuJoCo not found, test_mujoco and install_consumer_mujoco are not built")
  return()
endif()
romrl_add_test(test_mujoco SOURCES mujoco_test.cpp LIBS romrl::sim romrl::mujoco romrl_alloc_counter LABELS mujoco sim TIMEOUT 300)

# The closed loop (controller, planner, walking loop) on MuJoCo beside the project's: its
# own executable, the heavy translation unit.
romrl_add_test(test_mujoco_walk SOURCES mujoco_walk_test.cpp LIBS romrl::sim romrl::mujoco LABELS mujoco walk TIMEOUT 600)

# The installed package's mujoco component: find_package(romrl COMPONENTS mujoco) and
# romrl::mujoco in an outside project, built against the moved install tree.
add_test(NAME install_consumer_mujoco
  COMMAND ${CMAKE_COMMAND}
    -DROMRL_BINARY_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -P ${PROJECT_SOURCE_DIR}/tests/install/run_install_test.cmake)
set_tests_properties(install_consumer_mujoco PROPERTIES TIMEOUT 600 LABELS "install;mujoco")
