romrl_add_benchmark(bench_walk SOURCES walk_bench.cpp LIBS romrl::sim)
