# MuJoCo for the optional component romrl::mujoco; shared by the build and the installed
# package. Sets romrl_mujoco_FOUND and, when found, the imported target mujoco::mujoco.
# Debian 12's libmujoco-dev 2.2.2 names /usr/include/libqhull_r/ in the target's include
# directories, a folder the package does not ship (CMake refuses such a target), and MuJoCo's
# public headers need nothing from qhull: keep only the folders that exist.
set(romrl_mujoco_FOUND FALSE)
if(NOT TARGET mujoco::mujoco)
  find_package(mujoco 2.2 CONFIG QUIET)
endif()
if(TARGET mujoco::mujoco)
  get_target_property(_romrl_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  if(_romrl_mj_inc)
    set(_romrl_mj_keep "")
    foreach(_d IN LISTS _romrl_mj_inc)
      if(EXISTS "${_d}")
        list(APPEND _romrl_mj_keep "${_d}")
      endif()
    endforeach()
    set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_romrl_mj_keep}")
    unset(_romrl_mj_keep)
  endif()
  unset(_romrl_mj_inc)
  set(romrl_mujoco_FOUND TRUE)
endif()
