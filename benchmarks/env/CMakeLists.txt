romrl_add_benchmark(bench_walk_loop SOURCES walk_loop_bench.cpp LIBS romrl::sim)
