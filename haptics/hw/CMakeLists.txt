# graspsim::haptics_hw: the Novint Falcon (libusb) and 3Dconnexion SpaceMouse (hidapi) backends,
# built on graspsim::haptics; the program registers them (register.hpp). Layers (docs/references.md section 7): transports, pure codecs and
# kinematics, devices.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
pkg_check_modules(HIDAPI REQUIRED IMPORTED_TARGET hidapi-hidraw)

add_library(graspsim_haptics_hw STATIC
  transport.cpp
  falcon_codec.cpp
  falcon_kinematics.cpp
  falcon_firmware.cpp
  falcon_device.cpp
  spacemouse_keys.cpp
  spacemouse_report.cpp
  spacemouse_mapping.cpp
  spacemouse_device.cpp
  libusb_transport.cpp
  hidapi_transport.cpp
  opengloves_protocol.cpp
  glove_serial.cpp
  backends.cpp
  register.cpp
)
add_library(graspsim::haptics_hw ALIAS graspsim_haptics_hw)
graspsim_module(graspsim_haptics_hw haptics_hw)
target_link_libraries(graspsim_haptics_hw PUBLIC graspsim::haptics PRIVATE PkgConfig::LIBUSB PkgConfig::HIDAPI)
