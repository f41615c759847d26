cmake_minimum_required(VERSION 3.25)

# The version lives in one place, the header, so code and package agree.
file(STRINGS "${CMAKE_CURRENT_SOURCE_DIR}/include/romrl/core/version.hpp" _romrl_ver
     REGEX "#define ROMRL_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(_line IN LISTS _romrl_ver)
  string(REGEX MATCH "ROMRL_VERSION_(MAJOR|MINOR|PATCH) ([0-9]+)" _m "${_line}")
  set(_romrl_${CMAKE_MATCH_1} "${CMAKE_MATCH_2}")
endforeach()
# A new version in the header reconfigures the build (the package's version file follows).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/include/romrl/core/version.hpp")

project(romrl
  VERSION ${_romrl_MAJOR}.${_romrl_MINOR}.${_romrl_PATCH}
  DESCRIPTION "Reinforcement learning of reduced-order models for legged robots"
  LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(ROMRL_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(ROMRL_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
option(ROMRL_BUILD_BENCHMARKS "Build the Google Benchmark microbenchmarks" ${PROJECT_IS_TOP_LEVEL})
# The libFuzzer binaries of the file readers (tests/fuzz/README.md; clang only, needs
# ROMRL_BUILD_TESTS). Off: only the replay of their committed corpus is built, as a test.
option(ROMRL_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (CMAKE_CXX_COMPILER=clang++)" OFF)
# Compile the standard configuration once for the project's own Simbody programs (see
# romrl/core/explicit_instantiation.hpp); off = every program header-only, as consumers
# use it by default. Results do not depend on it, only build time.
option(ROMRL_EXPLICIT_INSTANTIATION "Build the project's own programs against romrl_instances" ON)
# Parse the system headers of a Simbody program (the standard library, Eigen, NLopt,
# Simbody) once, into one precompiled header that the project's own Simbody programs
# share (romrlHelpers.cmake). Build time only; never part of the installed package.
option(ROMRL_PRECOMPILED_HEADERS "Share one precompiled header among the project's own Simbody programs" ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(romrlDependencies)   # find_package of Eigen, NLopt, Threads, Simbody, urdfdom

# --- the header-only targets -------------------------------------------------
# romrl::romrl : optimizer, ROM, planner, control (Eigen, NLopt, Threads)
# romrl::sim   : adds the Simbody robot model and simulator (Simbody, urdfdom)
add_library(romrl INTERFACE)
add_library(romrl::romrl ALIAS romrl)
target_compile_features(romrl INTERFACE cxx_std_20)
target_include_directories(romrl INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(romrl INTERFACE Eigen3::Eigen NLopt::nlopt Threads::Threads)
# The Cassie description ships with the headers; code finds it through this define
# (build tree) or relative to the installed package (see romrlConfig.cmake).
# The installed package sets it from its own location (romrlConfig.cmake), so an install
# tree can move.
target_compile_definitions(romrl INTERFACE $<BUILD_INTERFACE:ROMRL_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data">)

add_library(romrl_sim INTERFACE)
add_library(romrl::sim ALIAS romrl_sim)
set_target_properties(romrl_sim PROPERTIES EXPORT_NAME sim)
target_link_libraries(romrl_sim INTERFACE romrl ${Simbody_LIBRARIES} ${urdfdom_LIBRARIES})
target_include_directories(romrl_sim SYSTEM INTERFACE ${urdfdom_INCLUDE_DIRS})

# romrl::mpi   : adds the MPI rollout evaluator (romrl/learn/mpi); optional, built when MPI is found
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  set(ROMRL_HAS_MPI ON)
  add_library(romrl_mpi INTERFACE)
  add_library(romrl::mpi ALIAS romrl_mpi)
  set_target_properties(romrl_mpi PROPERTIES EXPORT_NAME mpi)
  target_link_libraries(romrl_mpi INTERFACE romrl MPI::MPI_CXX)
  target_compile_definitions(romrl_mpi INTERFACE ROMRL_HAVE_MPI)  # learn/evaluator_factory.hpp: MPI ranks
  install(TARGETS romrl_mpi EXPORT romrlTargets)
else()
  set(ROMRL_HAS_MPI OFF)
  message(STATUS "romrl: MPI (C++) not found: romrl::mpi and its tests are not built (Debian: libopenmpi-dev openmpi-bin)")
endif()

# romrl::mujoco: adds MujocoSimulator (romrl/sim/mujoco.hpp), the Cassie in MuJoCo; optional,
# built when MuJoCo is found (cmake/romrlMujoco.cmake). Its users get ROMRL_HAVE_MUJOCO, which
# adds `mujoco` to SimulatorKind's runnable simulators (walk/evaluate --simulator mujoco).
include(romrlMujoco)
if(romrl_mujoco_FOUND)
  set(ROMRL_HAS_MUJOCO ON)
  add_library(romrl_mujoco INTERFACE)
  add_library(romrl::mujoco ALIAS romrl_mujoco)
  set_target_properties(romrl_mujoco PROPERTIES EXPORT_NAME mujoco)
  target_link_libraries(romrl_mujoco INTERFACE romrl_sim mujoco::mujoco)
  target_compile_definitions(romrl_mujoco INTERFACE ROMRL_HAVE_MUJOCO)
  install(TARGETS romrl_mujoco EXPORT romrlTargets)
else()
  set(ROMRL_HAS_MUJOCO OFF)
  message(STATUS "romrl: MuJoCo not found: romrl::mujoco and its tests are not built (Debian: libmujoco-dev)")
endif()

# Warnings apply to what this project builds, never to consumers of the targets.
add_library(romrl_warnings INTERFACE)
target_compile_options(romrl_warnings INTERFACE -Wall -Wextra -Wpedantic)
# The host's vector units for the project's own programs (off: the binaries run on any
# x86-64; the installed headers never carry it). FMA contraction changes rounding, so walks
# differ at round-off from the portable build's. Measured in docs/benchmarks.md.
option(ROMRL_NATIVE_ARCH "Build the project's own programs with -march=native" OFF)
if(ROMRL_NATIVE_ARCH)
  # GCC 12 warns falsely inside its AVX-512 intrinsics on Eigen expressions.
  target_compile_options(romrl_warnings INTERFACE -march=native -Wno-maybe-uninitialized -Wno-array-bounds)
endif()

# --- install and package -----------------------------------------------------
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/data")
  install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/romrl)
endif()
install(TARGETS romrl romrl_sim EXPORT romrlTargets)
set(ROMRL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/romrl)
install(EXPORT romrlTargets NAMESPACE romrl:: DESTINATION ${ROMRL_CMAKE_DIR})
set(ROMRL_INSTALL_DATA_DIR ${CMAKE_INSTALL_DATADIR}/romrl)
configure_package_config_file(cmake/romrlConfig.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/romrlConfig.cmake" INSTALL_DESTINATION ${ROMRL_CMAKE_DIR}
  PATH_VARS ROMRL_INSTALL_DATA_DIR)
# Header-only: any architecture may consume it.
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/romrlConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES "${CMAKE_CURRENT_BINARY_DIR}/romrlConfig.cmake"
              "${CMAKE_CURRENT_BINARY_DIR}/romrlConfigVersion.cmake"
              cmake/romrlDependencies.cmake
              cmake/romrlInstances.cmake
              cmake/romrlMujoco.cmake
        DESTINATION ${ROMRL_CMAKE_DIR})

# --- tests, examples, benchmarks ---------------------------------------------
include(romrlInstances)
if(ROMRL_EXPLICIT_INSTANTIATION AND (ROMRL_BUILD_TESTS OR ROMRL_BUILD_EXAMPLES OR ROMRL_BUILD_BENCHMARKS))
  romrl_add_instances(romrl_instances)
  target_link_libraries(romrl_instances PRIVATE romrl_warnings)
endif()
include(romrlHelpers)
if(ROMRL_PRECOMPILED_HEADERS AND (ROMRL_BUILD_TESTS OR ROMRL_BUILD_EXAMPLES OR ROMRL_BUILD_BENCHMARKS))
  romrl_add_precompiled_headers(romrl_pch)
  if(TARGET romrl_instances)
    target_precompile_headers(romrl_instances REUSE_FROM romrl_pch)
  endif()
endif()
if(ROMRL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ROMRL_BUILD_EXAMPLES)
  add_subdirectory(examples)
  add_subdirectory(tools)  # developer tools; they share examples/common
endif()
if(ROMRL_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
