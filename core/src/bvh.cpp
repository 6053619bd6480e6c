#include <snell/core/bvh.hpp>
#include <snell/core/error.hpp>

#include "expansion.hpp"
#include "intersect_impl.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <tbb/parallel_reduce.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
// The queries' loops are compiled a second time for x86-64-v3 (AVX2) where GCC targets x86-64
// (bvh_traversal.inc); Clang and other targets have the baseline loops only.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
#define SNELL_BVH_HAS_V3 1
#include <immintrin.h>
#else
#define SNELL_BVH_HAS_V3 0
#endif
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <algorithm>
#include <bit>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace snell {
namespace {

constexpr double u = 0x1p-53;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
constexpr double gamma3 = 3 * u / (1 - 3 * u);
constexpr int kBins = 16;
// Beyond this many binary splits a range is split at its median, not by SAH, until it fits a
// leaf: at most 29 more (a count below 2^32 halved down to 15 or fewer).
constexpr int kMaxDepth = 96;
constexpr int kMaxMedianDepth = 29;
// Faces a leaf may hold: the counts a traversal stack entry's reference holds in its low four
// bits (Entry, below).
constexpr int kMaxLeafSize = 15;
// How many faces a reference's leaf has (0: a node), from those four bits: the build, check_bounds
// and the traversal read them through this.
[[gnu::always_inline]] inline std::uint32_t ref_count(std::uint32_t ref) { return ref & 15; }
// The traversal's references are 32-bit byte offsets into the nodes and leaf face copies.
constexpr std::size_t kMaxStorageBytes = (std::size_t{1} << 32) - 128, kMaxFaces = std::size_t{1} << 28;
constexpr std::uint32_t kParallelBoundsThreshold = 1u << 16;

// Four floats, x, y, z and a fourth lane the build carries along but never reads: the boxes and
// centroids of the build are one vector each, so that growing a box is one min and one max
// (GCC vector extensions, SSE on x86; the scalar min/max per coordinate were a fifth of the build).
using F4 = float __attribute__((vector_size(16)));
using I4 = std::int32_t __attribute__((vector_size(16)));
// a < b ? a : b lane by lane, which is SSE's minps exactly (the second operand where either is NaN).
[[gnu::always_inline]] inline F4 min4(F4 a, F4 b) { return a < b ? a : b; }
[[gnu::always_inline]] inline F4 max4(F4 a, F4 b) { return a > b ? a : b; }

// A box during the build: float coordinates relative to the anchor, each rounded outward from
// the exact vertex − anchor (round_down, round_up below), so that anchor + box contains its faces
// exactly; the 4-wide nodes' boxes are these floats unchanged. Empty: lo = +inf, hi = -inf.
struct Box {
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  F4 lo = {kInf, kInf, kInf, kInf}, hi = {-kInf, -kInf, -kInf, -kInf};
  void grow(F4 l, F4 h) { lo = min4(l, lo), hi = max4(h, hi); }
  void grow(const Box& b) { grow(b.lo, b.hi); }  // lane by lane: an empty b is a no-op
  double half_area() const {  // in double: the SAH compares sums of these
    const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
    return x < 0 ? 0.0 : x * y + y * z + z * x;
  }
};

// Asks the kernel to back a vector's storage with 2 MB pages, before its elements are written
// (pages already touched stay 4 KB). The traversal reads nodes and leaf copies at random, and
// icosphere 8's (40 MB) are far beyond the 8 MB that the TLB maps in 4 KB pages: advised,
// first_hits there ran 4–17 % faster (bvh_profile, alternating rounds). The vertices, copied
// into advised storage too, gained nothing measurable (their loads are prefetched a round
// ahead), so the mesh is left as it is. A hint: where it is refused or the system has no
// transparent huge pages, nothing changes. Only the 2 MB-aligned interior is advised.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  const auto begin = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + n * sizeof(T)) & ~(kHuge - 1);
  if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#endif
}

// Float bounds that certainly contain x, lane by lane: the nearest float, then one float ulp
// outward. Always stepping (rather than comparing the float with x first) costs a ulp of slack
// but no branch, and does not depend on (double)(float)x being evaluated as written: GCC 12 at -O3
// has been seen to drop that rounding when vectorising (here the rounding is one explicit vector
// conversion). The step (at least half a float ulp of x beyond the nearest float) also covers the
// rounding of x itself when x is a double difference (u |x|, 2^29 times smaller):
// round_down(fl(v - c)) <= v - c exactly. The step is taken on the float's bits (the next float
// toward -inf or +inf; from ±0 the smallest subnormal; ±inf, for an x beyond FLT_MAX, steps to
// ±FLT_MAX inward only where that is still outward of x): std::nextafter, a call into libm, had
// about a quarter of the collapse's perf samples, and the scalar steps' branches a tenth of the
// build.
using D4 = double __attribute__((vector_size(32)));
F4 step_down(F4 f) {
  constexpr F4 kMinusInf = {-Box::kInf, -Box::kInf, -Box::kInf, -Box::kInf};
  constexpr I4 kMinusDenormMin = {std::bit_cast<std::int32_t>(-std::numeric_limits<float>::denorm_min()),
                                  std::bit_cast<std::int32_t>(-std::numeric_limits<float>::denorm_min()),
                                  std::bit_cast<std::int32_t>(-std::numeric_limits<float>::denorm_min()),
                                  std::bit_cast<std::int32_t>(-std::numeric_limits<float>::denorm_min())};
  // A comparison is -1 where true: bits - 1 above zero (+inf - 1 bit = FLT_MAX), bits + 1 below
  // (the magnitude grows), -inf unchanged, ±0 to the smallest negative subnormal.
  const I4 stepped = I4(f) + (f > 0) - ((f < 0) & (f != kMinusInf));
  return F4(f == 0 ? kMinusDenormMin : stepped);
}
[[gnu::always_inline]] inline F4 round_down(const D4& x) { return step_down(__builtin_convertvector(x, F4)); }
[[gnu::always_inline]] inline F4 round_up(const D4& x) { return -step_down(__builtin_convertvector(-x, F4)); }

