# graspsim::scene_hand: the whole hand as an object in the world (README.md): each segment's
# collision shape, a capsule from avatar/ or a hull through sim/ where a capsule fits badly.
add_library(graspsim_scene_hand STATIC hand_shapes.cpp segment_friction.cpp whole_hand.cpp)
add_library(graspsim::scene_hand ALIAS graspsim_scene_hand)
target_include_directories(graspsim_scene_hand PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_scene_hand PUBLIC graspsim::avatar graspsim::sim glm::glm Eigen3::Eigen)
