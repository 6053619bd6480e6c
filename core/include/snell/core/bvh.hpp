#pragma once
// snell/core/bvh.hpp — a bounding-volume hierarchy over a triangle mesh, for certified queries.
//
//   snell::Bvh bvh(snell::icosphere(5));                 // takes the mesh (moved or copied)
//   if (auto hit = bvh.first_hit({origin, direction})) use(hit->face, hit->t);
//
// Build: binned surface-area heuristic (16 bins on centroids), subtrees built in parallel with
// TBB, then the binary tree collapsed into a 4-wide one (each node holds the boxes of up to four
// children, the largest interior child replaced by its two until there are four). Boxes are
// stored in float relative to an anchor (the centre of the mesh's box), rounded outward, so they
// contain their faces exactly and stay tight however far the mesh lies from the origin.
// Traversal: SSE2 slab tests in double, four boxes per node, the ray's origin bracketed against
// the anchor's rounding and each interval widened by 2γ3 (Ize 2013), so a box is never skipped
// because of rounding: the tree only prunes, and every decision about a face — crossed or not,
// which crossing is nearer — is the exact one of intersect.hpp. Children are visited near to
// far, and a box entered beyond the current hit's upper bound (t + t_error) is dropped. Memory:
// 128 bytes per node (about 0.21 nodes per face), 4 bytes per face for the face order, plus the
// mesh itself (12 bytes per face, 24 per vertex): about 55 bytes per face for a closed mesh
// (measured in intersect_bench).
//
// Bad input throws snell::InvalidInput: a face index out of range or a non-finite vertex when
// building (naming the face or vertex), a non-finite or zero direction, a non-finite origin or
// t_min > t_max when querying.
#include <snell/core/error.hpp>
#include <snell/core/intersect.hpp>
#include <snell/core/mesh.hpp>
#include <snell/core/ray.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace snell {

struct BvhOptions {
  int max_leaf_size = 4;          ///< faces per leaf at most (SAH may stop earlier)
  int parallel_threshold = 4096;  ///< subtrees with more faces than this are built in parallel
};

class Bvh {
 public:
  explicit Bvh(TriangleMesh mesh, const BvhOptions& options = {});

  const TriangleMesh& mesh() const { return mesh_; }

  /// The nearest crossing in (t_min, t_max], if any.
  std::optional<Hit> first_hit(const Ray& ray) const;
  /// Whether there is any crossing in (t_min, t_max] (occlusion); stops at the first found.
  bool any_hit(const Ray& ray) const;
  /// Every crossing in (t_min, t_max], in exact order of t (ties by face index).
  std::vector<Hit> all_crossings(const Ray& ray) const;

  std::size_t node_count() const { return nodes_.size(); }
  /// Empty if every box contains its faces and children exactly; else what is wrong (tests).
  std::string check_bounds() const;
  /// Bytes held: nodes, face order, and the mesh's arrays.
  std::size_t memory_bytes() const;

 private:
  // A node of the 4-wide tree: the boxes of up to four children as a structure of arrays, so
  // that SIMD tests them together. Coordinates are floats relative to anchor_, rounded outward:
  // anchor_ + box contains the child's faces exactly. An empty slot has lo = +inf, hi = -inf,
  // which every ray misses.
  struct alignas(64) Node {
    float box[2][3][4];       ///< [lo, hi][axis][child], minus anchor_
    std::uint32_t first[4];   ///< leaf: index into order_; interior: index of the child node
    std::uint32_t count[4];   ///< leaf: number of faces (> 0); interior or empty slot: 0
  };
  static_assert(sizeof(Node) == 128);

  template <class Visit>
  void traverse(const Ray& ray, double& t_bound, Visit&& visit) const;

  TriangleMesh mesh_;
  Vec3d anchor_{0, 0, 0};  ///< the centre of the mesh's box, rounded: the origin of the node boxes
  std::vector<Node> nodes_;
  std::vector<std::uint32_t> order_;
};

}  // namespace snell
