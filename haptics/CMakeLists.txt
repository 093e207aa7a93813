# graspsim::haptics (see DESIGN.md). The hardware backends (Falcon over libusb, SpaceMouse over
# hidapi) live in hw/ as graspsim::haptics_hw, which graspsim::haptics links.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/hw/CMakeLists.txt)
  add_subdirectory(hw)
endif()
add_library(graspsim_haptics INTERFACE)
add_library(graspsim::haptics ALIAS graspsim_haptics)
target_include_directories(graspsim_haptics INTERFACE ${GRASPSIM_INCLUDE_ROOT})
if(TARGET graspsim_haptics_hw)
  target_link_libraries(graspsim_haptics INTERFACE graspsim::haptics_hw)
endif()
