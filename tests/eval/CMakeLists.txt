romrl_add_test(test_eval SOURCES eval_test.cpp LIBS romrl::sim LABELS eval TIMEOUT 300)
