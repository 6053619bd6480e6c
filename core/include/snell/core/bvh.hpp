#pragma once
// snell/core/bvh.hpp — a bounding-volume hierarchy over a triangle mesh, for certified queries.
//
//   snell::Bvh bvh(snell::icosphere(5));                 // takes the mesh (moved or copied)
//   if (auto hit = bvh.first_hit({origin, direction})) use(hit->face, hit->t);
//
// Build: binned surface-area heuristic (up to 16 bins on centroids, along the axis of largest
// extent), 4-wide nodes made directly as the splits are made (a node's range split in two, then
// the child of largest area that SAH splits replaced by its two halves until there are four),
// subtrees built in parallel with TBB. Boxes are stored in float relative to an anchor (the
// centre of the vertices' box), rounded outward, so they contain their faces exactly and stay
// tight however far the mesh lies from the origin.
// Traversal: slab tests in double, four boxes per node (SSE2; one AVX2 vector in the loop compiled
// for x86-64-v3, chosen at run time where the CPU has it), the ray's origin bracketed against the
// anchor's rounding and each interval widened by 2γ3 (Ize 2013), so a box is never skipped because
// of rounding: the tree only prunes, and every decision about a face — crossed or not, which
// crossing is nearer — is the exact one of intersect.hpp. Children are visited near to far, pushed
// without branches (8-byte stack entries, a node's four sorted in one vector by their entry
// distances' keys and stored together), and a box entered beyond the current hit's upper bound
// (t + t_error) is dropped. A leaf's faces are copied in leaf order (corner indices and face index,
// 16 bytes), so that a leaf loads its vertices directly rather than through a face order and the
// mesh's face array, and it issues all its vertex loads before its first test; its faces are then
// screened in one branch-free pass by the certified test's own edge filter, against one bound for
// the ray and the whole mesh (a face two of whose edge signs it certifies opposite is skipped).
// The traversal is bound by memory latency on large meshes, so first_hits interleaves up to eight
// rays (a traversal step of each in turn, each step prefetching what its ray needs next), and
// first_hit is that loop for one ray; the nodes and leaf copies are in memory advised for 2 MB
// pages (fewer TLB misses on large meshes).
// Memory: 128 bytes per node (about 0.11 nodes per face, leaves of up to 6 faces), 16 bytes per
// face for the leaf copies, plus the mesh itself (12 bytes per face, 24 per vertex): about 54
// bytes per face for a closed mesh (measured in intersect_bench).
//
// Bad input throws snell::InvalidInput: a face index out of range or a non-finite vertex when
// building (naming the face or vertex), a max_leaf_size outside 1..15 or more than 2^28 faces
// (the traversal's 32-bit references); a non-finite or zero direction, a non-finite origin or
// t_min > t_max when querying.
#include <snell/core/error.hpp>
#include <snell/core/intersect.hpp>
#include <snell/core/mesh.hpp>
#include <snell/core/ray.hpp>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace snell {

struct BvhOptions {
  int max_leaf_size = 6;          ///< faces per leaf at most, 1 to 15 (SAH may stop earlier)
  int parallel_threshold = 4096;  ///< subtrees with more faces than this are built in parallel
  /// Where the CPU has AVX2 (x86-64-v3), traverse with the loop compiled for it; false: the
  /// baseline x86-64 loop everywhere. Both give bit-identical answers (tests compare them).
  bool allow_avx2 = true;
};

class Bvh {
 public:
  explicit Bvh(TriangleMesh mesh, const BvhOptions& options = {});

  const TriangleMesh& mesh() const { return mesh_; }

  /// The nearest crossing in (t_min, t_max], if any.
  std::optional<Hit> first_hit(const Ray& ray) const;
  /// first_hit for every ray: hits[i] for rays[i] (the sizes must match), the same answers, with
  /// several rays traversed at once so that their memory loads overlap (faster for many rays).
  /// Every ray is checked first: an invalid one throws, naming its index, and nothing is written.
  void first_hits(std::span<const Ray> rays, std::span<std::optional<Hit>> hits) const;
  /// Whether there is any crossing in (t_min, t_max] (occlusion); stops at the first found.
  bool any_hit(const Ray& ray) const;
  /// Every crossing in (t_min, t_max], in exact order of t (ties by face index).
  std::vector<Hit> all_crossings(const Ray& ray) const;

  std::size_t node_count() const { return node_count_; }
  /// The instruction set the queries' traversal runs with: "x86-64-v3" or "baseline".
  const char* traversal_isa() const { return use_avx2_ ? "x86-64-v3" : "baseline"; }
  /// Empty if every box contains its faces and children exactly; else what is wrong (tests).
  std::string check_bounds() const;
  /// Bytes held: nodes, face order, and the mesh's arrays.
  std::size_t memory_bytes() const;

 private:
  // A node of the 4-wide tree: the boxes of up to four children as a structure of arrays, so
  // that SIMD tests them together. Coordinates are floats relative to anchor_, rounded outward:
  // anchor_ + box contains the child's faces exactly. An empty slot has lo = +inf, hi = -inf,
  // which every ray misses.
  // The children are named by the traversal's references (bvh.cpp's Entry), stored ready to
  // push: a child node's byte offset in storage_ (its index · 128), or a leaf's first face
  // copy's byte offset (a multiple of 16) with the leaf's face count, 1 to 15, in its low four
  // bits; an empty slot's is 0 (node 0, the root, is nobody's child). 16 bytes of the 128 are
  // spare.
  struct alignas(64) Node {
    float box[2][3][4];       ///< [lo, hi][axis][child], minus anchor_
    std::uint32_t ref[4];     ///< the children's references, above
  };
  static_assert(sizeof(Node) == 128);

  // A face as the leaves hold it, in leaf order: its corners' indices, copied from the mesh, so
  // that a leaf reaches its vertices with one dependent load less, and its index in the mesh.
  struct alignas(16) LeafFace {
    TriangleMesh::Face v;
    std::uint32_t face;
  };
  static_assert(sizeof(LeafFace) == 16);
  /// Face copies in a Node's 128 bytes (storage_ holds them past the nodes).
  static constexpr std::size_t kCopiesPerNode = sizeof(Node) / sizeof(LeafFace);
  static_assert(sizeof(Node) % sizeof(LeafFace) == 0 && alignof(Node) % alignof(LeafFace) == 0);

  template <class Visit>
  void traverse(const Ray& ray, Visit&& visit) const;
  template <std::size_t kLanes>
  void trace_first_hits(std::span<const Ray> rays, std::span<std::optional<Hit>> hits) const;

  TriangleMesh mesh_;
  Vec3d anchor_{0, 0, 0};  ///< the centre of the vertices' box, rounded: the origin of the node boxes
  double vertex_radius_ = 0;  ///< >= every vertex's distance from anchor_ in max norm
  // The nodes, then the leaves' face copies (eight in each Node's 128 bytes past the last
  // node), in one array: a traversal's reference to either is a byte offset from one base.
  std::vector<Node> storage_;
  std::size_t node_count_ = 0;
  const LeafFace* leaf_faces() const;  ///< the first face copy, past the nodes (null: no faces)
  bool use_avx2_ = false;  ///< BvhOptions::allow_avx2 and the CPU has x86-64-v3
};

}  // namespace snell
