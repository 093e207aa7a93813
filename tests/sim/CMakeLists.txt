# sim tests: every acceptance item of the simulator against a closed-form answer.
graspsim_add_test(NAME sim_tests LABEL sim
  SOURCES
    build_errors_test.cpp
    collision_test.cpp
    compound_test.cpp
    determinism_test.cpp
    free_body_test.cpp
    query_test.cpp
    kinematic_test.cpp
    friction_isotropy_test.cpp
    friction_test.cpp
    mass_properties_test.cpp
    manifold_reduction_test.cpp
    material_test.cpp
    narrowphase_test.cpp
    resting_test.cpp
    stack_test.cpp
    step_report_test.cpp
  LIBS graspsim::sim)