// Throws InvalidInput naming fn (and the ray's index in a batch, when index >= 0) and what is
// wrong with a ray that check_ray found bad: out of line, so that the check inlines.
[[gnu::noinline, gnu::cold]] void throw_bad_ray(const Ray& ray, const char* fn, std::ptrdiff_t index) {
  const auto finite = [](const Vec3d& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  };
  std::ostringstream msg;
  if (!finite(ray.origin)) msg << "origin " << ray.origin << " is not finite";
  else if (!finite(ray.direction)) msg << "direction " << ray.direction << " is not finite";
  else if (ray.direction == Vec3d{0, 0, 0}) msg << "direction is the zero vector";
  else msg << "t_min " << ray.t_min << " > t_max " << ray.t_max;
  const std::string which = index >= 0 ? "ray " + std::to_string(index) + ": " : "ray ";
  throw InvalidInput(std::string("Bvh::") + fn + ": " + which + msg.str());
}

// A ray is bad unless its origin and direction are finite, the direction is not zero and
// t_min <= t_max (throw_bad_ray says which). Branch-free: x - x is 0 for a finite x and NaN for
// ±inf or NaN, so one sum is 0 exactly when all six coordinates are finite, and a sum of
// magnitudes is 0 only when each is (66 -> 20 instructions a ray in first_hits, against
// std::isfinite's compare-and-branch pairs in a function that also built the message).
[[gnu::always_inline]] inline void check_ray(const Ray& ray, const char* fn, std::ptrdiff_t index = -1) {
  const Vec3d &o = ray.origin, &d = ray.direction;
  const double finite_sum = ((o.x - o.x) + (o.y - o.y)) + ((o.z - o.z) + (d.x - d.x)) + ((d.y - d.y) + (d.z - d.z));
  const double d1 = std::fabs(d.x) + std::fabs(d.y) + std::fabs(d.z);
  if ((finite_sum == 0) & (d1 > 0) & (ray.t_min <= ray.t_max)) [[likely]] return;
  throw_bad_ray(ray, fn, index);
}

// A face being sorted into the tree: its box, the face's index in the box's fourth lane (32
// bytes, two aligned vector loads; float boxes halve the bytes the binning and partition passes
// stream through, against double ones).
struct Prim {
  Box box;  // lo[3] = 0; hi[3]: the face index's bits
  // Twice the centroid (the build bins and splits on it, and nothing needs the half). The
  // fourth lane is cleared first: a face index read as a float is a denormal, and an addition
  // with one can take a microcode assist.
  F4 centroid2() const {
    constexpr I4 kXyz = {-1, -1, -1, 0};
    return box.lo + F4(I4(box.hi) & kXyz);
  }
  std::uint32_t face() const { return std::bit_cast<std::uint32_t>(box.hi[3]); }
};
static_assert(std::is_trivially_destructible_v<Prim>);  // the build never destroys its Prims

// The tree is built 4-wide directly (Wald et al. 2008's collapse, done as the splits are made): a
// node starts with the two halves of its range's SAH split, then the child of largest area that
// SAH splits again is replaced by its two halves while the node has fewer than four children.
// No binary tree is made and collapsed afterwards: that pass was serial and, with its node
// array, a fifth of the build of a 1.3M-face mesh.
template <class NodeT>
struct Builder {
  // The faces being sorted into the tree, each with its box: partitioned in place, so that the
  // binning and partition passes read them in sequence (through an index array, the random
  // accesses to boxes and centroids took most of the build).
  Prim* prims;
  const BvhOptions& options;
  NodeT* nodes;  // room for the most a tree can have: a node has two children or more
  std::atomic<std::uint32_t> next_node{1};  // node 0 is the root

  // The bounds of a range's faces and of their centroids.
  struct Bounds {
    Box faces, centroids;
  };
  // Faces prims[begin, end) on their way to a leaf or a node.
  struct Range {
    std::uint32_t begin, end;
    int depth;           // in binary splits from the root
    bool known = false;  // bounds computed (or given by the parent's bins)
    bool leaf = false;   // decided: a leaf
    Bounds bounds;
    std::uint32_t count() const { return end - begin; }
  };

  // A leaf's reference while building: its first face's place in leaf order in 16-byte units
  // (the constructor adds the face copies' offset once the nodes are counted) and its count.
  static std::uint32_t leaf_ref(const Range& r) {
    if (r.count() < 1 || r.count() > static_cast<std::uint32_t>(kMaxLeafSize))  // split() never makes one
      throw std::logic_error("Bvh: internal error: a leaf of " + std::to_string(r.count()) + " faces");
    return r.begin << 4 | r.count();  // begin < 2^28 (kMaxFaces)
  }

  void compute_bounds(Range& r) const {
    if (r.known) return;
    // In parallel near the root, where the ranges are long and the recursion has not yet spread
    // over the threads.
    auto accumulate = [&](std::uint32_t b, std::uint32_t e, Bounds acc) {
      for (std::uint32_t i = b; i < e; ++i) {
        const F4 c = prims[i].centroid2();
        acc.faces.grow(prims[i].box);
        acc.centroids.grow(c, c);
      }
      return acc;
    };
    if (r.count() > kParallelBoundsThreshold) {
      r.bounds = tbb::parallel_reduce(
          tbb::blocked_range<std::uint32_t>(r.begin, r.end, kParallelBoundsThreshold / 4), Bounds{},
          [&](const tbb::blocked_range<std::uint32_t>& b, Bounds acc) {
            return accumulate(b.begin(), b.end(), acc);
          },
          [](Bounds a, const Bounds& b) {
            a.faces.grow(b.faces), a.centroids.grow(b.centroids);
            return a;
          });
    } else {
      r.bounds = accumulate(r.begin, r.end, Bounds{});
    }
    r.known = true;
  }

