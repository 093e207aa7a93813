# Tests of the hardware backends (Falcon, SpaceMouse): codecs and kinematics, the devices
# against in-process emulators, and end to end through umockdev.
add_library(graspsim_haptics_hw_emulators STATIC falcon_emulator.cpp)
target_include_directories(graspsim_haptics_hw_emulators PUBLIC ${GRASPSIM_INCLUDE_ROOT})
target_link_libraries(graspsim_haptics_hw_emulators PUBLIC graspsim::haptics_hw)

find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)  # the error codes, for open_errors_test
graspsim_add_test(NAME haptics_hw_tests LABEL haptics
  SOURCES falcon_codec_test.cpp open_errors_test.cpp falcon_kinematics_test.cpp falcon_device_test.cpp spacemouse_test.cpp spacemouse_enterprise_test.cpp
    falcon_transient_test.cpp spacemouse_reconnect_test.cpp
    backends_test.cpp opengloves_protocol_test.cpp glove_pty_test.cpp
  LIBS graspsim::haptics graspsim::haptics_hw graspsim_haptics_hw_emulators graspsim::program_registry PkgConfig::LIBUSB)

# Layer 3: the real libusb/hidapi transports against umockdev testbeds. The program runs with
# libumockdev-preload (umockdev-wrapper), for discovery and for every test.
find_package(PkgConfig REQUIRED)
pkg_check_modules(UMOCKDEV IMPORTED_TARGET umockdev-1.0)
find_program(UMOCKDEV_WRAPPER umockdev-wrapper)
if(NOT UMOCKDEV_FOUND OR NOT UMOCKDEV_WRAPPER)
  message(WARNING "umockdev (libumockdev-dev, umockdev) not found: the end-to-end Falcon and "
                  "SpaceMouse tests are not built; scripts/setup.sh installs both")
  return()
endif()
# gtest_discover_tests takes its launcher from the target's CROSSCOMPILING_EMULATOR, which the
# target takes from this variable when it is created. The script preloads umockdev and keeps
# ASan's link-order check quiet (discovery runs at build time, outside CI's environment).
set(CMAKE_CROSSCOMPILING_EMULATOR env UMOCKDEV_WRAPPER=${UMOCKDEV_WRAPPER} /bin/sh
  ${CMAKE_CURRENT_SOURCE_DIR}/run_under_umockdev.sh)
graspsim_add_test(NAME haptics_hw_umockdev_tests LABEL haptics
  SOURCES umockdev_falcon.cpp umockdev_spacemouse.cpp umockdev_test.cpp
  LIBS graspsim::haptics graspsim::haptics_hw graspsim_haptics_hw_emulators PkgConfig::UMOCKDEV)
unset(CMAKE_CROSSCOMPILING_EMULATOR)
