// The renderer: an OSMesa context, a shadow pass from the sun, the main pass, markers.
#include "scenes/render/renderer.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#define GLM_ENABLE_EXPERIMENTAL
#include <glm/gtx/quaternion.hpp>

#include "scenes/render/camera.hpp"
#include "scenes/render/geometry.hpp"
#include "scenes/render/gl.hpp"
#include "scenes/render/shaders.hpp"

namespace graspsim::render {
namespace {

constexpr int kShadowMapSize = 1024;
constexpr std::uint32_t kMaxPatchCorners = 8;
// sRGB colours of what the scene does not colour
constexpr glm::dvec3 kSkin{0.88, 0.66, 0.54};
constexpr glm::dvec3 kBackground{0.86, 0.88, 0.91};
constexpr glm::dvec3 kDeviceColour{0.15, 0.35, 0.95};
constexpr glm::dvec3 kProxyColour{0.98, 0.82, 0.10};
constexpr glm::dvec3 kStickColour{0.10, 0.75, 0.25};
constexpr glm::dvec3 kSlipColour{0.90, 0.12, 0.10};

// the shaders' display gamma is 2 (sqrt): a colour given for the screen is squared into light
glm::vec3 linear(const glm::dvec3& srgb) { return glm::vec3(srgb * srgb); }

struct Drawable {
  gl::MeshBuffers mesh;
  glm::vec3 albedo{0.5f};
  bool plane = false;  // the table: checkered, drawn from both sides, casts no shadow
  double radius_m = 0.0;  // of a sphere about the shape frame's origin holding the mesh
};

glm::dmat4 pose_matrix(const glm::dvec3& p, const glm::dquat& q) {
  glm::dmat4 m = glm::mat4_cast(q);
  m[3] = glm::dvec4(p, 1.0);
  return m;
}

// The OSMesa context, destroyed after every GL object (it is the Impl's first member).
struct Context {
  OSMesaContext context = nullptr;
  std::vector<std::uint8_t> window;  // OSMesa's own buffer; we draw into framebuffer objects
  Context() = default;
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  ~Context() {
    if (context != nullptr) OSMesaDestroyContext(context);
  }
};

}  // namespace

struct Renderer::Impl {
  Context gl_context;
  const scenes::SessionModel& model;
  RenderSettings settings;
  // lit: shadow taps and highlights (the hand, objects); table / table_far: matte, with and
  // without the taps (the table near the casters and away from them); plain: highlights, no
  // shadow (the markers)
  gl::Program lit_rigid, lit_skinned, table, table_far, plain_rigid, depth_rigid, depth_skinned;
  std::vector<Drawable> objects;
  gl::MeshBuffers hand, sphere, cylinder, cone;
  gl::MeshBuffers patch;  // a table's shadowed part, rewritten every frame
  avatar::SkinnedHand skinned;
  std::array<float, 16 * avatar::kSkinSlots> slots{};
  gl::Targets targets;
  glm::mat4 view_projection{1.0f}, light_matrix{1.0f};
  glm::vec3 eye{0.0f}, to_sun{0.0f};
  std::vector<std::uint8_t> rgba;
  Image image;