  // Decides range r: a leaf (r.leaf set; returns false) or a split into two, left and right
  // (returns true). Either way r's bounds are known after.
  bool split(Range& r, Range& left, Range& right) const {
    compute_bounds(r);
    const Box& bounds = r.bounds.faces;
    const Box& cbounds = r.bounds.centroids;  // of the doubled centroids
    const std::uint32_t begin = r.begin, end = r.end, count = r.count();
    auto make_leaf = [&] {
      r.leaf = true;
      return false;
    };
    if (count <= 2 || (r.depth >= kMaxDepth && count <= static_cast<std::uint32_t>(options.max_leaf_size)))
      return make_leaf();

    // The axis of largest centroid extent, binned SAH along it.
    const Vec3d extent{double(cbounds.hi[0]) - cbounds.lo[0], double(cbounds.hi[1]) - cbounds.lo[1],
                       double(cbounds.hi[2]) - cbounds.lo[2]};
    const std::size_t axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
    std::uint32_t mid = begin;
    Bounds split_bounds[2];  // of the two sides of a split at a bin boundary
    bool split_by_bins = false;
    if (extent[axis] > 0 && r.depth < kMaxDepth) {
      std::array<Box, kBins> bin_box, bin_cbox;
      std::array<std::uint32_t, kBins> bin_count{};
      // No more bins than faces: the sweep's cost grows with the bins, and most nodes are near
      // the leaves, where a few faces need no finer bins than that.
      const int bins = static_cast<int>(std::min<std::uint32_t>(kBins, count));
      // In float: any function of the centroid would do, so long as the partition below uses
      // the same one.
      const float scale = static_cast<float>(bins / extent[axis]), c_lo = cbounds.lo[axis];
      auto bin_of = [&](F4 c) {
        const int b = static_cast<int>((c[axis] - c_lo) * scale);
        return std::clamp(b, 0, bins - 1);
      };
      for (std::uint32_t i = begin; i < end; ++i) {
        const F4 c = prims[i].centroid2();
        const int b = bin_of(c);
        ++bin_count[b];
        bin_box[b].grow(prims[i].box);
        bin_cbox[b].grow(c, c);
      }
      // Sweep: cost of splitting after bin s = A_left N_left + A_right N_right (traversal cost
      // folded into the leaf comparison below).
      std::array<double, kBins> right_cost{};
      Box acc;
      std::uint32_t n = 0;
      for (int s = bins - 1; s > 0; --s) {
        acc.grow(bin_box[s]), n += bin_count[s];
        right_cost[s] = acc.half_area() * n;
      }
      acc = Box{}, n = 0;
      double best = std::numeric_limits<double>::infinity();
      int best_split = -1;
      for (int s = 1; s < bins; ++s) {
        acc.grow(bin_box[s - 1]), n += bin_count[s - 1];
        const double cost = acc.half_area() * n + right_cost[s];
        if (n > 0 && n < count && cost < best) best = cost, best_split = s;
      }
      // Leaf if splitting does not pay. Weights from callgrind instruction counts on
      // intersect_bench's rays: a face in a leaf costs about one box test now that a leaf's
      // faces are screened two at a time (1.5 when they were screened one by one; the certified
      // test runs about once per ray whatever the leaves), and a visit tests two child boxes; the
      // box weight is raised to 3 (from 2) because that keeps the tree small (0.11 4-wide nodes
      // per face with leaves of up to 6 faces, ~54 bytes per face in all). From 1.5 to 1.0: 37 %
      // fewer nodes, 8 bytes per face less, first_hits within 3 % (cachegrind: 3 % more
      // instructions, 5 % fewer mispredicted branches).
      constexpr double kBoxCost = 3, kTriangleCost = 1.0;
      const double leaf_cost = kTriangleCost * bounds.half_area() * count;
      if (best_split < 0 || (count <= static_cast<std::uint32_t>(options.max_leaf_size) &&
                             kTriangleCost * best + kBoxCost * bounds.half_area() >= leaf_cost)) {
        if (count <= static_cast<std::uint32_t>(options.max_leaf_size)) return make_leaf();
      }
      if (best_split > 0) {
        for (int b = 0; b < bins; ++b) {
          Bounds& side = b < best_split ? split_bounds[0] : split_bounds[1];
          side.faces.grow(bin_box[b]), side.centroids.grow(bin_cbox[b]);
        }
        mid = static_cast<std::uint32_t>(
            std::partition(prims + begin, prims + end,
                           [&](const Prim& p) { return bin_of(p.centroid2()) < best_split; }) -
            prims);
        split_by_bins = true;
      }
    }
    if (mid == begin || mid == end) {  // all centroids in one bin (or coincident), or deep: median split
      mid = begin + count / 2;
      split_by_bins = false;
      std::nth_element(prims + begin, prims + mid, prims + end,
                       [&](const Prim& a, const Prim& b) {
                         return a.centroid2()[axis] < b.centroid2()[axis];
                       });
    }
    left = Range{begin, mid, r.depth + 1, split_by_bins, false, split_bounds[0]};
    right = Range{mid, end, r.depth + 1, split_by_bins, false, split_bounds[1]};
    return true;
  }

