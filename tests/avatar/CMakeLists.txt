# avatar tests (label avatar): skeleton, synergies, controller, and the hand command line.
graspsim_add_test(NAME avatar_tests LABEL avatar
  SOURCES test_skeleton.cpp test_synergies.cpp test_controller.cpp test_range_qp.cpp
    test_hand_mesh.cpp test_hand_mesh_errors.cpp test_hand_collision.cpp test_soft_hand.cpp test_synergy_reaction.cpp test_wrist_yield.cpp
    test_tracked_posture.cpp test_five_targets.cpp test_glove_posture.cpp test_wrist_turn.cpp
    test_kinematics_bits.cpp test_fixed_size_controller.cpp
  LIBS graspsim::avatar graspsim::haptics nlohmann_json::nlohmann_json)

# The command line, run as the built executable.
graspsim_add_test(NAME avatar_cli_tests LABEL avatar
  SOURCES test_cli.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(avatar_cli_tests PRIVATE GRASPSIM_EXE="$<TARGET_FILE:graspsim>")
add_dependencies(avatar_cli_tests graspsim)
