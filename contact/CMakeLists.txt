# graspsim::contact (see ../../shared/DESIGN.md for what it owns and may link).
add_library(graspsim_contact INTERFACE)
add_library(graspsim::contact ALIAS graspsim_contact)
target_include_directories(graspsim_contact INTERFACE ${GRASPSIM_INCLUDE_ROOT})
