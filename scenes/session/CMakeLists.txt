# graspsim::session: a scene compiled into the session model, the combined 1 kHz tick and its
# stages, the recording, the devices of a run, run and check, and their output files (README.md).
add_library(graspsim_session STATIC
  recording.cpp
  recording_stream.cpp
  row_file.cpp
  forces_csv.cpp
  session_compile.cpp
  session_budget.cpp
  session_stages.cpp
  session_tick.cpp
  tracked_wrist.cpp
  device_wrist.cpp
  session_bytes.cpp
  kinematic_path.cpp
  json_names.cpp
  devices.cpp
  run.cpp
  check.cpp
  check_penetration.cpp
  check_variants.cpp
  outputs.cpp
  grasp_columns.cpp)
add_library(graspsim::session ALIAS graspsim_session)
target_include_directories(graspsim_session PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_session
  PUBLIC graspsim::scene_format graspsim::scene_hand graspsim::sim graspsim::contact graspsim::grasp_quality graspsim::avatar graspsim::haptics
         nlohmann_json::nlohmann_json glm::glm)
