#pragma once
// Private: the two halves of intersect(), so that the BVH computes the hit point only for the
// hits a query returns, and the edge-function filter they start from, so that the BVH can rule
// out a leaf's faces in one pass (intersect.cpp).
#include <snell/core/mesh.hpp>
#include <snell/core/ray.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

namespace snell::detail {

/// The floating-point filter of the edge function P(a, b) = d · ((a − o) × (b − o)), the sign
/// test every certified ray–triangle decision starts from: from the rounded differences
/// A = fl(a − o), B = fl(b − o), |edge_value − P| <= edge_bound. (The value's rounding error is
/// at most 8u Σ|terms| and Σ|terms| <= 2 ‖A‖∞ ‖B‖∞ ‖d‖₁; the bound is the cheaper
/// 16u ‖A‖∞ ‖B‖∞ ‖d‖₁, plus 2^-1000 for roundings that underflowed.)
[[gnu::always_inline]] inline double edge_value(const Vec3d& d, const Vec3d& A, const Vec3d& B) {
  return d.x * (A.y * B.z - A.z * B.y) + d.y * (A.z * B.x - A.x * B.z) +
         d.z * (A.x * B.y - A.y * B.x);
}
[[gnu::always_inline]] inline double edge_bound(double A_max, double B_max, double d1) {
  return 16 * 0x1p-53 * A_max * B_max * d1 + 0x1p-1000;
}
[[gnu::always_inline]] inline double max_norm(const Vec3d& v) {
  return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
}

/// Bit i is set unless the ray certainly crosses no point of face i (faces[i].v: its corners'
/// indices; count <= 32): cleared when the filters of two of its edge functions certify opposite
/// signs, where intersect_without_point finds no crossing either. Branch-free, so that a leaf's
/// faces are ruled out without the mispredicted branches of one test after another.
template <class FaceRef>
[[gnu::always_inline]] inline std::uint32_t faces_maybe_crossed(const Ray& ray, const Vec3d* vertices,
                                                                const FaceRef* faces,
                                                                std::uint32_t count) {
  const Vec3d &o = ray.origin, &d = ray.direction;
  const double d1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  std::uint32_t mask = 0;
  for (std::uint32_t i = 0; i < count; ++i) {
    const auto& F = faces[i].v;
    const Vec3d A = vertices[F[0]] - o, B = vertices[F[1]] - o, C = vertices[F[2]] - o;
    const double A_max = max_norm(A), B_max = max_norm(B), C_max = max_norm(C);
    const double p_ab = edge_value(d, A, B), e_ab = edge_bound(A_max, B_max, d1);
    const double p_bc = edge_value(d, B, C), e_bc = edge_bound(B_max, C_max, d1);
    const double p_ca = edge_value(d, C, A), e_ca = edge_bound(C_max, A_max, d1);
    const bool positive = (p_ab > e_ab) | (p_bc > e_bc) | (p_ca > e_ca);
    const bool negative = (p_ab < -e_ab) | (p_bc < -e_bc) | (p_ca < -e_ca);
    mask |= static_cast<std::uint32_t>(!(positive & negative)) << i;
  }
  return mask;
}

/// intersect() without the point: face, t, t_error, entering (point left at zero).
std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face);
/// The same, given the face's corner indices (mesh.faces[face], which the Bvh keeps a copy of).
std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face, const TriangleMesh::Face& F);
/// Fills hit.point, hit.point_error and hit.plane_error.
void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit);
/// The same, given the face's corner indices (mesh.faces[hit.face]).
void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit, const TriangleMesh::Face& F);

}  // namespace snell::detail
