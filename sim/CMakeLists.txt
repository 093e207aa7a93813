# graspsim::sim (see docs/architecture.md for what it owns and may link).
find_package(CGAL REQUIRED)

# CGAL's hull in its own library: it compiles slowly and its flags (-frounding-math) stay out
# of the step's code.
add_library(graspsim_sim_hull STATIC convex_hull_cgal.cpp)
graspsim_module(graspsim_sim_hull sim_hull)
target_link_libraries(graspsim_sim_hull PUBLIC glm::glm PRIVATE CGAL::CGAL)

add_library(graspsim_sim STATIC
  broadphase.cpp
  check_state.cpp
  collide.cpp
  collide_polytope.cpp
  collide_primitives.cpp
  compound_mass.cpp
  contacts.cpp
  integrate.cpp
  kinematic.cpp
  mass_properties.cpp
  mobility.cpp
  model.cpp
  shape_mesh.cpp
  solver.cpp
  solver_iterate.cpp
  query.cpp
  state.cpp
  step.cpp
  step_report.cpp)
add_library(graspsim::sim ALIAS graspsim_sim)
graspsim_module(graspsim_sim sim)
target_link_libraries(graspsim_sim PUBLIC glm::glm PRIVATE graspsim_sim_hull)