  // Makes nodes[index] from the two halves of its range's split, and its subtrees.
  void build_node(std::uint32_t index, const Range& first, const Range& second) {
    std::array<Range, 4> child{first, second, first, first};
    std::size_t n = 2;
    const auto large = [&](const Range& r) { return r.count() > static_cast<std::uint32_t>(options.parallel_threshold); };
    if (large(first) && large(second)) {
      // Near the root both halves are split (each has a larger area than its own halves): in
      // parallel, as the binary build would split them.
      Range halves[2][2];
      bool split_done[2];
      tbb::parallel_invoke([&] { split_done[0] = split(child[0], halves[0][0], halves[0][1]); },
                           [&] { split_done[1] = split(child[1], halves[1][0], halves[1][1]); });
      for (std::size_t i = 0; i < 2; ++i)
        if (split_done[i]) child[i] = halves[i][0], child[n++] = halves[i][1];
    }
    while (n < 4) {  // the child of largest area not yet known to be a leaf, split
      std::size_t widest = n;
      double widest_area = -1;
      for (std::size_t i = 0; i < n; ++i) {
        if (child[i].leaf) continue;
        compute_bounds(child[i]);
        const double area = child[i].bounds.faces.half_area();
        if (area > widest_area) widest = i, widest_area = area;
      }
      if (widest == n) break;
      Range left, right;
      if (split(child[widest], left, right)) child[widest] = left, child[n++] = right;
    }
    // Each child: a leaf, or split (the last ones added were not tried yet) and built as a node;
    // the large ones in parallel.
    NodeT& node = nodes[index];
    for (std::size_t i = 0; i < 4; ++i) {
      node.ref[i] = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        node.box[0][k][i] = std::numeric_limits<float>::infinity();
        node.box[1][k][i] = -std::numeric_limits<float>::infinity();
      }
    }
    const auto build_child = [&](std::size_t i) {
      Range& c = child[i];
      Range left, right;
      if (!c.leaf && split(c, left, right)) {
        const std::uint32_t at = next_node.fetch_add(1);
        node.ref[i] = at << 7;  // wraps only past 2^25 nodes, which the constructor refuses
        build_node(at, left, right);
      } else {
        node.ref[i] = leaf_ref(c);
      }
      for (std::size_t k = 0; k < 3; ++k)
        node.box[0][k][i] = c.bounds.faces.lo[k], node.box[1][k][i] = c.bounds.faces.hi[k];
    };
    if (std::any_of(child.begin(), child.begin() + n, large)) {
      tbb::parallel_for(std::size_t{0}, n, build_child);
    } else {
      for (std::size_t i = 0; i < n; ++i) build_child(i);
    }
  }
};

}  // namespace

Bvh::Bvh(TriangleMesh mesh, const BvhOptions& options) : mesh_(std::move(mesh)) {
  validate_mesh_arrays(mesh_, "Bvh");
#if SNELL_BVH_HAS_V3
  __builtin_cpu_init();  // also when a Bvh is built before main, as a static's constructor
  use_avx2_ = options.allow_avx2 && __builtin_cpu_supports("x86-64-v3");
#endif
  if (options.max_leaf_size < 1 || options.max_leaf_size > kMaxLeafSize)
    throw InvalidInput("Bvh: BvhOptions::max_leaf_size is " + std::to_string(options.max_leaf_size) +
                       ", not in 1.." + std::to_string(kMaxLeafSize));
  const std::size_t nf = mesh_.faces.size();
  if (nf > kMaxFaces)
    throw InvalidInput("Bvh: " + std::to_string(nf) + " faces are more than a Bvh can index (" +
                       std::to_string(kMaxFaces) + ")");
  if (nf == 0) return;
  // The anchor: the centre of the vertices' box, in double (any value would be correct; near the
  // centre keeps the float boxes tight however far the mesh is from the origin: a float box at
  // 10^6 would be rounded by 0.06, more than an icosphere 6's triangles).
  using VertexBox = std::array<double, 6>;  // lo, then -hi: one min for all six
  const VertexBox vbox = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, mesh_.vertices.size(), 1 << 14),
      VertexBox{kInfinity, kInfinity, kInfinity, kInfinity, kInfinity, kInfinity},
      [&](const tbb::blocked_range<std::size_t>& r, VertexBox acc) {
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
          const Vec3d& v = mesh_.vertices[i];
          acc = {std::min(acc[0], v.x), std::min(acc[1], v.y), std::min(acc[2], v.z),
                 std::min(acc[3], -v.x), std::min(acc[4], -v.y), std::min(acc[5], -v.z)};
        }
        return acc;
      },
      [](VertexBox a, const VertexBox& b) {
        for (std::size_t k = 0; k < 6; ++k) a[k] = std::min(a[k], b[k]);
        return a;
      });
  for (std::size_t k = 0; k < 3; ++k) anchor_[k] = 0.5 * vbox[k] - 0.5 * vbox[k + 3];
  // How far the vertices lie from the anchor, in max norm, rounded up (the leaves' screening
  // bound, detail::screening_bound): each difference is rounded by at most u of it.
  for (std::size_t k = 0; k < 3; ++k) {
    const double above = -vbox[k + 3] - anchor_[k], below = anchor_[k] - vbox[k];  // hi − anchor, anchor − lo
    vertex_radius_ = std::max({vertex_radius_, above * (1 + 0x1p-50), below * (1 + 0x1p-50)});
  }
  // Allocated uninitialised and each face's entry constructed by the parallel loop that fills it:
  // a vector would construct them all first, on one thread, touching every page serially.
  struct Release {
    std::size_t n;
    void operator()(Prim* p) const { std::allocator<Prim>().deallocate(p, n); }
  };
  const std::unique_ptr<Prim[], Release> prim_storage(std::allocator<Prim>().allocate(nf), Release{nf});
  Prim* const prims = prim_storage.get();
  const D4 anchor = {anchor_.x, anchor_.y, anchor_.z, 0};
  tbb::parallel_for(std::size_t{0}, nf, [&](std::size_t f) {
    Box box;
    for (std::uint32_t vi : mesh_.faces[f]) {
      const Vec3d& v = mesh_.vertices[vi];
      const D4 x = D4{v.x, v.y, v.z, 0} - anchor;
      box.grow(round_down(x), round_up(x));
    }
    box.lo[3] = 0, box.hi[3] = std::bit_cast<float>(static_cast<std::uint32_t>(f));
    new (&prims[f]) Prim{box};  // Prim is trivially destructible: nothing to destroy
  });
  // Not value-initialised: the nf nodes allowed for are about nine times those used, and their
  // pages are touched only as nodes are made.
  const std::unique_ptr<Node[]> node_storage(new Node[nf]);
  Builder<Node> builder{prims, options, node_storage.get()};
  using Range = Builder<Node>::Range;
  Range root{0, static_cast<std::uint32_t>(nf), 0, false, false, {}}, left{}, right{};
  if (builder.split(root, left, right)) {
    builder.build_node(0, left, right);
  } else {  // the whole mesh in one leaf: a root with one slot
    Node& node = node_storage[0];
    for (std::size_t i = 0; i < 4; ++i) {
      node.ref[i] = 0;
      for (std::size_t k = 0; k < 3; ++k) {
        node.box[0][k][i] = i == 0 ? root.bounds.faces.lo[k] : std::numeric_limits<float>::infinity();
        node.box[1][k][i] = i == 0 ? root.bounds.faces.hi[k] : -std::numeric_limits<float>::infinity();
      }
    }
    node.ref[0] = Builder<Node>::leaf_ref(root);
  }
  if (builder.next_node.load() * sizeof(Node) + nf * sizeof(LeafFace) > kMaxStorageBytes)
    throw InvalidInput("Bvh: " + std::to_string(nf) + " faces need " + std::to_string(builder.next_node.load()) +
                       " nodes, more than a Bvh can index (nodes and face copies in at most 2^32 bytes)");
  // The face copies go past the nodes, a leaf's first then counting from the start.
  node_count_ = builder.next_node.load();
  const std::size_t copy_blocks = (nf + kCopiesPerNode - 1) / kCopiesPerNode;
  reserve_huge(storage_, node_count_ + copy_blocks);
  storage_.assign(node_storage.get(), node_storage.get() + node_count_);
  storage_.resize(node_count_ + copy_blocks);
  const auto copies_offset = static_cast<std::uint32_t>(node_count_ * sizeof(Node));
  for (std::size_t i = 0; i < node_count_; ++i)
    for (std::uint32_t& ref : storage_[i].ref)
      if (ref_count(ref) != 0) ref += copies_offset;  // a leaf's
  LeafFace* copies = reinterpret_cast<LeafFace*>(storage_.data() + node_count_);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nf, 1 << 14), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i)
      new (&copies[i]) LeafFace{mesh_.faces[prims[i].face()], prims[i].face()};  // ends that Node's lifetime
  });
}

