romrl_add_test(test_robot SOURCES robot_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS robot TIMEOUT 300)
