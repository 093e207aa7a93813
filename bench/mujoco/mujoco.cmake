# Finds Debian's MuJoCo (libmujoco-dev) for the optional comparison: sets GRASPSIM_MUJOCO_FOUND
# and the imported target graspsim_mujoco. Its own CMake config is not used: Debian's 2.2.2 one
# names /usr/include/libqhull_r/, which only libqhull-dev installs, and MuJoCo's headers need none
# of it. -DGRASPSIM_MUJOCO=OFF does not look for it (the build without it, as on a machine that
# lacks it).
option(GRASPSIM_MUJOCO "Build the MuJoCo comparison when libmujoco-dev is found" ON)
if(GRASPSIM_MUJOCO AND NOT TARGET graspsim_mujoco)
  find_path(GRASPSIM_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(GRASPSIM_MUJOCO_LIBRARY mujoco)
  if(GRASPSIM_MUJOCO_INCLUDE_DIR AND GRASPSIM_MUJOCO_LIBRARY)
    add_library(graspsim_mujoco UNKNOWN IMPORTED)
    set_target_properties(graspsim_mujoco PROPERTIES IMPORTED_LOCATION ${GRASPSIM_MUJOCO_LIBRARY}
      INTERFACE_INCLUDE_DIRECTORIES ${GRASPSIM_MUJOCO_INCLUDE_DIR})
  endif()
endif()
if(TARGET graspsim_mujoco)
  set(GRASPSIM_MUJOCO_FOUND ON)
else()
  set(GRASPSIM_MUJOCO_FOUND OFF)
endif()
