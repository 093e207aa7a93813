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