  Impl(const scenes::SessionModel& m, const RenderSettings& s);
  ~Impl();
  void make_context();
  void set_frame_uniforms(const gl::Program& p, const glm::mat4& vp) const;
  void draw_rigid(const gl::Program& p, const gl::MeshBuffers& mesh, const glm::dmat4& model_matrix) const;
  void draw_markers(const scenes::Snapshot& s);
  glm::vec4 caster_box(const scenes::Snapshot& s, bool hand) const;
  void draw_table(std::size_t object, const scenes::Snapshot& s, const glm::vec4& casters);
};

// Where the shadow casters (objects, the hand) fall in the shadow map, as (u lo, v lo, u hi, v hi)
// grown by the filter's reach; the map's own range when there are none.
glm::vec4 Renderer::Impl::caster_box(const scenes::Snapshot& s, bool with_hand) const {
  glm::dvec2 lo(1.0), hi(0.0);
  const glm::dmat4 light(light_matrix);
  const auto add = [&](const glm::dvec3& p, double r) {
    // orthographic: a sphere's image is a disc of the same radius in light units
    const glm::dvec4 c = light * glm::dvec4(p, 1.0);
    const glm::dvec2 uv = 0.5 * glm::dvec2(c) + 0.5;
    const double ru = 0.5 * r * glm::length(glm::dvec3(light[0]));
    lo = glm::min(lo, uv - ru);
    hi = glm::max(hi, uv + ru);
  };
  for (std::size_t i = 0; i < objects.size(); ++i)
    if (!objects[i].plane) add(s.object_position_m[i], objects[i].radius_m);
  if (with_hand)
    for (const glm::dvec3& p : skinned.positions_m) add(p, 0.0);
  const double reach = 3.0 / kShadowMapSize;
  return {static_cast<float>(lo.x - reach), static_cast<float>(lo.y - reach), static_cast<float>(hi.x + reach),
          static_cast<float>(hi.y + reach)};
}

Renderer::Impl::Impl(const scenes::SessionModel& m, const RenderSettings& s) : model(m), settings(s) {
  if (s.width < 16 || s.height < 16 || s.width > kMaxImageSide || s.height > kMaxImageSide)
    throw RenderError("image size " + std::to_string(s.width) + "x" + std::to_string(s.height) + " is out of range (16 to " +
                      std::to_string(kMaxImageSide) + " pixels a side)");
  if (s.samples < 1 || s.samples > 16) throw RenderError("multisampling must be 1 to 16 samples");
  make_context();
  lit_rigid = gl::Program("lit", shaders::vertex(false), shaders::lit_fragment(true, true));
  lit_skinned = gl::Program("skinned lit", shaders::vertex(true), shaders::lit_fragment(true, true));
  table = gl::Program("table", shaders::vertex(false), shaders::lit_fragment(true, false));
  table_far = gl::Program("far table", shaders::vertex(false), shaders::lit_fragment(false, false));
  plain_rigid = gl::Program("plain", shaders::vertex(false), shaders::lit_fragment(false, true));
  depth_rigid = gl::Program("shadow", shaders::vertex(false), shaders::kDepthFragment);
  depth_skinned = gl::Program("skinned shadow", shaders::vertex(true), shaders::kDepthFragment);
  targets.make(s.width, s.height, s.samples, kShadowMapSize);

  for (std::size_t i = 0; i < m.scene.objects.size(); ++i) {
    const scenes::SceneObject& o = m.scene.objects[i];
    const DrawMesh d = object_mesh(o, m.sim.body(static_cast<sim::BodyId>(i)));
    double radius = 0.0;
    for (const glm::vec3& p : d.positions) radius = std::max(radius, static_cast<double>(glm::length(p)));
    objects.push_back({gl::upload(d.positions, d.normals, d.indices), linear({o.colour[0], o.colour[1], o.colour[2]}),
                       std::holds_alternative<scenes::PlaneShape>(o.shape), radius});
  }
  if (m.hand_mesh) {
    const avatar::HandMesh& h = *m.hand_mesh;
    std::vector<glm::vec3> p(h.rest_positions_m.begin(), h.rest_positions_m.end());
    std::vector<glm::vec3> n(h.rest_normals.begin(), h.rest_normals.end());
    std::vector<std::uint8_t> slot_bytes;
    std::vector<float> weights;
    for (std::size_t v = 0; v < p.size(); ++v) {
      for (int k = 0; k < 4; ++k) {
        slot_bytes.push_back(h.vertex_slots[v][static_cast<std::size_t>(k)]);
        weights.push_back(static_cast<float>(h.vertex_weights[v][static_cast<std::size_t>(k)]));
      }
    }
    hand = gl::upload(p, n, h.triangles);
    gl::add_skin(hand, slot_bytes, weights);
    skinned = avatar::make_skinned_hand(h);
  }
  const DrawMesh ds = unit_sphere(), dc = unit_cylinder(), dk = unit_cone();
  sphere = gl::upload(ds.positions, ds.normals, ds.indices);
  cylinder = gl::upload(dc.positions, dc.normals, dc.indices);
  cone = gl::upload(dk.positions, dk.normals, dk.indices);
  {
    // room for a square clipped by four lines (at most 8 corners), drawn as a fan
    std::vector<std::uint32_t> fan;
    for (std::uint32_t i = 1; i + 1 < kMaxPatchCorners; ++i) fan.insert(fan.end(), {0, i, i + 1});
    patch = gl::upload(std::vector<glm::vec3>(kMaxPatchCorners), std::vector<glm::vec3>(kMaxPatchCorners), fan);
  }
  gl::check("uploading the scene's meshes");

  // the camera and the sun, fixed for the run
  const Bounds interest = interest_bounds(m);
  const scenes::Camera camera = camera_for(m);
  const ViewMatrices v = view_matrices(camera, static_cast<double>(s.width) / s.height, interest);
  view_projection = glm::mat4(v.projection * v.view);
  eye = glm::vec3(camera.position_m);
  const glm::dvec3 sun = glm::normalize(glm::dvec3(-0.25, -0.35, 1.0));
  to_sun = glm::vec3(sun);
  // the shadow map covers the interest box with room for a lift and the hand's reach
  const double r = interest.radius() + 0.12;
  const glm::dvec3 c = interest.centre() + glm::dvec3(0.0, 0.0, 0.05);
  const glm::dmat4 light_view = glm::lookAt(c + 2.0 * r * sun, c, glm::dvec3(0.0, 1.0, 0.0));
  light_matrix = glm::mat4(glm::ortho(-r, r, -r, r, 0.0, 4.0 * r) * light_view);
  rgba.resize(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height) * 4);
  image.width = s.width;
  image.height = s.height;
  image.rgb.resize(static_cast<std::size_t>(s.width) * static_cast<std::size_t>(s.height) * 3);
}

