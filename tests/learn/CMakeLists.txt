# Training tasks, curriculum (Algorithm 2), the trainer over a task type of its own, the
# fitness and its selection signal, the run's settings and the learning-curve figure. No
# Simbody; < 5 s.
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
romrl_add_test(test_curriculum
  SOURCES curriculum_test.cpp learning_curve_test.cpp trainer_task_test.cpp train_setup_test.cpp fitness_test.cpp
          region_guard_test.cpp
  LIBS nlohmann_json::nlohmann_json
  LABELS learn
  TIMEOUT 60)
# The committed runs' config.json files are read as they are (train_setup_test.cpp).
target_compile_definitions(test_curriculum PRIVATE ROMRL_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
romrl_asan_subset(TESTS test_curriculum)
