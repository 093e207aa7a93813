# Tests of the hardware backends (Falcon, SpaceMouse): codecs and kinematics, the devices
# against in-process emulators, and end to end through umockdev.
add_library(graspsim_haptics_hw_emulators STATIC falcon_emulator.cpp)
target_include_directories(graspsim_haptics_hw_emulators PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_haptics_hw_emulators PUBLIC graspsim::haptics_hw)

graspsim_add_test(NAME haptics_hw_tests LABEL haptics
  SOURCES falcon_codec_test.cpp falcon_kinematics_test.cpp falcon_device_test.cpp spacemouse_test.cpp backends_test.cpp
  LIBS graspsim::haptics_hw graspsim_haptics_hw_emulators)
