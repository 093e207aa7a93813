# avatar tests (label avatar): skeleton, synergies, controller, and the hand command line.
graspsim_add_test(NAME avatar_tests LABEL avatar
  SOURCES test_skeleton.cpp test_synergies.cpp test_controller.cpp
  LIBS graspsim::avatar)
