romrl_add_test(test_sim SOURCES sim_test.cpp LIBS romrl::sim romrl_alloc_counter LABELS sim TIMEOUT 300)
romrl_add_test(test_sim_simbody_native SOURCES simbody_native_test.cpp LIBS romrl::sim LABELS sim TIMEOUT 120)