const Bvh::LeafFace* Bvh::leaf_faces() const {
  if (node_count_ == 0) return nullptr;  // no faces
  return std::launder(reinterpret_cast<const LeafFace*>(storage_.data() + node_count_));
}

std::string Bvh::check_bounds() const {
  const LeafFace* copies = leaf_faces();
  for (std::size_t i = 0; i < node_count_; ++i) {
    const Node& n = storage_[i];
    for (std::size_t s = 0; s < 4; ++s) {
      if (n.box[0][0][s] > n.box[1][0][s]) continue;  // empty slot
      const std::string where = "node " + std::to_string(i) + " slot " + std::to_string(s);
      // anchor_ + lo <= p <= anchor_ + hi, exactly: the sign of p - anchor_ - lo (hi) by expansions.
      auto inside = [&](const Vec3d& p) {
        for (std::size_t k = 0; k < 3; ++k) {
          detail::Expansion<4> below = detail::Expansion<4>::difference(p[k], anchor_[k]);
          detail::Expansion<4> above = below;
          below.add(-static_cast<double>(n.box[0][k][s]));
          above.add(-static_cast<double>(n.box[1][k][s]));
          if (below.sign() < 0 || above.sign() > 0) return false;
        }
        return true;
      };
      const std::uint32_t ref = n.ref[s], count = ref_count(ref);
      if (count > 0) {
        // The leaf's copies, counted from the first past the nodes.
        const std::size_t first = (ref >> 4) - node_count_ * kCopiesPerNode;
        if ((ref >> 4) < node_count_ * kCopiesPerNode || first + count > mesh_.faces.size())
          return where + " refers to face copies " + std::to_string(ref >> 4) + " + " + std::to_string(count) +
                 ", beyond the copies";
        for (std::size_t j = first; j < first + count; ++j) {
          const LeafFace& lf = copies[j];
          if (lf.face >= mesh_.faces.size() || lf.v != mesh_.faces[lf.face])
            return where + " holds a copy of face " + std::to_string(lf.face) + " that is not the mesh's";
          for (std::uint32_t v : lf.v)
            if (!inside(mesh_.vertices[v])) return where + " does not contain vertex " + std::to_string(v);
        }
      } else {
        const std::size_t child = ref >> 7;
        if ((ref & 127) != 0 || child == 0 || child >= node_count_)
          return where + " refers to " + std::to_string(ref) + ", which is no node's offset";
        const Node& c = storage_[child];
        for (std::size_t cs = 0; cs < 4; ++cs) {
          if (c.box[0][0][cs] > c.box[1][0][cs]) continue;
          for (std::size_t k = 0; k < 3; ++k)
            if (c.box[0][k][cs] < n.box[0][k][s] || c.box[1][k][cs] > n.box[1][k][s])
              return where + " does not contain its child " + std::to_string(child);
        }
      }
    }
  }
  return {};
}

std::size_t Bvh::memory_bytes() const {
  return storage_.capacity() * sizeof(Node) +
         mesh_.vertices.capacity() * sizeof(Vec3d) +
         mesh_.faces.capacity() * sizeof(TriangleMesh::Face);
}

