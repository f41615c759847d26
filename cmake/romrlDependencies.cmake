# Dependencies of the romrl targets; shared by the build and the installed package
# config so both resolve them the same way.
include(CMakeFindDependencyMacro)
if(NOT COMMAND romrl_find_dependency)
  macro(romrl_find_dependency)
    if(CMAKE_FIND_PACKAGE_NAME STREQUAL "romrl")
      find_dependency(${ARGV})
    else()
      find_package(${ARGV} REQUIRED)
    endif()
  endmacro()
endif()
set(THREADS_PREFER_PTHREAD_FLAG ON)
romrl_find_dependency(Threads)
romrl_find_dependency(Eigen3 3.4 NO_MODULE)
# nlopt.hpp (libnlopt-cxx-dev) is a header over the C library, target NLopt::nlopt.
romrl_find_dependency(NLopt CONFIG)
romrl_find_dependency(Simbody CONFIG)
romrl_find_dependency(urdfdom CONFIG)
