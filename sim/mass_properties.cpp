// Mass properties of the shapes. Closed forms for the primitives; polyhedra by the divergence
// theorem as a sum of signed tetrahedra from an interior-ish origin (Mirtich 1996, in the
// covariance form of Blow & Binstock 2004, "How to find the inertia tensor").
#include "sim/mass_properties.hpp"

#include <cmath>
#include <numbers>

#include <glm/gtc/quaternion.hpp>

namespace graspsim::sim {
namespace {

glm::dmat3 diagonal(double x, double y, double z) {
  glm::dmat3 m(0.0);
  m[0][0] = x;
  m[1][1] = y;
  m[2][2] = z;
  return m;
}

}  // namespace

MassProperties sphere_mass_properties(double r) {
  MassProperties p;
  p.volume_m3 = 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double i = 0.4 * p.volume_m3 * r * r;
  p.inertia_about_center = diagonal(i, i, i);
  return p;
}

MassProperties box_mass_properties(const glm::dvec3& h) {
  MassProperties p;
  p.volume_m3 = 8.0 * h.x * h.y * h.z;
  const double m = p.volume_m3;
  // (m / 12) (b^2 + c^2) with full lengths b = 2 h_y, c = 2 h_z.
  p.inertia_about_center = diagonal(m / 3.0 * (h.y * h.y + h.z * h.z), m / 3.0 * (h.x * h.x + h.z * h.z),
                                    m / 3.0 * (h.x * h.x + h.y * h.y));
  return p;
}

MassProperties capsule_mass_properties(double r, double h) {
  const double pi = std::numbers::pi;
  const double cylinder = pi * r * r * 2.0 * h;
  const double caps = 4.0 / 3.0 * pi * r * r * r;  // both hemispheres together
  MassProperties p;
  p.volume_m3 = cylinder + caps;
  // A hemisphere's centre of mass is 3r/8 from its flat face; shifting both caps from the face
  // to the capsule centre gives caps (2r^2/5 + h^2 + 3hr/4) about a transverse axis.
  const double transverse = cylinder * (3.0 * r * r + 4.0 * h * h) / 12.0 + caps * (0.4 * r * r + h * h + 0.75 * h * r);
  const double axial = cylinder * r * r / 2.0 + caps * 0.4 * r * r;
  p.inertia_about_center = diagonal(transverse, transverse, axial);
  return p;
}

MassProperties mesh_mass_properties(const TriangleMesh& mesh) {
  // Origin at the vertex mean keeps the tetrahedra small and the sums well conditioned.
  glm::dvec3 origin(0.0);
  for (const glm::dvec3& v : mesh.vertices_m) origin += v;
  origin /= static_cast<double>(mesh.vertices_m.size());

  double volume = 0.0;
  glm::dvec3 first_moment(0.0);
  glm::dmat3 covariance(0.0);  // integral of x x^T dV about origin
  for (const auto& t : mesh.triangles) {
    const glm::dvec3 a = mesh.vertices_m[t[0]] - origin;
    const glm::dvec3 b = mesh.vertices_m[t[1]] - origin;
    const glm::dvec3 c = mesh.vertices_m[t[2]] - origin;
    const double det = glm::dot(a, glm::cross(b, c));  // 6 x signed volume
    volume += det / 6.0;
    first_moment += det / 24.0 * (a + b + c);
    // Integral over the tetrahedron (0, a, b, c) of x_i x_j: det/120 (sum_k p_ki p_kj + s_i s_j),
    // s = a + b + c (canonical tetrahedron covariance).
    const glm::dvec3 s = a + b + c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        covariance[j][i] += det / 120.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
  }
  MassProperties p;
  p.volume_m3 = volume;
  const glm::dvec3 com = first_moment / volume;
  p.center_m = origin + com;
  // Covariance about the centre of mass, then I = trace(C) Id - C.
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) covariance[j][i] -= volume * com[i] * com[j];
  const double trace = covariance[0][0] + covariance[1][1] + covariance[2][2];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) p.inertia_about_center[j][i] = (i == j ? trace : 0.0) - covariance[j][i];
  return p;
}

void principal_axes(const glm::dmat3& inertia, glm::dvec3& principal_out, glm::dquat& rotation_out) {
  double a[3][3];
  double v[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) a[i][j] = 0.5 * (inertia[j][i] + inertia[i][j]);
  const double scale = std::abs(a[0][0]) + std::abs(a[1][1]) + std::abs(a[2][2]);
  // cyclic Jacobi: zero each off-diagonal entry in turn until they are negligible
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = std::abs(a[0][1]) + std::abs(a[0][2]) + std::abs(a[1][2]);
    if (off <= 1e-15 * scale) break;
    for (int p = 0; p < 2; ++p) {
      for (int q = p + 1; q < 3; ++q) {
        if (std::abs(a[p][q]) <= 1e-300) continue;
        const double theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
        const double t = std::copysign(1.0, theta) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J
          const double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - s * akq;
          a[k][q] = s * akp + c * akq;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A
          const double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - s * aqk;
          a[q][k] = s * apk + c * aqk;
        }
        for (int k = 0; k < 3; ++k) {  // V <- V J
          const double vkp = v[k][p], vkq = v[k][q];
          v[k][p] = c * vkp - s * vkq;
          v[k][q] = s * vkp + c * vkq;
        }
      }
    }
  }
  glm::dmat3 r;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) r[col][row] = v[row][col];
  if (glm::dot(glm::cross(r[0], r[1]), r[2]) < 0.0) r[2] = -r[2];  // proper rotation
  principal_out = glm::dvec3(a[0][0], a[1][1], a[2][2]);
  rotation_out = glm::normalize(glm::quat_cast(r));
}

}  // namespace graspsim::sim
