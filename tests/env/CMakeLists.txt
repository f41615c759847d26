romrl_add_test(test_walk SOURCES walk_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS walk TIMEOUT 600)
