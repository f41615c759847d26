romrl_add_benchmark(bench_sim SOURCES sim_bench.cpp LIBS romrl::sim)
romrl_add_benchmark(bench_sim_simbody SOURCES simbody_native_bench.cpp LIBS romrl::sim)
