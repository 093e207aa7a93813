# haptics tests; the hardware backends' tests are in hw/.
graspsim_add_test(NAME haptics_tests LABEL haptics
  SOURCES
    test_file_io.cpp
    test_gravity.cpp
    test_loop.cpp
    test_numbers.cpp
    test_operator.cpp
    test_registry.cpp
    test_safety.cpp
    test_replay.cpp
    test_session_log.cpp
    test_tracked_hand.cpp
    test_trajectory.cpp
  LIBS graspsim::haptics)

# `graspsim devices`, run as a user runs it.
if(TARGET graspsim)
  graspsim_add_test(NAME haptics_cli_tests LABEL haptics
    SOURCES test_cli.cpp
    LIBS graspsim::haptics graspsim::render nlohmann_json::nlohmann_json)
  target_compile_definitions(haptics_cli_tests PRIVATE GRASPSIM_EXE="$<TARGET_FILE:graspsim>")
  add_dependencies(haptics_cli_tests graspsim)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