namespace {

// The ray as the box tests use it: the reciprocal direction, which end of a slab (0 = lo,
// 1 = hi) it enters by, and its origin relative to the anchor, as two bounds: o_near and o_far
// are fl(o - anchor) moved by 2u |fl(o - anchor)| one way and the other, so that they bracket the
// exact o - anchor (its rounding is at most u of it; the move, itself rounded, at least 2u − u²).
// The entry distance of a slab is (near end − x) / d for x in that bracket, smallest at
// x = o_near (the upper bound for d > 0, the lower for d < 0); the exit, largest at x = o_far.
// And, for the leaves, the bound their screening certifies edge signs against
// (detail::screening_bound).
// near_row and far_row say where in a node's box[2][3][4] the rows of the ends it enters and
// leaves by are (as float offsets from box[0][0][0]: one addition a load, instead of selecting
// the end and scaling the index at each of the six loads a node).
struct SlabRay {
  double o_near[3], o_far[3], inv[3];
  std::uint32_t near_row[3], far_row[3];
  double t_min;
  double screening_bound;
};

// The four children's coordinates at a row of node n's boxes (SlabRay::near_row, far_row).
template <class NodeT>
[[gnu::always_inline]] inline const float* box_row(const NodeT& n, std::uint32_t row) {
  static_assert(sizeof(n.box) == 2 * 3 * 4 * sizeof(float));
  return &n.box[0][0][0] + row;
}

SlabRay slab_ray(const Ray& ray, const Vec3d& anchor, double vertex_radius) {
  SlabRay r;
  for (std::size_t i = 0; i < 3; ++i) {
    r.inv[i] = 1 / ray.direction[i];  // ±inf for a zero component, never ±0 or NaN
    const std::uint32_t near = std::signbit(r.inv[i]) ? 1 : 0;  // enters by lo (0) or hi (1)
    r.near_row[i] = static_cast<std::uint32_t>(4 * (3 * near + i));
    r.far_row[i] = static_cast<std::uint32_t>(4 * (3 * (1 - near) + i));
    const double oc = ray.origin[i] - anchor[i];
    // The bracket's end on the near side: oc + 2u|oc| (up) entering by lo, oc - 2u|oc| (down)
    // by hi. By the sign, not a branch: the direction's signs are random, and a branch here
    // mispredicted 1.5 times a ray. A zero direction component (+0: inv = +inf, enters by lo;
    // -0: inv = -inf, by hi) pairs like a positive (negative) one, which keeps the pairing above.
    const double slack = std::copysign(2 * u * std::fabs(oc), r.inv[i]);
    r.o_near[i] = oc + slack;
    r.o_far[i] = oc - slack;
  }
  r.t_min = ray.t_min;
  r.screening_bound = detail::screening_bound(ray, anchor, vertex_radius);
  return r;
}

// The slab intervals of the four child boxes of a node against (t_min, t_bound]: writes each
// box's entry distance and returns a bit per box the ray may meet. With the origin bracketed as
// above, each slab distance (box − x) · inv carries at most γ3 relative error (difference,
// reciprocal, product; the float box converts to double exactly), so widening the interval by 2γ3
// of each end is conservative (Ize 2013). The widening is applied once, to the largest entry and
// the smallest exit, rather than to every slab: x ↦ x (1 ∓ 2γ3) (by the sign of x) is
// non-decreasing, also once rounded, so widening the maximum is the maximum of the widened.
// Widened by scaling, not by subtracting |a|·2γ3: that would turn an infinite a (a zero direction
// component) into inf − inf = NaN, which keeps every box and made axis-aligned rays visit the
// whole tree; x·(1 ∓ 2γ3) keeps ±inf and moves finite x by >= 2γ3 − u. A zero direction
// component gives ±inf (the slab constrains nothing, or excludes everything) or NaN when the
// bracket's end lies on the slab's plane; max and min are taken so that a NaN leaves the interval
// unchanged (SSE2's maxpd/minpd return the second operand when either is NaN), which can only
// keep a box, never drop one: the traversal stays conservative. The interval starts from
// (t_min, t_bound] rather than (-inf, inf): the same result to the bit, since widening moves
// an end outward only (x (1 - 2γ3) <= x <= x (1 + 2γ3) by the sign), so an entry that t_min
// raised, widened, is raised to t_min again by the clamp after; and one register less to load.
template <class NodeT>
[[gnu::always_inline]] inline unsigned box_hits(const NodeT& n, const SlabRay& r, double t_bound,
                                                double (&t_enter)[4]) {
  constexpr double kShrink = 1 - 2 * gamma3, kGrow = 1 + 2 * gamma3;
#if defined(__SSE2__)
  const __m128d tmin = _mm_set1_pd(r.t_min), tmax = _mm_set1_pd(t_bound);
  __m128d t0[2] = {tmin, tmin}, t1[2] = {tmax, tmax};
  for (std::size_t i = 0; i < 3; ++i) {
    const __m128d on = _mm_set1_pd(r.o_near[i]), of = _mm_set1_pd(r.o_far[i]);
    const __m128d inv = _mm_set1_pd(r.inv[i]);
    const __m128 near = _mm_load_ps(box_row(n, r.near_row[i])), far = _mm_load_ps(box_row(n, r.far_row[i]));
    const __m128d a[2] = {_mm_cvtps_pd(near), _mm_cvtps_pd(_mm_movehl_ps(near, near))};
    const __m128d b[2] = {_mm_cvtps_pd(far), _mm_cvtps_pd(_mm_movehl_ps(far, far))};
    for (std::size_t h = 0; h < 2; ++h) {
      t0[h] = _mm_max_pd(_mm_mul_pd(_mm_sub_pd(a[h], on), inv), t0[h]);  // a NaN leaves t0
      t1[h] = _mm_min_pd(_mm_mul_pd(_mm_sub_pd(b[h], of), inv), t1[h]);
    }
  }
  const __m128d shrink = _mm_set1_pd(kShrink), grow = _mm_set1_pd(kGrow);
  unsigned mask = 0;
  for (std::size_t h = 0; h < 2; ++h) {
    // Widened by the sign without selecting by it: the smaller of t0 (1 − 2γ3) and t0 (1 + 2γ3)
    // is the one the sign picks (both alike for ±inf and 0; t0 and t1 are never NaN: the max and
    // min above return the running value when a slab's is NaN), and so the larger for t1.
    __m128d e = _mm_min_pd(_mm_mul_pd(t0[h], shrink), _mm_mul_pd(t0[h], grow));
    __m128d x = _mm_max_pd(_mm_mul_pd(t1[h], grow), _mm_mul_pd(t1[h], shrink));
    e = _mm_max_pd(e, tmin);
    x = _mm_min_pd(x, tmax);
    mask |= static_cast<unsigned>(_mm_movemask_pd(_mm_cmple_pd(e, x))) << (2 * h);
    _mm_storeu_pd(&t_enter[2 * h], e);
  }
  return mask;
#else
  unsigned mask = 0;
  for (std::size_t s = 0; s < 4; ++s) {
    double t0 = r.t_min, t1 = t_bound;
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = (static_cast<double>(box_row(n, r.near_row[i])[s]) - r.o_near[i]) * r.inv[i];
      const double b = (static_cast<double>(box_row(n, r.far_row[i])[s]) - r.o_far[i]) * r.inv[i];
      t0 = a > t0 ? a : t0;
      t1 = b < t1 ? b : t1;
    }
    t0 *= t0 > 0 ? kShrink : kGrow;
    t1 *= t1 > 0 ? kGrow : kShrink;
    t0 = t0 > r.t_min ? t0 : r.t_min;
    t1 = t1 < t_bound ? t1 : t_bound;
    t_enter[s] = t0;
    mask |= static_cast<unsigned>(t0 <= t1) << s;
  }
  return mask;
#endif
}

}  // namespace

