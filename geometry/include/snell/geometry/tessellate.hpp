#pragma once
// snell/geometry/tessellate.hpp — a mesh of an analytic solid, at a stated tolerance.
//
// tessellate(solid, tolerance) returns a closed, manifold, outward-oriented triangle mesh, in
// world coordinates, whose every point lies within `tolerance` (mm) of the solid's true surface
// and whose vertices lie on it (to rounding): curved surfaces are sampled finely enough that the
// chord error (the sagitta of each edge and of each triangle's centre) is at most tolerance, and
// no finer, so a mesh has no more triangles than the accuracy asked for. Flat faces (box sides,
// caps, slab faces) use as few triangles as their outline allows; where a curved surface meets
// a flat one the two share their boundary vertices, so the mesh is watertight.
//
// A slab is unbounded: it is cut to a square of half-width slab_half_width around its local
// origin (for drawing; the tracer never needs a slab's mesh).
//
// Bad input — tolerance not finite and positive, or so small that the mesh would exceed
// max_faces — throws snell::InvalidInput naming the argument and the face count it would need.
#include <snell/core/mesh.hpp>
#include <snell/core/solid.hpp>

#include <cstddef>

namespace snell {

struct TessellationOptions {
  double tolerance = 1e-3;          ///< mm, max distance of the mesh from the true surface
  double slab_half_width = 100;     ///< mm
  std::size_t max_faces = 20'000'000;
  /// Also give every face corner the true surface's normal there (TriangleMesh::corner_normals;
  /// flat faces: their own normal), so that the tracer refracts as at the smooth surface. Curved
  /// surfaces then need far fewer triangles for a given ray-angle accuracy (docs/MESHES.md).
  bool shading_normals = false;
};

TriangleMesh tessellate(const AnalyticSolid& solid, const TessellationOptions& options = {});

}  // namespace snell
