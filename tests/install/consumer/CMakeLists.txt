cmake_minimum_required(VERSION 3.25)
project(romrl_consumer LANGUAGES CXX)
find_package(romrl 0.4 CONFIG REQUIRED)
add_executable(romrl_consumer main.cpp)
target_link_libraries(romrl_consumer PRIVATE romrl::romrl)
# The Simbody part, which reads the package's data (the URDF).
add_executable(romrl_sim_consumer sim_main.cpp)
target_link_libraries(romrl_sim_consumer PRIVATE romrl::sim)