namespace {

// A traversal stack entry, 8 bytes: which node or leaf (a reference, below) and the key of
// the entry distance its box test found, so that an entry popped after t_bound shrank is dropped
// without testing its box again. Half the size of an entry holding the address, so that a
// node's four entries are made in one vector, sorted there and stored together (entries of
// 16 bytes were placed by a table lookup and four scattered stores).
//
// A reference is a byte offset from the Bvh's storage (its nodes, then the leaves' face
// copies), so that an address is one addition: a node's (a multiple of 128, its low four bits
// 0), or a leaf's first face copy's (a multiple of 16) with the leaf's face count (1 to
// kMaxLeafSize) in its low four bits. 0 is the root, which is nobody's child: a node's empty
// slot. The Bvh checks that its storage fits 32-bit offsets.
//
// The key is distance_key of the distance rounded to float (to nearest), with its low two bits
// replaced by the child's slot, so that the keys of a node's children are distinct and sort as
// integers; an entry is dropped when key >> 2 exceeds the bound's distance_key >> 2. Both the
// rounding and distance_key are monotone and >> 2 is a floor, so an entry is dropped only when
// its double distance exceeds the bound (never one that may hold a nearer hit).
struct Entry {
  std::uint32_t ref;
  std::int32_t key;
};
// A node's visit pops one entry and pushes up to four, and a node is at least one binary split
// below its parent; the last visit writes four entries from the top.
constexpr std::size_t kStackSize = 3 * (kMaxDepth + kMaxMedianDepth) + 8;

// An integer that orders as the float does (for all but NaN, which no distance is): the bits
// for x >= 0, the bits with the magnitude's reversed for x < 0; -0 is made +0 first (x + 0).
[[gnu::always_inline]] inline std::int32_t distance_key(float x) {
  const std::int32_t b = std::bit_cast<std::int32_t>(x + 0.0f);
  return b ^ static_cast<std::int32_t>(static_cast<std::uint32_t>(b >> 31) >> 1);
}

// The key of the root's entry (reference 0) for a ray entering at t_min, and the key of a bound
// that an entry is dropped against: key >> 2 greater than it.
[[gnu::always_inline]] inline std::int32_t root_key(double t_min) {
  return distance_key(static_cast<float>(t_min)) & ~3;
}
[[gnu::always_inline]] inline std::int32_t bound_key(double t_bound) {
  return distance_key(static_cast<float>(t_bound)) >> 2;
}
[[gnu::always_inline]] inline bool dropped(const Entry& e, std::int32_t bound_key) { return (e.key >> 2) > bound_key; }

// Where a reference points (ref_count, above, says whether at a leaf).
[[gnu::always_inline]] inline const char* ref_address(std::uint32_t ref, const void* storage) {
  return static_cast<const char*>(storage) + (ref & ~15u);
}

// Fetches what popping the top entry of a stack of top entries will need, two lines of it. On an
// empty stack, stack[0] (always written: the root's entry, or one popped): a harmless fetch, and
// no branch.
[[gnu::always_inline]] inline void prefetch_top(const Entry* stack, std::size_t top, const void* storage) {
  const char* at = ref_address(stack[top - (top > 0)].ref, storage);
  __builtin_prefetch(at);
  __builtin_prefetch(at + 64);
}

// A node's children are pushed far to near (the nearest popped next) by sorting their four keys
// in descending order with this network of five compare-exchanges, in three rounds: (0, 1) and
// (2, 3), (0, 2) and (1, 3), then (1, 2). Without branches: which children a ray meets, and in
// what order, is as good as random (an insertion sort and its loops mispredicted 13 times a ray,
// cachegrind, icosphere 5). The x86-64-v3 copy makes each round one min, max and blend of a
// vector of the four keys (bvh_traversal.inc); the baseline's, these scalar ones.
constexpr void sort_descending(std::int32_t (&k)[4]) {
  const auto exchange = [&](int i, int j) {
    const std::int32_t hi = k[i] > k[j] ? k[i] : k[j], lo = k[i] > k[j] ? k[j] : k[i];
    k[i] = hi, k[j] = lo;
  };
  exchange(0, 1), exchange(2, 3);
  exchange(0, 2), exchange(1, 3);
  exchange(1, 2);
}
// Checked when compiling, by the 0-1 principle: a network of compare-exchanges that sorts every
// sequence of zeros and ones sorts every sequence.
constexpr bool sort_descending_sorts() {
  for (int bits = 0; bits < 16; ++bits) {
    std::int32_t k[4] = {bits & 1, (bits >> 1) & 1, (bits >> 2) & 1, (bits >> 3) & 1};
    sort_descending(k);
    if (k[0] < k[1] || k[1] < k[2] || k[2] < k[3]) return false;
  }
  return true;
}
static_assert(sort_descending_sorts());

// The vertex loads of a leaf's faces are each a likely cache miss: issued for all of them (up to
// 8 faces) before the first test needs one.
template <class LeafFaceT>
[[gnu::always_inline]] inline void prefetch_vertices(const LeafFaceT* faces, std::uint32_t count,
                                                     const Vec3d* vertices) {
  for (std::uint32_t i = 0; i < std::min<std::uint32_t>(count, 8); ++i)
    for (std::uint32_t v : faces[i].v) {  // a quarter of the vertices span two lines
      __builtin_prefetch(&vertices[v]);
      __builtin_prefetch(reinterpret_cast<const char*>(&vertices[v]) + sizeof(Vec3d) - 1);
    }
}

}  // namespace

