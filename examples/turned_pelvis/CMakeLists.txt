romrl_add_example(turned_pelvis SOURCES turned_pelvis.cpp LIBS romrl::sim)
