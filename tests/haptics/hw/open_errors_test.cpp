// What a failed open says: libusb's own error and the fix for that error (the claim said
// "another program holds it" for every libusb error), and for a hidraw node the errno of the
// open (it blamed permissions or spacenavd for any failure; spacenavd grabs the input event
// node, never hidraw).
#include <gtest/gtest.h>

#include <libusb.h>

#include <cerrno>
#include <string>

#include "haptics/device.hpp"
#include "haptics/hw/hidapi_transport.hpp"
#include "haptics/hw/libusb_transport.hpp"

namespace graspsim::haptics::hw {
namespace {

std::string claim(int e) { return describe_falcon_usb_failure("falcon:0", "claim", "bus 1 port 2 (address 5)", e); }

TEST(FalconOpenErrors, EachLibusbErrorSaysWhatLibusbSaidAndItsOwnFix) {
  EXPECT_EQ(usb_failure_of(LIBUSB_ERROR_BUSY), UsbFailure::busy);
  EXPECT_EQ(usb_failure_of(LIBUSB_ERROR_ACCESS), UsbFailure::access);
  EXPECT_EQ(usb_failure_of(LIBUSB_ERROR_NO_DEVICE), UsbFailure::not_found);
  EXPECT_EQ(usb_failure_of(LIBUSB_ERROR_NOT_FOUND), UsbFailure::not_found);
  EXPECT_EQ(usb_failure_of(LIBUSB_ERROR_IO), UsbFailure::other);
  EXPECT_EQ(claim(LIBUSB_ERROR_BUSY),
            "falcon:0: cannot claim the Falcon at bus 1 port 2 (address 5) (LIBUSB_ERROR_BUSY: Resource busy): another "
            "program holds its interface (a second graspsim, libnifalcon, Novint's driver): close it and retry");
  const std::string access = claim(LIBUSB_ERROR_ACCESS);
  EXPECT_NE(access.find("(LIBUSB_ERROR_ACCESS: Access denied (insufficient permissions)): no permission"), std::string::npos)
      << access;
  EXPECT_NE(access.find("udev rule for 0403:cb48"), std::string::npos) << access;
  const std::string gone = claim(LIBUSB_ERROR_NOT_FOUND);
  EXPECT_NE(gone.find("(LIBUSB_ERROR_NOT_FOUND: Entity not found): it went away or has no interface 0"), std::string::npos)
      << gone;
  const std::string unplugged = describe_falcon_usb_failure("falcon:1", "open", "bus 2 port 1 (address 3)", LIBUSB_ERROR_NO_DEVICE);
  EXPECT_NE(unplugged.find("falcon:1: cannot open the Falcon at bus 2 port 1 (address 3) (LIBUSB_ERROR_NO_DEVICE: No such "
                           "device (it may have been disconnected)): it went away (unplugged or reset)"),
            std::string::npos)
      << unplugged;
  const std::string io = claim(LIBUSB_ERROR_IO);
  EXPECT_NE(io.find("(LIBUSB_ERROR_IO: Input/Output Error): replug it and retry; if it persists, LIBUSB_DEBUG=4"), std::string::npos)
      << io;
  // only a busy interface blames another program
  for (int e : {LIBUSB_ERROR_ACCESS, LIBUSB_ERROR_NOT_FOUND, LIBUSB_ERROR_NO_DEVICE, LIBUSB_ERROR_IO, LIBUSB_ERROR_NO_MEM})
    EXPECT_EQ(claim(e).find("another program"), std::string::npos) << claim(e);
}

std::string hid(int e, std::string_view said = "") {
  return describe_hid_open_failure("spacemouse:0", "/dev/hidraw3", e, said);
}

TEST(SpaceMouseOpenErrors, EachFailureSaysWhatFailedAndNeverBlamesSpacenavd) {
  EXPECT_NE(hid(EACCES).find("spacemouse:0: cannot open /dev/hidraw3 (Permission denied): no permission on the hidraw "
                             "node: add a udev rule"),
            std::string::npos)
      << hid(EACCES);
  EXPECT_EQ(hid(ENOENT), "spacemouse:0: cannot open /dev/hidraw3 (No such file or directory): the node went away "
                         "(unplugged) after it was listed: plug it back in and retry");
  EXPECT_NE(hid(EBUSY).find("(Device or resource busy): another program holds the node"), std::string::npos) << hid(EBUSY);
  EXPECT_EQ(hid(EIO), "spacemouse:0: cannot open /dev/hidraw3 (Input/output error): replug the SpaceMouse and retry");
  EXPECT_EQ(hid(0, "Failed to open a device"),
            "spacemouse:0: cannot open /dev/hidraw3 (hidapi: Failed to open a device): replug the SpaceMouse and retry");
  for (int e : {EACCES, ENOENT, EBUSY, EIO, 0}) {
    EXPECT_EQ(hid(e).find("spacenavd"), std::string::npos) << hid(e);
    if (e != EACCES) {
      EXPECT_EQ(hid(e).find("permission"), std::string::npos) << hid(e);
    }
  }
}

// The real open of a node that is not there: errno reaches the message.
TEST(SpaceMouseOpenErrors, AMissingNodeIsSaidToBeGone) {
  try {
    open_hid_path("/nonexistent/hidraw9", "spacemouse:2", 0x256f, 0xc633);
    FAIL() << "opened";
  } catch (const DeviceError& e) {
    EXPECT_STREQ(e.what(), "spacemouse:2: cannot open /nonexistent/hidraw9 (No such file or directory): the node went "
                           "away (unplugged) after it was listed: plug it back in and retry");
  }
}

}  // namespace
}  // namespace graspsim::haptics::hw
