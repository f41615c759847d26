romrl_add_example(cmaes_example SOURCES main.cpp)
