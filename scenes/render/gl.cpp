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

}  // namespace graspsim::render::gl
