romrl_add_example(stand SOURCES stand.cpp LIBS romrl::sim)
