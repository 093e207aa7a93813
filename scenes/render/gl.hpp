#pragma once
// Internal to scenes/render: the OpenGL 3.3 core API as OSMesa exports it (no loader: Mesa's
// libOSMesa carries every entry point), and the few GL objects the renderer owns.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace graspsim::render::gl {

/// Throws RenderError naming `what` if GL reports an error (called once per stage, not per call).
void check(std::string_view what);

/// A linked program from GLSL sources; throws RenderError with the compiler's log.
class Program {
 public:
  Program() = default;
  Program(std::string_view name, const std::string& vertex, const std::string& fragment);
  ~Program();
  Program(Program&& o) noexcept : id_(o.id_) { o.id_ = 0; }
  Program& operator=(Program&& o) noexcept;
  GLuint id() const { return id_; }
  GLint uniform(const char* name) const { return glGetUniformLocation(id_, name); }

 private:
  GLuint id_ = 0;
};

/// Vertex attributes of every drawn mesh: 0 position, 1 normal; skinned meshes add 2 slots
/// (4 unsigned bytes) and 3 weights (4 floats).
struct MeshBuffers {
  GLuint vao = 0, vbo = 0, ebo = 0, skin_vbo = 0;
  GLsizei index_count = 0;
  void release();
};

/// Uploads positions and normals (float, interleaved) and the triangle indices.
MeshBuffers upload(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                   const std::vector<std::uint32_t>& indices);
/// Adds the skinning attributes to a mesh made by upload().
void add_skin(MeshBuffers& mesh, const std::vector<std::uint8_t>& slots4, const std::vector<float>& weights4);

/// A frame's render targets: the scene (multisampled renderbuffers when samples > 1), the
/// resolve its samples are averaged into, and the sun's depth map (a comparison texture).
struct Targets {
  GLuint fbo_scene = 0, colour = 0, depth = 0, fbo_resolve = 0, colour_resolved = 0, fbo_shadow = 0, shadow = 0;
  int width = 0, height = 0, samples = 1;
  /// Throws RenderError for a framebuffer GL will not complete.
  void make(int width, int height, int samples, int shadow_size);
  void release();
  /// The scene's picture resolved and read back into `rgb` (top row first) through `rgba`
  /// (both sized by the caller: 4 and 3 bytes a pixel).
  void read_rgb(std::vector<std::uint8_t>& rgba, std::vector<std::uint8_t>& rgb) const;
};

}  // namespace graspsim::render::gl