// The queries' loops, compiled for the baseline and (GCC on x86-64) for x86-64-v3: see
// bvh_traversal.inc.
namespace {
namespace baseline {
#define SNELL_BVH_AVX2 0
#include "bvh_traversal.inc"
#undef SNELL_BVH_AVX2
}  // namespace baseline
}  // namespace
#if SNELL_BVH_HAS_V3
#pragma GCC push_options
#pragma GCC target("arch=x86-64-v3")
namespace {
namespace v3 {
#define SNELL_BVH_AVX2 1
#include "bvh_traversal.inc"
#undef SNELL_BVH_AVX2
}  // namespace v3
}  // namespace
#pragma GCC pop_options
#endif

// The single-ray loop (bvh_traversal.inc's traverse), for this CPU.
template <class Visit>
void Bvh::traverse(const Ray& ray, Visit&& visit) const {
  if (node_count_ == 0) return;
#if SNELL_BVH_HAS_V3
  if (use_avx2_) return v3::traverse<Node, LeafFace>(storage_.data(), mesh_.vertices.data(), anchor_, vertex_radius_, ray, visit);
#endif
  baseline::traverse<Node, LeafFace>(storage_.data(), mesh_.vertices.data(), anchor_, vertex_radius_, ray, visit);
}

std::optional<Hit> Bvh::first_hit(const Ray& ray) const {
  check_ray(ray, "first_hit");
  std::optional<Hit> hit;
  trace_first_hits<1>(std::span<const Ray>(&ray, 1), std::span<std::optional<Hit>>(&hit, 1));
  return hit;
}

void Bvh::first_hits(std::span<const Ray> rays, std::span<std::optional<Hit>> hits) const {
  if (hits.size() != rays.size())
    throw InvalidInput("Bvh::first_hits: " + std::to_string(rays.size()) + " rays but room for " +
                       std::to_string(hits.size()) + " hits");
  for (std::size_t i = 0; i < rays.size(); ++i)
    check_ray(rays[i], "first_hits", static_cast<std::ptrdiff_t>(i));
  trace_first_hits<8>(rays, hits);
}

// The loop of kLanes interleaved rays (bvh_traversal.inc's first_hits), for this CPU.
template <std::size_t kLanes>
void Bvh::trace_first_hits(std::span<const Ray> rays, std::span<std::optional<Hit>> hits) const {
  if (node_count_ == 0) {
    std::fill(hits.begin(), hits.end(), std::nullopt);
    return;
  }
#if SNELL_BVH_HAS_V3
  if (use_avx2_) return v3::first_hits<kLanes, Node, LeafFace>(storage_.data(), mesh_, anchor_, vertex_radius_, rays, hits);
#endif
  baseline::first_hits<kLanes, Node, LeafFace>(storage_.data(), mesh_, anchor_, vertex_radius_, rays, hits);
}

bool Bvh::any_hit(const Ray& ray) const {
  check_ray(ray, "any_hit");
  bool found = false;
  traverse(ray, [&](const LeafFace& f, const detail::ScreenedEdges& edges, std::uint32_t lane) {
    found = detail::intersect_without_point(ray, mesh_, f.face, f.v, &edges, lane).has_value();
    return found;
  });
  return found;
}

std::vector<Hit> Bvh::all_crossings(const Ray& ray) const {
  check_ray(ray, "all_crossings");
  std::vector<Hit> hits;
  traverse(ray, [&](const LeafFace& f, const detail::ScreenedEdges& edges, std::uint32_t lane) {
    if (auto h = detail::intersect_without_point(ray, mesh_, f.face, f.v, &edges, lane)) hits.push_back(*h);
    return false;
  });
  std::sort(hits.begin(), hits.end(),
            [&](const Hit& a, const Hit& b) { return nearer(ray, mesh_, a, b); });
  for (Hit& h : hits) detail::complete_point(ray, mesh_, h);
  return hits;
}

}  // namespace snell
