#pragma once
// snell/core/mesh.hpp — a triangle mesh as flat arrays, the form the tracer consumes. It lives in
// core (not geometry) because the tracer and the BVH consume it; geometry makes and checks meshes.
//
// A TriangleMesh is a plain value: vertex positions and faces of three vertex indices. Vertices are
// shared between faces (an index, not a copy), so connectivity (edges, boundary, orientation) is
// well defined. Orientation convention: a face (a, b, c) has the normal (b - a) × (c - a), i.e. it
// is counter-clockwise seen from the side its normal points to; a closed mesh that bounds a solid
// is "outward oriented" when every normal points out of the solid. No invariant is enforced on
// construction; check_mesh() (mesh_check.hpp) says what a given mesh is.
//
// Shading normals (optional): a faceted mesh is within its tolerance of the true surface in
// position, but its face normals tilt by up to ~√(2·tolerance/R), and a lens turns that tilt into
// ray-angle error. corner_normals holds the true surface's normal at each face corner, so that the
// tracer refracts at the normal interpolated across the face (docs/MESHES.md, "Shading normals").
// Where the hit is and which face is hit stay decided by the flat faces, exactly.
#include <snell/core/vec3.hpp>

#include <array>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace snell {

struct TriangleMesh {
  using Face = std::array<std::uint32_t, 3>;

  std::vector<Vec3d> vertices;
  std::vector<Face> faces;  ///< indices into vertices, counter-clockwise seen from outside
  /// Empty (flat faces), or 3 per face: corner k of face f at [3 f + k], outward (on the side of
  /// the face normal), any non-zero length. Per corner, not per vertex, so that a crease (a lens's
  /// rim) keeps a normal on each side.
  std::vector<Vec3d> corner_normals{};
};

/// A one-line summary: "TriangleMesh{V=42, F=80}" (not the arrays: meshes can be large).
std::ostream& operator<<(std::ostream& os, const TriangleMesh& m);

/// What makes the arrays unusable, or an empty string: the first vertex with a non-finite
/// coordinate ("vertex 3 has a non-finite coordinate (nan, 0, 1)"), else the first face index out
/// of range ("face 7 refers to vertex 99 but there are 40 vertices"), else a corner_normals array of
/// the wrong size, or a corner normal that is not finite, is zero, or points into the face's back
/// side ("face 5 corner 2: normal (0, 0, -1) points behind the face (normal (0, 0, 2))"). Says
/// nothing of topology.
std::string mesh_array_problem(const TriangleMesh& m);

/// Throws snell::InvalidInput("<who>: <problem>") when mesh_array_problem() finds one.
void validate_mesh_arrays(const TriangleMesh& m, const std::string& who);

}  // namespace snell
