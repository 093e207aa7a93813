graspsim_add_test(NAME contact_tests LABEL contact
  SOURCES
    triangle_queries_test.cpp
    proximity_test.cpp
    surface_bvh_test.cpp
    proxy_surface_test.cpp
    friction_cone_test.cpp
    soft_finger_test.cpp
    pop_through_test.cpp
    moving_body_test.cpp
    allocation_test.cpp
    state_copy_test.cpp
    felt_shape_test.cpp
    exact_primitive_test.cpp
    grasp_test.cpp
    torsion_step_test.cpp
    crease_test.cpp
    coupling_test.cpp
  LIBS graspsim::contact)
graspsim_add_test(NAME grasp_quality_tests LABEL contact SOURCES grasp_quality_test.cpp LIBS graspsim::grasp_quality)
