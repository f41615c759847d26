romrl_add_test(test_planner SOURCES nlp_test.cpp condensed_test.cpp planner_test.cpp LIBS romrl_alloc_counter LABELS planner TIMEOUT 120)
