# haptics tests; the hardware backends' tests are in hw/.
graspsim_add_test(NAME haptics_tests LABEL haptics
  SOURCES
    test_gravity.cpp
    test_loop.cpp
    test_operator.cpp
    test_registry.cpp
    test_safety.cpp
    test_session_log.cpp
    test_trajectory.cpp
  LIBS graspsim::haptics)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
