romrl_add_example(evaluate SOURCES evaluate.cpp LIBS romrl::sim)