void Renderer::Impl::make_context() {
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                            OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                            OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  gl_context.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (gl_context.context == nullptr)
    throw RenderError("OSMesa could not make an OpenGL 3.3 core context (install libosmesa6, Mesa's llvmpipe)");
  gl_context.window.resize(4 * 16 * 16);
  if (OSMesaMakeCurrent(gl_context.context, gl_context.window.data(), GL_UNSIGNED_BYTE, 16, 16) == 0)
    throw RenderError("OSMesa could not make its context current");
}

Renderer::Impl::~Impl() {
  for (Drawable& d : objects) d.mesh.release();
  for (gl::MeshBuffers* m : {&hand, &sphere, &cylinder, &cone, &patch}) m->release();
  targets.release();
}

// A table in two parts: where a shadow can fall (the casters' box seen from the sun), with the
// shadow taps; the rest without, pushed back in depth so that it fills only what the first left.
void Renderer::Impl::draw_table(std::size_t i, const scenes::Snapshot& s, const glm::vec4& casters) {
  const Drawable& d = objects[i];
  const double half = std::get<scenes::PlaneShape>(model.scene.objects[i].shape).half_size_m;
  const glm::dquat q = s.object_orientation[i];
  const std::vector<glm::dvec3> corners =
      shadowed_patch(s.object_position_m[i], q, half, glm::dmat4(light_matrix), {casters.x, casters.y}, {casters.z, casters.w});
  glDisable(GL_CULL_FACE);
  if (!corners.empty()) {
    const glm::vec3 n(q * glm::dvec3(0.0, 0.0, 1.0));
    std::array<float, 6 * kMaxPatchCorners> v{};
    for (std::size_t k = 0; k < kMaxPatchCorners; ++k) {
      const glm::vec3 p(corners[std::min(k, corners.size() - 1)]);  // spare corners repeat the last: empty triangles
      const float e[6] = {p.x, p.y, p.z, n.x, n.y, n.z};
      std::copy_n(e, 6, v.data() + 6 * k);
    }
    glBindBuffer(GL_ARRAY_BUFFER, patch.vbo);
    glBufferSubData(GL_ARRAY_BUFFER, 0, sizeof v, v.data());
    set_frame_uniforms(table, view_projection);
    glUniform3fv(table.uniform("u_albedo"), 1, glm::value_ptr(d.albedo));
    glUniform1i(table.uniform("u_pattern"), 1);
    draw_rigid(table, patch, glm::dmat4(1.0));
  }
  set_frame_uniforms(table_far, view_projection);
  glUniform3fv(table_far.uniform("u_albedo"), 1, glm::value_ptr(d.albedo));
  glUniform1i(table_far.uniform("u_pattern"), 1);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.0f, 4.0f);
  draw_rigid(table_far, d.mesh, pose_matrix(s.object_position_m[i], q));
  glDisable(GL_POLYGON_OFFSET_FILL);
}

