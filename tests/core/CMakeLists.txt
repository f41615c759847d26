romrl_add_test(test_core SOURCES core_test.cpp LIBS romrl_alloc_counter LABELS core)
romrl_add_test(test_core_rng_threads SOURCES rng_test.cpp worker_pool_test.cpp LIBS romrl_alloc_counter LABELS core)
romrl_asan_subset(TESTS test_core test_core_rng_threads)
