romrl_add_test(test_rom SOURCES rom_test.cpp embedding_test.cpp custom_approximator_test.cpp LIBS romrl_alloc_counter LABELS rom TIMEOUT 60)
romrl_asan_subset(TESTS test_rom)
