romrl_add_example(walk SOURCES walk.cpp LIBS romrl::sim)
