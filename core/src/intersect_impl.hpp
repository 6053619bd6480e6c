#pragma once
// Private: the two halves of intersect(), so that the BVH computes the hit point only for the
// hits a query returns (intersect.cpp).
#include <snell/core/mesh.hpp>
#include <snell/core/ray.hpp>

#include <optional>

namespace snell::detail {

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
