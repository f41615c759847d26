# Fuzz targets of the file readers (README.md in this folder).
#
# Always built: fuzz_replay_<target>, the target's LLVMFuzzerTestOneInput with a plain
# main() (replay_main.cpp) that feeds it every file of corpus/<target>/, run as the ctest
# test fuzz_replay_<target> (label fuzz). No fuzzing engine, any compiler: the committed
# corpus, regression inputs of every bug found included, is checked by every build.
#
# With -DROMRL_BUILD_FUZZERS=ON and clang: fuzz_<target>, the libFuzzer binaries
# (-fsanitize=fuzzer,address,undefined), and the target `fuzzers` that builds them all.
# Both are header-only (no romrl_instances, no shared precompiled header), so every line of
# romrl they reach is instrumented, and the replays build fast under the sanitizers.
if(ROMRL_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ROMRL_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_custom_target(fuzzers)
endif()

# romrl_add_fuzz_target(<name> [LIBS <targets...>]): fuzz_<name>.cpp → fuzz_replay_<name>
# (+ its test) and, with ROMRL_BUILD_FUZZERS, fuzz_<name>.
function(romrl_add_fuzz_target name)
  cmake_parse_arguments(A "" "" "LIBS" ${ARGN})
  set(_src ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_${name}.cpp)
  add_executable(fuzz_replay_${name} ${_src} replay_main.cpp)
  target_link_libraries(fuzz_replay_${name} PRIVATE romrl::romrl romrl_warnings ${A_LIBS})
  target_include_directories(fuzz_replay_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # Header-only like the fuzzers: without romrl_instances a sanitizer build (CI's asan subset)
  # compiles only what the reader uses, not the five instance translation units.
  add_test(NAME fuzz_replay_${name} COMMAND fuzz_replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz_replay_${name} PROPERTIES TIMEOUT 120 LABELS fuzz)
  if(ROMRL_BUILD_FUZZERS)
    add_executable(fuzz_${name} ${_src})
    set(_san -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    target_compile_options(fuzz_${name} PRIVATE ${_san} -g -O1 -fno-omit-frame-pointer)
    target_link_options(fuzz_${name} PRIVATE ${_san})
    target_link_libraries(fuzz_${name} PRIVATE romrl::romrl romrl_warnings ${A_LIBS})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    add_dependencies(fuzzers fuzz_${name})
  endif()
endfunction()

romrl_add_fuzz_target(theta_csv)
romrl_add_fuzz_target(cells_csv LIBS romrl::sim)
romrl_add_fuzz_target(cmaes_checkpoint)
romrl_add_fuzz_target(trainer_checkpoint)
romrl_add_fuzz_target(urdf LIBS romrl::sim)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
romrl_add_fuzz_target(train_config LIBS nlohmann_json::nlohmann_json)

# Writes the seed inputs of the checkpoint targets (real files of a short run); not built
# by default: cmake --build <dir> --target fuzz_make_seeds, then run it with the corpus root.
add_executable(fuzz_make_seeds EXCLUDE_FROM_ALL make_seeds.cpp)
target_link_libraries(fuzz_make_seeds PRIVATE romrl::romrl romrl_warnings)
target_include_directories(fuzz_make_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Every reader's corpus under the sanitizers too (the asan preset's quick subset).
romrl_asan_subset(TESTS fuzz_replay_theta_csv fuzz_replay_cells_csv fuzz_replay_cmaes_checkpoint
                        fuzz_replay_trainer_checkpoint fuzz_replay_urdf fuzz_replay_train_config)
