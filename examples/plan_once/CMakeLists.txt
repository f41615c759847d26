romrl_add_example(plan_once SOURCES plan_once.cpp)
