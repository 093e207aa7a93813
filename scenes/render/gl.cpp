// The GL objects of the renderer: programs and mesh buffers.
#include "scenes/render/gl.hpp"

#include "scenes/render/renderer.hpp"

namespace graspsim::render::gl {
namespace {

std::string error_name(GLenum e) {
  switch (e) {
    case GL_INVALID_ENUM: return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE: return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION: return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION: return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY: return "GL_OUT_OF_MEMORY";
    default: return "GL error " + std::to_string(e);
  }
}

GLuint compile(std::string_view program, GLenum kind, const std::string& source) {
  const GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (ok == GL_TRUE) return s;
  GLint length = 0;
  glGetShaderiv(s, GL_INFO_LOG_LENGTH, &length);
  std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
  glGetShaderInfoLog(s, length, nullptr, log.data());
  glDeleteShader(s);
  throw RenderError(std::string(program) + (kind == GL_VERTEX_SHADER ? " vertex" : " fragment") +
                    " shader does not compile: " + log.c_str());
}

}  // namespace

void check(std::string_view what) {
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) throw RenderError(std::string(what) + ": " + error_name(e));
}

Program::Program(std::string_view name, const std::string& vertex, const std::string& fragment) {
  const GLuint vs = compile(name, GL_VERTEX_SHADER, vertex);
  GLuint fs = 0;
  try {
    fs = compile(name, GL_FRAGMENT_SHADER, fragment);
  } catch (...) {
    glDeleteShader(vs);
    throw;
  }
  id_ = glCreateProgram();
  glAttachShader(id_, vs);
  glAttachShader(id_, fs);
  glLinkProgram(id_);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(id_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[2048] = {};
    glGetProgramInfoLog(id_, sizeof log, nullptr, log);
    glDeleteProgram(id_);
    id_ = 0;
    throw RenderError(std::string(name) + " program does not link: " + log);
  }
}

Program::~Program() {
  if (id_ != 0) glDeleteProgram(id_);
}

Program& Program::operator=(Program&& o) noexcept {
  if (this != &o) {
    if (id_ != 0) glDeleteProgram(id_);
    id_ = o.id_;
    o.id_ = 0;
  }
  return *this;
}

void MeshBuffers::release() {
  if (vao != 0) glDeleteVertexArrays(1, &vao);
  const GLuint buffers[3] = {vbo, ebo, skin_vbo};
  for (const GLuint b : buffers)
    if (b != 0) glDeleteBuffers(1, &b);
  *this = MeshBuffers{};
}

MeshBuffers upload(const std::vector<glm::vec3>& positions, const std::vector<glm::vec3>& normals,
                   const std::vector<std::uint32_t>& indices) {
  MeshBuffers m;
  std::vector<float> interleaved;
  interleaved.reserve(positions.size() * 6);
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const float v[6] = {positions[i].x, positions[i].y, positions[i].z, normals[i].x, normals[i].y, normals[i].z};
    interleaved.insert(interleaved.end(), v, v + 6);
  }
  glGenVertexArrays(1, &m.vao);
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), reinterpret_cast<const void*>(3 * sizeof(float)));
  glGenBuffers(1, &m.ebo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, m.ebo);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(), GL_STATIC_DRAW);
  m.index_count = static_cast<GLsizei>(indices.size());
  glBindVertexArray(0);
  return m;
}

void add_skin(MeshBuffers& m, const std::vector<std::uint8_t>& slots4, const std::vector<float>& weights4) {
  const std::size_t n = slots4.size() / 4;
  std::vector<std::uint8_t> bytes(n * 20);
  for (std::size_t i = 0; i < n; ++i) {
    std::copy_n(slots4.data() + 4 * i, 4, bytes.data() + 20 * i);
    std::copy_n(reinterpret_cast<const std::uint8_t*>(weights4.data() + 4 * i), 16, bytes.data() + 20 * i + 4);
  }
  glBindVertexArray(m.vao);
  glGenBuffers(1, &m.skin_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, m.skin_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(bytes.size()), bytes.data(), GL_STATIC_DRAW);
  glEnableVertexAttribArray(2);
  glVertexAttribIPointer(2, 4, GL_UNSIGNED_BYTE, 20, nullptr);
  glEnableVertexAttribArray(3);
  glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, 20, reinterpret_cast<const void*>(4));
  glBindVertexArray(0);
}

void Targets::make(int w, int h, int n, int shadow_size) {
  width = w;
  height = h;
  samples = n;
  const auto complete = [](const char* what) {
    if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw RenderError(std::string("the ") + what + " framebuffer is incomplete");
  };
  glGenFramebuffers(1, &fbo_scene);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_scene);
  glGenRenderbuffers(1, &colour);
  glBindRenderbuffer(GL_RENDERBUFFER, colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, n > 1 ? n : 0, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour);
  glGenRenderbuffers(1, &depth);
  glBindRenderbuffer(GL_RENDERBUFFER, depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, n > 1 ? n : 0, GL_DEPTH_COMPONENT24, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth);
  complete("scene");
  if (n > 1) {
    glGenFramebuffers(1, &fbo_resolve);
    glBindFramebuffer(GL_FRAMEBUFFER, fbo_resolve);
    glGenRenderbuffers(1, &colour_resolved);
    glBindRenderbuffer(GL_RENDERBUFFER, colour_resolved);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour_resolved);
    complete("resolve");
  }
  glGenTextures(1, &shadow);
  glBindTexture(GL_TEXTURE_2D, shadow);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, shadow_size, shadow_size, 0, GL_DEPTH_COMPONENT, GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glGenFramebuffers(1, &fbo_shadow);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo_shadow);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow, 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  complete("shadow");
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  check("making the framebuffers");
}

void Targets::release() {
  const GLuint fbos[] = {fbo_scene, fbo_resolve, fbo_shadow};
  const GLuint rbs[] = {colour, depth, colour_resolved};
  glDeleteFramebuffers(3, fbos);
  glDeleteRenderbuffers(3, rbs);
  glDeleteTextures(1, &shadow);
  *this = Targets{};
}

void Targets::read_rgb(std::vector<std::uint8_t>& rgba, std::vector<std::uint8_t>& rgb) const {
  GLuint read_from = fbo_scene;
  if (samples > 1) {
    glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo_scene);
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, fbo_resolve);
    glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    read_from = fbo_resolve;
  }
  glBindFramebuffer(GL_READ_FRAMEBUFFER, read_from);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  // GL's rows run bottom up
  const auto w = static_cast<std::size_t>(width), h = static_cast<std::size_t>(height);
  for (std::size_t y = 0; y < h; ++y) {
    const std::uint8_t* src = rgba.data() + (h - 1 - y) * w * 4;
    std::uint8_t* dst = rgb.data() + y * w * 3;
    for (std::size_t x = 0; x < w; ++x) {
      dst[3 * x] = src[4 * x];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
}

}  // namespace graspsim::render::gl
