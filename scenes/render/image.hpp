#pragma once
// Encoding and composing the renderer's images: PNG (libpng; the same pixels give the same
// bytes), JPEG (libjpeg-turbo, for the live view), box-filter downscaling, and the contact
// sheet: a grid of frames, each labelled with its simulated time.
#include <string>
#include <vector>

#include "scenes/render/renderer.hpp"

namespace graspsim::render {

/// The PNG file of an image (8-bit RGB, no time stamp or other varying chunk). Throws
/// RenderError when libpng fails.
std::string encode_png(const Image& image);

/// A JPEG of an image at `quality` (1 to 100). Throws RenderError when libjpeg-turbo fails.
std::string encode_jpeg(const Image& image, int quality);

/// The image shrunk by an integer factor (each output pixel the mean of a factor x factor block;
/// the last partial rows and columns are dropped).
Image downscale(const Image& image, int factor);

/// One cell of a contact sheet.
struct SheetCell {
  Image image;
  double time_s = 0.0;
};

/// The cells in rows of `columns`, in order, with a 4-pixel margin, each labelled "12.345 s" in
/// its top-left corner. Every cell must have the first one's size.
Image contact_sheet(const std::vector<SheetCell>& cells, int columns);

}  // namespace graspsim::render
