romrl_add_benchmark(bench_control_qp SOURCES qp_bench.cpp)
# The same with the host's vector units (AVX2/FMA where present): the QP's time is mostly
# small dense products, which Eigen vectorizes twice as wide there.
romrl_add_benchmark(bench_control_qp_native SOURCES qp_bench.cpp)
target_compile_options(bench_control_qp_native PRIVATE -march=native -Wno-maybe-uninitialized)  # GCC 12 false positive in its AVX-512 intrinsics
