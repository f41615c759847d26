romrl_add_test(test_walk SOURCES walk_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS walk TIMEOUT 600)
romrl_add_test(test_two_simulators SOURCES two_simulators_test.cpp LIBS romrl::sim LABELS walk sim TIMEOUT 600)
