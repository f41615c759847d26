# CMA-ES benchmarks (Google Benchmark; run with --benchmark_format=json).
romrl_add_benchmark(bench_optim_overhead SOURCES overhead.cpp)

# Side by side with pagmo2's cmaes, only where pagmo is installed (libpagmo-dev).
find_package(pagmo CONFIG QUIET)
if(pagmo_FOUND)
  romrl_add_benchmark(bench_optim_vs_pagmo SOURCES vs_pagmo.cpp LIBS Pagmo::pagmo)
else()
  message(STATUS "romrl: pagmo not found, bench_optim_vs_pagmo is not built")
endif()
