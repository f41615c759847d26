romrl_add_test(test_train SOURCES train_test.cpp LIBS romrl::sim LABELS train TIMEOUT 900)
# The train binary's tests (command line, MPI against threads) are in cli_tests.cmake,
# included by examples/train once the binary's target exists.
