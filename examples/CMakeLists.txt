# One folder per example: examples/<name>/CMakeLists.txt.
romrl_add_subdirectories()
