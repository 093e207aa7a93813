# graspsim::avatar: skeleton, synergies, controller, skinned mesh (see README.md). Depends on
# GLM (its boundary), Eigen and tinygltf (the hand mesh); it knows nothing of sim, contact or
# haptics, and reads no file.
add_library(graspsim_avatar STATIC
  hand_types.cpp
  bone_lengths.cpp
  skeleton.cpp
  synergies.cpp
  hand_model.cpp
  range_qp.cpp
  controller.cpp
  wrist_turn.cpp
  evaluation.cpp
  tracked_posture.cpp
  gltf_skin.cpp
  hand_mesh_fit.cpp
  hand_mesh.cpp
  hand_collision.cpp
  soft_hand.cpp
  synergy_reaction.cpp
  wrist_yield.cpp
  glove_posture.cpp)
add_library(graspsim::avatar ALIAS graspsim_avatar)
graspsim_module(graspsim_avatar avatar)
find_package(TinyGLTF CONFIG REQUIRED)
target_link_libraries(graspsim_avatar PUBLIC glm::glm Eigen3::Eigen PRIVATE TinyGLTF::TinyGLTF)
