# Training tasks, curriculum (Algorithm 2), the trainer over a task type of its own and the learning-curve figure. No Simbody; < 5 s.
romrl_add_test(test_curriculum
  SOURCES curriculum_test.cpp learning_curve_test.cpp trainer_task_test.cpp train_setup_test.cpp fitness_test.cpp
  LABELS learn
  TIMEOUT 60)
romrl_asan_subset(TESTS test_curriculum)
