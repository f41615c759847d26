romrl_add_benchmark(bench_train SOURCES train_bench.cpp LIBS romrl::sim)