void Renderer::Impl::set_frame_uniforms(const gl::Program& p, const glm::mat4& vp) const {
  glUseProgram(p.id());
  glUniformMatrix4fv(p.uniform("u_view_projection"), 1, GL_FALSE, glm::value_ptr(vp));
  glUniformMatrix4fv(p.uniform("u_light_matrix"), 1, GL_FALSE, glm::value_ptr(light_matrix));
  glUniform3fv(p.uniform("u_eye"), 1, glm::value_ptr(eye));
  glUniform3fv(p.uniform("u_to_sun"), 1, glm::value_ptr(to_sun));
  glUniform1i(p.uniform("u_shadow"), 0);
  glUniform1f(p.uniform("u_shadow_texel"), 1.0f / kShadowMapSize);
  glUniform1i(p.uniform("u_pattern"), 0);
  glUniform1f(p.uniform("u_specular"), 0.25f);
}

void Renderer::Impl::draw_rigid(const gl::Program& p, const gl::MeshBuffers& mesh, const glm::dmat4& m) const {
  const glm::mat4 model_matrix(m);
  const glm::mat3 normal_matrix(glm::transpose(glm::inverse(glm::dmat3(m))));
  glUniformMatrix4fv(p.uniform("u_model"), 1, GL_FALSE, glm::value_ptr(model_matrix));
  glUniformMatrix3fv(p.uniform("u_normal_matrix"), 1, GL_FALSE, glm::value_ptr(normal_matrix));
  glBindVertexArray(mesh.vao);
  glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
}

void Renderer::Impl::draw_markers(const scenes::Snapshot& s) {
  const gl::Program& p = plain_rigid;
  const auto ball = [&](const glm::dvec3& at, double radius, const glm::dvec3& colour) {
    glUniform3fv(p.uniform("u_albedo"), 1, glm::value_ptr(linear(colour)));
    draw_rigid(p, sphere, glm::scale(glm::translate(glm::dmat4(1.0), at), glm::dvec3(radius)));
  };
  for (const scenes::FingerSnapshot& f : s.fingers) {
    ball(f.device_m, 0.0025, kDeviceColour);
    ball(f.proxy_m, 0.002, kProxyColour);
    const double length = glm::length(f.force_n) * settings.force_arrow_m_per_n;
    if (!f.in_contact || length < 1e-4) continue;
    // the force on the finger, from the contact point out of the object
    const glm::dvec3 dir = f.force_n / glm::length(f.force_n);
    const glm::dquat turn = glm::rotation(glm::dvec3(0.0, 0.0, 1.0), dir);
    const glm::dmat4 base = pose_matrix(f.contact_point_m, turn);
    const double head = std::min(0.006, 0.5 * length);
    glUniform3fv(p.uniform("u_albedo"), 1, glm::value_ptr(linear(f.slipping ? kSlipColour : kStickColour)));
    draw_rigid(p, cylinder, glm::scale(base, glm::dvec3(0.001, 0.001, length - head)));
    draw_rigid(p, cone, glm::scale(glm::translate(base, glm::dvec3(0.0, 0.0, length - head)), glm::dvec3(0.0025, 0.0025, head)));
  }
}

Renderer::Renderer(const scenes::SessionModel& model, const RenderSettings& settings)
    : impl_(std::make_unique<Impl>(model, settings)) {}

Renderer::~Renderer() = default;

std::string Renderer::description() const {
  return std::string(reinterpret_cast<const char*>(glGetString(GL_RENDERER))) + ", OpenGL " +
         reinterpret_cast<const char*>(glGetString(GL_VERSION));
}

