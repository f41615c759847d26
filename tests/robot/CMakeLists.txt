romrl_add_test(test_robot SOURCES robot_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS robot TIMEOUT 300)
# The debug checks with ROMRL_ASSERT made to throw: header-only (romrl_sim, not romrl::sim,
# so the compiled instances, built without the checks, are not linked in).
romrl_add_test(test_robot_checks SOURCES model_checks_test.cpp LIBS romrl_sim LABELS robot TIMEOUT 120)
