romrl_add_benchmark(bench_sim SOURCES sim_bench.cpp LIBS romrl::sim)
