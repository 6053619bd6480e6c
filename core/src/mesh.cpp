#include <snell/core/mesh.hpp>

#include <snell/core/error.hpp>

#include <cmath>
#include <ostream>
#include <sstream>

namespace snell {

std::ostream& operator<<(std::ostream& os, const TriangleMesh& m) {
  return os << "TriangleMesh{V=" << m.vertices.size() << ", F=" << m.faces.size() << '}';
}

std::string mesh_array_problem(const TriangleMesh& m) {
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Vec3d& v = m.vertices[i];
    if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) {
      std::ostringstream msg;
      msg << "vertex " << i << " has a non-finite coordinate " << v;
      return msg.str();
    }
  }
  const std::size_t nv = m.vertices.size();
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (const std::uint32_t v : m.faces[f])
      if (v >= nv)
        return "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
               " but there are " + std::to_string(nv) + " vertices";
  if (m.corner_normals.empty()) return {};
  if (m.corner_normals.size() != 3 * m.faces.size())
    return std::to_string(m.corner_normals.size()) + " corner normals for " +
           std::to_string(m.faces.size()) + " faces (3 per face, or none)";
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& [a, b, c] = m.faces[f];
    const Vec3d face_normal = cross(m.vertices[b] - m.vertices[a], m.vertices[c] - m.vertices[a]);
    for (int k = 0; k < 3; ++k) {
      const Vec3d& n = m.corner_normals[3 * f + static_cast<std::size_t>(k)];
      const bool finite = std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z);
      const char* what = !finite ? "is not finite"
                         : (n.x == 0 && n.y == 0 && n.z == 0) ? "is zero"
                         : !(dot(n, face_normal) > 0) && face_normal != Vec3d{} ? "points behind the face"
                                                       : nullptr;
      if (what) {
        std::ostringstream msg;
        msg << "face " << f << " corner " << k << ": normal " << n << " " << what << " (normal "
            << face_normal << ")";
        return msg.str();
      }
    }
  }
  return {};
}

void validate_mesh_arrays(const TriangleMesh& m, const std::string& who) {
  if (std::string problem = mesh_array_problem(m); !problem.empty())
    throw InvalidInput(who + ": " + problem);
}

}  // namespace snell
