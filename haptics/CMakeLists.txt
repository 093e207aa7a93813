# graspsim::haptics (see ../../shared/DESIGN.md for what it owns and may link).
add_library(graspsim_haptics INTERFACE)
add_library(graspsim::haptics ALIAS graspsim_haptics)
target_include_directories(graspsim_haptics INTERFACE ${GRASPSIM_INCLUDE_ROOT})
