romrl_add_test(test_core SOURCES core_test.cpp LIBS romrl_alloc_counter LABELS core)
