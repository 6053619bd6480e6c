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

/// Two doubles, one face per lane (GCC vector extensions: an SSE2 register on baseline x86-64).
using Double2 = double __attribute__((vector_size(16)));
using Mask2 = std::int64_t __attribute__((vector_size(16)));
/// edge_value for two faces at once: each lane computes exactly the scalar function's operations
/// in their order, so that the filter's bound holds lane by lane.
[[gnu::always_inline]] inline Double2 edge_value(const Vec3d& d, const Double2 (&A)[3], const Double2 (&B)[3]) {
  return d.x * (A[1] * B[2] - A[2] * B[1]) + d.y * (A[2] * B[0] - A[0] * B[2]) +
         d.z * (A[0] * B[1] - A[1] * B[0]);
}

/// An upper bound on edge_bound(A_max, B_max, d1) for every edge of a mesh whose vertices lie
/// within vertex_radius (in max norm) of centre, for this ray: edge_bound(R, R, d1) with
/// R >= max_norm(fl(v − o)) for every vertex v (edge_bound's rounding is monotone in its
/// arguments). |fl(v − o)| <= (|v − centre| + |o − centre|)(1 + u) coordinate by coordinate, and
/// |o − centre| <= |fl(o − centre)| (1 + 2u); the factor 1 + 2^-50 covers these and R's own two
/// roundings. A bound for the whole mesh rather than one per edge: as tight where the faces are
/// small beside their distance from o (A_max and B_max then both about R), and where they are
/// not (a face next to a spawned ray's origin) the test below certifies fewer misses, never a
/// wrong one. Infinite when R² overflows: then nothing is ruled out.
[[gnu::always_inline]] inline double screening_bound(const Ray& ray, const Vec3d& centre, double vertex_radius) {
  const Vec3d& o = ray.origin;
  const double o_max = std::max({std::fabs(o.x - centre.x), std::fabs(o.y - centre.y), std::fabs(o.z - centre.z)});
  const double R = (vertex_radius + o_max) * (1 + 0x1p-50);
  return edge_bound(R, R, std::fabs(ray.direction.x) + std::fabs(ray.direction.y) + std::fabs(ray.direction.z));
}

/// A leaf's faces' edge values as the screening computed them, lane i for face i (at most 16
/// faces): edge_value of fl(a − o) and fl(b − o) for ab, and likewise bc and ca, each within
/// `bound` (screening_bound, at least every edge's own filter bound) of the exact value.
struct alignas(32) ScreenedEdges {
  double ab[16], bc[16], ca[16];
  double bound;
};

/// Bit i is set unless the ray certainly crosses no point of face i (faces[i].v: its corners'
/// indices; count <= 16): cleared when two of its edge functions' values certify opposite signs
/// against bound (screening_bound: at least every edge's own filter bound), where
/// intersect_without_point finds no crossing either. The values go to `edges`, for the
/// certified test of the faces kept. Branch-free, so that a leaf's faces are ruled out without
/// the mispredicted branches of one test after another, and two faces at a time: 8 % fewer
/// instructions in first_hits than one at a time (cachegrind, icosphere 5), half the time in a
/// loop over cached faces (11 against 22 ns a face). Four at a time is the Bvh's x86-64-v3 copy
/// (faces_maybe_crossed_avx2 in bvh_traversal.inc, with the corners loaded 16 bytes at a time);
/// as 256-bit vector extensions here it was slower, on SSE2, where GCC splits them badly, and in
/// an AVX2 build too (76 against 60 ns for six faces: the corners' element-by-element loads, not
/// the arithmetic, bound it).
template <class FaceRef>
[[gnu::always_inline]] inline std::uint32_t faces_maybe_crossed(const Ray& ray, double bound, const Vec3d* vertices,
                                                                const FaceRef* faces, std::uint32_t count,
                                                                ScreenedEdges& edges) {
  const Vec3d &o = ray.origin, &d = ray.direction;
  const Double2 e = {bound, bound};
  edges.bound = bound;
  std::uint32_t mask = 0;
  for (std::uint32_t i = 0; i < count; i += 2) {
    // Lanes past the end repeat the last face; their bits are cleared below.
    const auto& F0 = faces[i].v;
    const auto& F1 = faces[std::min(i + 1, count - 1)].v;
    Double2 X[3][3];  // [corner][axis]: corner − o
    for (std::size_t c = 0; c < 3; ++c)
      for (std::size_t k = 0; k < 3; ++k)
        X[c][k] = Double2{vertices[F0[c]][k], vertices[F1[c]][k]} - o[k];
    const Double2 p_ab = edge_value(d, X[0], X[1]), p_bc = edge_value(d, X[1], X[2]), p_ca = edge_value(d, X[2], X[0]);
    __builtin_memcpy(&edges.ab[i], &p_ab, sizeof p_ab);
    __builtin_memcpy(&edges.bc[i], &p_bc, sizeof p_bc);
    __builtin_memcpy(&edges.ca[i], &p_ca, sizeof p_ca);
    const Mask2 positive = (p_ab > e) | (p_bc > e) | (p_ca > e);
    const Mask2 negative = (p_ab < -e) | (p_bc < -e) | (p_ca < -e);
    const Mask2 maybe = ~(positive & negative);  // -1 where the face may be crossed
    mask |= static_cast<std::uint32_t>((maybe[0] & 1) | (maybe[1] & 2)) << i;
  }
  return mask & ((1u << count) - 1);
}

/// intersect() without the point: face, t, t_error, entering (point left at zero).
std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face);
/// The same, given the face's corner indices (mesh.faces[face], which the Bvh keeps a copy of),
/// and, from the Bvh's screening, the face's edge values (lane `lane` of `screened`): where all
/// three certify one sign against their bound, the test starts from that sign instead of
/// evaluating the edges again (the same answer: a certified sign is the exact, non-zero sign).
std::optional<Hit> intersect_without_point(const Ray& ray, const TriangleMesh& mesh,
                                           std::uint32_t face, const TriangleMesh::Face& F,
                                           const ScreenedEdges* screened = nullptr, std::uint32_t lane = 0);
/// Fills hit.point, hit.point_error and hit.plane_error.
void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit);
/// The same, given the face's corner indices (mesh.faces[hit.face]).
void complete_point(const Ray& ray, const TriangleMesh& mesh, Hit& hit, const TriangleMesh::Face& F);

}  // namespace snell::detail
