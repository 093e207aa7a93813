# graspsim::haptics (see docs/architecture.md and README.md). The hardware backends (Falcon over libusb,
# SpaceMouse over hidapi) live in hw/ as graspsim::haptics_hw, built on graspsim::haptics; the
# program registers them (graspsim::haptics::hw::register_backends, haptics/hw/register.hpp).
add_library(graspsim_haptics STATIC
  builtin_backends.cpp
  clock.cpp
  device.cpp
  atomic_file.cpp
  file_io.cpp
  gravity.cpp
  loop.cpp
  numbers.cpp
  operator.cpp
  recorder.cpp
  registry.cpp
  replay.cpp
  safety.cpp
  scripted.cpp
  session_log.cpp
  tracked_hand.cpp
  trajectory.cpp)
add_library(graspsim::haptics ALIAS graspsim_haptics)
graspsim_module(graspsim_haptics haptics)
target_link_libraries(graspsim_haptics
  PUBLIC glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json Eigen3::Eigen)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
