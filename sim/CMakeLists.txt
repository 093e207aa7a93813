# graspsim::sim (see ../../shared/DESIGN.md for what it owns and may link).
add_library(graspsim_sim INTERFACE)
add_library(graspsim::sim ALIAS graspsim_sim)
target_include_directories(graspsim_sim INTERFACE ${GRASPSIM_INCLUDE_ROOT})
