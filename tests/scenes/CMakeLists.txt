# scenes tests, one program per concept of scenes/: the scene file format, the session of the
# combined tick (run and check among it), the benchmark library; render/ and hw/ below.
if(TARGET graspsim)
  graspsim_add_test(NAME scene_format_tests LABEL scenes
    SOURCES format/scene_errors_test.cpp format/loader_test.cpp format/scene_paths_test.cpp format/expect_hash_test.cpp
    LIBS graspsim::scene_format)
  graspsim_add_test(NAME session_tests LABEL scenes
    SOURCES session/session_test.cpp session/realtime_test.cpp session/divergence_test.cpp
      session/limits_test.cpp session/cli_outputs_test.cpp session/check_test.cpp session/contact_columns_test.cpp
      session/simulation_settings_test.cpp session/recording_stream_test.cpp session/tick_times_test.cpp
      session/check_jobs_test.cpp session/check_junit_test.cpp session/check_hash_test.cpp session/whole_hand_session_test.cpp
      session/tracked_hand_test.cpp session/tracked_wrist_test.cpp session/device_wrist_test.cpp session/grasp_columns_test.cpp session/power_grasp_test.cpp
    LIBS graspsim::session)
  # check --junit's report is read back by Python's XML parser, where there is one
  find_package(Python3 COMPONENTS Interpreter)
  target_compile_definitions(session_tests PRIVATE GRASPSIM_PYTHON="$<$<BOOL:${Python3_Interpreter_FOUND}>:${Python3_EXECUTABLE}>")
  graspsim_add_test(NAME scene_hand_tests LABEL scenes
    SOURCES hand/hand_shapes_test.cpp hand/whole_hand_test.cpp hand/segment_friction_test.cpp
    LIBS graspsim::scene_hand graspsim::haptics)
  graspsim_add_test(NAME scene_bench_tests LABEL scenes
    SOURCES bench/bench_test.cpp
    LIBS graspsim::scene_bench)
  foreach(t scene_format_tests session_tests scene_bench_tests)
    target_compile_definitions(${t} PRIVATE GRASPSIM_EXE="$<TARGET_FILE:graspsim>")
    add_dependencies(${t} graspsim)
  endforeach()

  # The scene library: every regression scene's expectations and golden state hash, and the
  # paper's demo (the default); the regression's results also as JUnit XML for a CI system to show.
  add_test(NAME scenes.check.regression COMMAND graspsim check ${PROJECT_SOURCE_DIR}/scenes/regression
    --jobs 0 --junit ${CMAKE_BINARY_DIR}/Testing/regression_junit.xml)
  add_test(NAME scenes.check.paper_demo COMMAND graspsim check
    ${PROJECT_SOURCE_DIR}/scenes/examples/paper_demo_left.json ${PROJECT_SOURCE_DIR}/scenes/examples/paper_demo_right.json)
  set_tests_properties(scenes.check.regression scenes.check.paper_demo PROPERTIES LABELS scenes
    ENVIRONMENT GRASPSIM_DATA_DIR=${GRASPSIM_DATA_DIR})
endif()

# Real time against emulated Falcons (umockdev, in-process URB handlers): runs under
# umockdev-wrapper as the haptics hardware tests do.
find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper)
if(TARGET graspsim_haptics_hw_emulators AND UMOCKDEV_WRAPPER AND UMOCKDEV_FOUND)
  set(CMAKE_CROSSCOMPILING_EMULATOR env UMOCKDEV_WRAPPER=${UMOCKDEV_WRAPPER} /bin/sh
    ${PROJECT_SOURCE_DIR}/tests/haptics/hw/run_under_umockdev.sh)
  graspsim_add_test(NAME scenes_hw_tests LABEL scenes
    SOURCES hw/realtime_falcons_test.cpp hw/glove_wrist_test.cpp ${PROJECT_SOURCE_DIR}/tests/haptics/hw/umockdev_falcon.cpp
    LIBS graspsim::session graspsim::program_registry graspsim_haptics_hw_emulators PkgConfig::UMOCKDEV)
  unset(CMAKE_CROSSCOMPILING_EMULATOR)
endif()

# What a run shows (scenes/render/).
if(TARGET graspsim::render)
  add_subdirectory(render)
endif()

# The MuJoCo comparison of graspsim bench, when Debian's libmujoco-dev is installed.
include(${PROJECT_SOURCE_DIR}/bench/mujoco/mujoco.cmake)
if(GRASPSIM_MUJOCO_FOUND AND TARGET graspsim)
  graspsim_add_test(NAME scene_bench_mujoco_tests LABEL scenes
    SOURCES bench/bench_mujoco_test.cpp ${PROJECT_SOURCE_DIR}/bench/mujoco/pinch_peer.cpp
      ${PROJECT_SOURCE_DIR}/bench/mujoco/pinch_report.cpp
    LIBS graspsim::scene_bench graspsim_mujoco)
endif()

# The hostile glTF corpus (gltf_hostile/, make_hostile_gltf.py writes it): each mesh refused in one
# line, no file opened outside its folder; the second test watches the opens with strace, of the
# meshes and of the bad-scene corpus's scenes (which name files outside their folder).
graspsim_add_test(NAME gltf_tests LABEL scenes SOURCES format/gltf_hostile_test.cpp LIBS graspsim::scene_format)
add_executable(gltf_load_meshes format/gltf_load_meshes.cpp)
target_link_libraries(gltf_load_meshes PRIVATE graspsim::scene_format)
find_program(STRACE strace)
if(STRACE)
  add_test(NAME scenes.gltf_opens_traced COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/gltf_trace_opens.sh
    $<TARGET_FILE:gltf_load_meshes> ${STRACE} ${CMAKE_CURRENT_SOURCE_DIR}/gltf_hostile ${CMAKE_CURRENT_SOURCE_DIR}/bad)
  set_tests_properties(scenes.gltf_opens_traced PROPERTIES LABELS "scenes;fuzz")
endif()
