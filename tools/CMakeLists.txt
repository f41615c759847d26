# Developer tools, one folder each: tools/<name>/CMakeLists.txt. Built with the examples
# (into <build>/bin), never installed.
romrl_add_subdirectories()
