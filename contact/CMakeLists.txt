# graspsim::contact (see docs/architecture.md): haptic contact on Embree.
find_package(embree 3 REQUIRED)

add_library(graspsim_contact STATIC
  mesh.cpp
  triangle_queries.cpp
  round_surface.cpp
  proximity_model.cpp
  proximity_cache.cpp
  proximity_scene.cpp
  proximity_queries.cpp
  proximity_point_queries.cpp
  surface_bvh.cpp
  material.cpp
  friction_cone.cpp
  soft_finger.cpp
  cone_projection.cpp
  contact_model.cpp
  contact_state.cpp
  contact_state_bytes.cpp
  explain_bad_input.cpp
  proxy_move.cpp
  contact_update.cpp
  coupling_solve.cpp
  primitive_meshes.cpp
  sim_bridge.cpp
)
add_library(graspsim::contact ALIAS graspsim_contact)
graspsim_module(graspsim_contact contact)
target_link_libraries(graspsim_contact PUBLIC glm::glm graspsim::sim PRIVATE embree)

# The grasp quality's 6-D hull (CGAL, Eigen for Epick_d) in its own library, like sim's 3-D hull:
# CGAL compiles slowly and its flags stay out of the tick's code. Never called in the tick.
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_library(graspsim_grasp_quality STATIC grasp_quality.cpp grasp_hull.cpp)
add_library(graspsim::grasp_quality ALIAS graspsim_grasp_quality)
graspsim_module(graspsim_grasp_quality grasp_quality)
target_link_libraries(graspsim_grasp_quality PUBLIC glm::glm PRIVATE CGAL::CGAL Eigen3::Eigen)