const Image& Renderer::draw(const scenes::Snapshot& s) {
  Impl& r = *impl_;
  const bool hand = r.model.hand_mesh.has_value() && s.has_hand;
  if (hand) {
    // K_b(q) in the world from the avatar
    avatar::JointVector q;
    for (int j = 0; j < avatar::kJointCount; ++j) q[j] = s.joint_angles_rad[static_cast<std::size_t>(j)];
    avatar::skin_hand(*r.model.hand_mesh, q, s.wrist, r.skinned);
    for (int b = 0; b < avatar::kSkinSlots; ++b) {
      const glm::mat4 world(r.skinned.slot_matrices[static_cast<std::size_t>(b)]);
      std::copy_n(glm::value_ptr(world), 16, r.slots.data() + 16 * b);
    }
  }
  const auto object_matrix = [&](std::size_t i) { return pose_matrix(s.object_position_m[i], s.object_orientation[i]); };

  // the sun's depth: everything but the table casts a shadow
  glBindFramebuffer(GL_FRAMEBUFFER, r.targets.fbo_shadow);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  glDisable(GL_CULL_FACE);
  r.set_frame_uniforms(r.depth_rigid, r.light_matrix);
  for (std::size_t i = 0; i < r.objects.size(); ++i)
    if (!r.objects[i].plane) r.draw_rigid(r.depth_rigid, r.objects[i].mesh, object_matrix(i));
  if (hand) {
    r.set_frame_uniforms(r.depth_skinned, r.light_matrix);
    glUniformMatrix4fv(r.depth_skinned.uniform("u_slots"), avatar::kSkinSlots, GL_FALSE, r.slots.data());
    glBindVertexArray(r.hand.vao);
    glDrawElements(GL_TRIANGLES, r.hand.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);

  // the picture
  glBindFramebuffer(GL_FRAMEBUFFER, r.targets.fbo_scene);
  glViewport(0, 0, r.settings.width, r.settings.height);
  const glm::vec3 bg = linear(kBackground);
  glClearColor(std::pow(bg.x, 1.0f / 2.2f), std::pow(bg.y, 1.0f / 2.2f), std::pow(bg.z, 1.0f / 2.2f), 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, r.targets.shadow);
  // nearest first, so that depth tests spare the table's pixels behind the hand and objects
  if (hand) {
    r.set_frame_uniforms(r.lit_skinned, r.view_projection);
    glDisable(GL_CULL_FACE);
    glUniform3fv(r.lit_skinned.uniform("u_albedo"), 1, glm::value_ptr(linear(kSkin)));
    glUniform1f(r.lit_skinned.uniform("u_specular"), 0.12f);
    glUniformMatrix4fv(r.lit_skinned.uniform("u_slots"), avatar::kSkinSlots, GL_FALSE, r.slots.data());
    glBindVertexArray(r.hand.vao);
    glDrawElements(GL_TRIANGLES, r.hand.index_count, GL_UNSIGNED_INT, nullptr);
  }
  r.set_frame_uniforms(r.lit_rigid, r.view_projection);
  glEnable(GL_CULL_FACE);
  for (std::size_t i = 0; i < r.objects.size(); ++i) {
    const Drawable& d = r.objects[i];
    if (d.plane) continue;
    glUniform3fv(r.lit_rigid.uniform("u_albedo"), 1, glm::value_ptr(d.albedo));
    glUniform1f(r.lit_rigid.uniform("u_specular"), 0.35f);
    r.draw_rigid(r.lit_rigid, d.mesh, object_matrix(i));
  }
  const glm::vec4 casters = r.caster_box(s, hand);
  for (std::size_t i = 0; i < r.objects.size(); ++i)
    if (r.objects[i].plane) r.draw_table(i, s, casters);
  glDisable(GL_CULL_FACE);
  if (r.settings.markers) {
    r.set_frame_uniforms(r.plain_rigid, r.view_projection);
    r.draw_markers(s);
  }

  r.targets.read_rgb(r.rgba, r.image.rgb);
  gl::check("drawing a frame");
  return r.image;
}

}  // namespace graspsim::render
