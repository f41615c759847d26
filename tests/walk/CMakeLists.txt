romrl_add_test(test_osc SOURCES osc_test.cpp trajectories_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS walk TIMEOUT 300)
