find_package(Catch2 2 REQUIRED)

# Catch2's main is compiled once and shared by every test executable.
add_library(romrl_catch_main OBJECT support/catch_main.cpp)
target_link_libraries(romrl_catch_main PUBLIC Catch2::Catch2)

# Counts heap allocations (replaces global operator new and interposes malloc and its
# family) for the "no allocation in hot loops" checks; link it into a test executable that uses support/alloc_counter.hpp.
add_library(romrl_alloc_counter OBJECT support/alloc_counter.cpp)
target_include_directories(romrl_alloc_counter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# One folder per component (tests/<component>/CMakeLists.txt), plus the install test.
romrl_add_subdirectories()
