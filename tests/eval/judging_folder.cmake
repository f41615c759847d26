# evaluate into a folder that holds cells judged with other tolerances is refused (exit 2,
# naming the flags), and the same command again resumes (every cell already there).
# cmake -DEXE=<evaluate> -DTHETA=<θ file> -DOUT=<dir> -P judging_folder.cmake
include(${CMAKE_CURRENT_LIST_DIR}/../support/expect_exit.cmake)
file(REMOVE_RECURSE "${OUT}")
set(_args --theta ${THETA} --out ${OUT} --plane stride-turning --stride-values 0.1 --turning-values 0
          --duration 3 --settle 0.5 --workers 1)
romrl_expect_exit(${EXE} 0 "1 cells run" ${_args})
romrl_expect_exit(${EXE} 2 "other tolerances.*--stride-tol" ${_args} --stride-tol 0.1)
romrl_expect_exit(${EXE} 0 "0 cells run, 1 already in" ${_args})
