# graspsim::avatar (see ../../shared/DESIGN.md for what it owns and may link).
add_library(graspsim_avatar INTERFACE)
add_library(graspsim::avatar ALIAS graspsim_avatar)
target_include_directories(graspsim_avatar INTERFACE ${GRASPSIM_INCLUDE_ROOT})
