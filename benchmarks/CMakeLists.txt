find_package(benchmark REQUIRED)
# One folder per component: benchmarks/<component>/CMakeLists.txt.
romrl_add_subdirectories()
