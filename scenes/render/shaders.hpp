#pragma once
// Internal to scenes/render: the GLSL 3.30 core sources. One vertex shader for rigid meshes and
// one for the skinned hand (linear blend skinning on the GPU with HandMesh's slot matrices,
// normals by the cofactor of the blended matrix as avatar::skin_hand does), one lit fragment
// shader (a hemisphere sky, a sun with a percentage-closer-filtered shadow map (Reeves et al.
// 1987), Blinn-Phong highlights, the table's checker) and an empty one for the shadow pass.
#include <string>

namespace graspsim::render::shaders {

inline std::string vertex(bool skinned) {
  std::string s = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_view_projection;
uniform mat4 u_light_matrix;
out vec3 v_world;
out vec3 v_normal;
out vec4 v_light;
)";
  if (skinned) {
    s += R"(layout(location = 2) in uvec4 a_slots;
layout(location = 3) in vec4 a_weights;
uniform mat4 u_slots[21];
void main() {
  mat4 m = a_weights.x * u_slots[a_slots.x] + a_weights.y * u_slots[a_slots.y] +
           a_weights.z * u_slots[a_slots.z] + a_weights.w * u_slots[a_slots.w];
  vec4 w = m * vec4(a_position, 1.0);
  vec3 a = m[0].xyz, b = m[1].xyz, c = m[2].xyz;
  v_normal = a_normal.x * cross(b, c) + a_normal.y * cross(c, a) + a_normal.z * cross(a, b);
)";
  } else {
    s += R"(uniform mat4 u_model;
uniform mat3 u_normal_matrix;
void main() {
  vec4 w = u_model * vec4(a_position, 1.0);
  v_normal = u_normal_matrix * a_normal;
)";
  }
  s += R"(  v_world = w.xyz;
  v_light = u_light_matrix * w;
  gl_Position = u_view_projection * w;
}
)";
  return s;
}

// The lit fragment shader; `shadowed` samples the shadow map. llvmpipe runs both sides of a
// branch on every pixel, so a surface that needs no shadow gets the shader without the taps.
// `glossy` adds the highlight (the table, matte, goes without its pow).
inline std::string lit_fragment(bool shadowed, bool glossy) {
  std::string s = R"(#version 330 core
in vec3 v_world;
in vec3 v_normal;
in vec4 v_light;
uniform vec3 u_albedo;          // linear RGB
uniform float u_specular;
uniform int u_pattern;          // 1: the table's 5 cm checker
uniform vec3 u_eye;
uniform vec3 u_to_sun;          // unit, toward the light
uniform sampler2DShadow u_shadow;
uniform float u_shadow_texel;   // 1 / shadow map size
out vec4 o_colour;
)";
  if (shadowed) {
    s += R"(
float sunlight(vec3 n) {
  vec3 p = v_light.xyz / v_light.w * 0.5 + 0.5;
  // slope-scaled bias against acne; 2 x 2 bilinear taps (3 x 3 texels) soften the edge
  float bias = 0.0005 + 0.0015 * (1.0 - max(dot(n, u_to_sun), 0.0));
  float lit = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      lit += texture(u_shadow, vec3(p.xy + (vec2(i, j) - 0.5) * u_shadow_texel, p.z - bias));
  return 0.25 * lit;
}
)";
  } else {
    s += "float sunlight(vec3 n) { return 1.0; }\n";
  }
  s += R"(
void main() {
  vec3 n = normalize(v_normal);
  if (!gl_FrontFacing) n = -n;
  vec3 albedo = u_albedo;
  if (u_pattern == 1) {
    vec2 cell = floor(v_world.xy / 0.05);
    albedo *= mod(cell.x + cell.y, 2.0) < 0.5 ? 1.0 : 0.93;
  }
  float diffuse = max(dot(n, u_to_sun), 0.0);
  float sun = diffuse * sunlight(n);
  vec3 sky = mix(vec3(0.23, 0.21, 0.19), vec3(0.50, 0.55, 0.64), 0.5 + 0.5 * n.z);
  vec3 c = albedo * (sky + vec3(1.0, 0.96, 0.90) * 1.1 * sun);
)";
  if (glossy) {
    s += R"(  vec3 view = normalize(u_eye - v_world);
  vec3 half_way = normalize(view + u_to_sun);
  c += vec3(u_specular * pow(max(dot(n, half_way), 0.0), 48.0) * sun);
)";
  }
  s += R"(
  // display gamma 2 (sqrt): close to sRGB's, and cheap where pow is not
  o_colour = vec4(sqrt(clamp(c, 0.0, 1.0)), 1.0);
}
)";
  return s;
}

inline const std::string kDepthFragment = R"(#version 330 core
void main() {}
)";

}  // namespace graspsim::render::shaders
