# CMA-ES: parameters, convergence-speed bands against pycma, invariances, determinism,
# bounds, NaN handling, termination, checkpoints, callbacks, restarts. Budget: < 4 min on
# the 2-core CI machine in Release (about 40 s measured, most of it the n = 90 ellipsoid).
romrl_add_test(test_optim
  SOURCES parameters_test.cpp convergence_test.cpp behaviour_test.cpp checkpoint_test.cpp separable_test.cpp
  LIBS romrl_alloc_counter
  LABELS optim
  TIMEOUT 400)
romrl_asan_subset(TESTS test_optim)
