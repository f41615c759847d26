romrl_add_test(test_sim SOURCES sim_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS sim TIMEOUT 300)
