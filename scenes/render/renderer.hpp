#pragma once
// The offscreen renderer (issue 16): one published snapshot of a session in, one RGB image out,
// through an OpenGL 3.3 core context on OSMesa (llvmpipe: software, no display, no GPU). It
// draws the skinned hand (skinned on the GPU with HandMesh's slot matrices), every object in
// its colour, the table with a checker, a sun's shadows (a shadow map) so that a fingertip
// reads as touching, and optionally markers: device points (blue), proxies (yellow) and the
// force on each finger as an arrow from its contact point (green sticking, red slipping).
//
// A Renderer belongs to the thread that made it (the GL context is current there). It reads
// the model (meshes, colours, camera) once and only snapshots after that; nothing in the
// session calls it.
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "scenes/session/recording.hpp"
#include "scenes/session/session.hpp"

namespace graspsim::render {

/// Anything the renderer cannot do (no OSMesa context, a shader that does not compile, a size
/// out of range), in words naming what failed.
struct RenderError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Largest image side (pixels): what llvmpipe draws in reasonable time.
inline constexpr int kMaxImageSide = 4096;

struct RenderSettings {
  int width = 640;   ///< pixels
  int height = 480;  ///< pixels
  /// Multisampling (1: none, the default: on llvmpipe the frame's cost grows with the samples,
  /// scenes/render/README.md).
  int samples = 1;
  bool markers = false;
  double force_arrow_m_per_n = 0.03;  ///< arrow length per newton
};

/// 8-bit RGB, rows top first.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

class Renderer {
 public:
  /// Makes the context on this thread and uploads the model's meshes. Throws RenderError.
  Renderer(const scenes::SessionModel& model, const RenderSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws one snapshot; the image stays valid until the next call. Same snapshot, same
  /// bytes. Throws RenderError when GL reports an error.
  const Image& draw(const scenes::Snapshot& snapshot);

  /// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  std::string description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace graspsim::render
