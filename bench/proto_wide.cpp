// proto_wide — AN EXPERIMENT, committed once so that it stays in the history and removed in
// the next commit (docs/BENCHMARKS.md, "An Embree-shaped loop, prototyped", has what it
// measured). Not a certified traversal: the slab test rounds the ray's origin to nearest
// (no bracket); the leaf screening's bound is derived (the w form below) but not proven here.
//
// An Embree-shaped first-hit loop, to learn whether that shape would reach Embree robust's
// throughput on icosphere 5 before writing it properly: 8-wide nodes (256 bytes, float boxes
// tested in one AVX vector, children pushed far to near without branches by a bitonic sort of
// eight keys), leaves of up to 8 faces in 192-byte blocks holding their own corners as int16
// in the block's frame (a power-of-two step) and the faces' indices, screened in one AVX pass
// in float, and snell's certified test (detail::intersect_without_point, nearer,
// complete_point) on the faces the screening keeps; eight rays interleaved as in
// Bvh::first_hits. The w form of the edge function: P(a, b) = d.(alpha x beta) +
// (alpha - beta).(w x d), alpha = a - c, beta = b - c, w = c - o (c the block's origin), so
// that alpha and alpha - beta are exact in float and the bound scales with the block and
// with |w x d|, which is small for a ray near the block. For comparison, the same program
// times snell's Bvh::first_hits, Embree robust's rtcIntersect1 and a branchy version of the
// loop (children ordered as Embree does: one met child taken, two compared, more sorted).
//
//   proto_wide K RAYS ROUNDS MAXLEAF FACE_COST METHODS [DISTINCT] [RAY_BOUND_SCALE]
//   (METHODS: 'a' checks the loop's first hits against snell's; 0 snell, 1 Embree robust,
//   2 the loop, 3 the branchy loop.) Switches (environment): BOTTOMUP (the 8-wide nodes
//   collapsed bottom-up, fuller; default top-down, largest area first), TWOSTAGE (survivors'
//   corner indices fetched a turn before their vertices), DIRECT (edge functions from the
//   corners minus the origin), RAYBOUND (one bound a ray), NOHUGE, BYCOUNT, KSTEP; NOREUSE
//   (the certified test not given the float edge values), NOCERT (an upper bound, not a
//   certified loop: a survivor whose three float signs agree is taken as the hit, t from its
//   float corners, no hit point).
#include "intersect_baselines.hpp"
#include "ray_sets.hpp"

#include <snell/core/bvh.hpp>
#include <snell/core/intersect.hpp>
#include <snell/geometry/icosphere.hpp>

#include "../core/src/intersect_impl.hpp"

#include <immintrin.h>
#include <sys/mman.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <optional>
#include <span>
#include <array>
#include <vector>

namespace {
using snell::Vec3d;
double wide_bound_scale = 0x1p-18;
bool reuse_edges = std::getenv("NOREUSE") == nullptr;
bool no_cert = std::getenv("NOCERT") != nullptr;
bool huge = std::getenv("NOHUGE") == nullptr;
bool bottom_up = std::getenv("BOTTOMUP") != nullptr;
bool w_form = std::getenv("DIRECT") == nullptr;
bool collapse_by_count = std::getenv("BYCOUNT") != nullptr;
bool one_stage = std::getenv("TWOSTAGE") == nullptr;
bool per_block_bound = std::getenv("RAYBOUND") == nullptr;
double wide_kstep = std::getenv("KSTEP") ? std::atof(std::getenv("KSTEP")) : 4.0;
constexpr float kInfF = std::numeric_limits<float>::infinity();

struct alignas(64) WNode {
  float box[2][3][8];  // [lo, hi][axis][child], minus anchor, rounded outward
  std::uint32_t ref[8];
  std::uint32_t pad[8];
};
static_assert(sizeof(WNode) == 256);
// Up to 8 faces, their corners as int16 in a frame of the block's own: corner (minus anchor) =
// origin + q * step exactly to within step / 2 (step a power of two).
struct alignas(64) Block {
  float origin[3];
  float step;
  std::int16_t q[3][3][8];  // [corner][axis][face]
  std::uint32_t face[8];
};
static_assert(sizeof(Block) == 192);
constexpr std::uint32_t kLeafBit = 0x80000000u;

struct BNode {
  double lo[3], hi[3];
  int left = -1, right = -1;
  int first = 0, count = 0;
};

double area(const double* lo, const double* hi) {
  const double x = hi[0] - lo[0], y = hi[1] - lo[1], z = hi[2] - lo[2];
  return x * y + y * z + z * x;
}

float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -kInfF);
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, kInfF);
  return f;
}

class Wide {
 public:
  Wide(const snell::TriangleMesh& mesh, int max_leaf, double face_cost) : mesh_(mesh), max_leaf_(max_leaf), face_cost_(face_cost) {
    const std::size_t nf = mesh.faces.size();
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (const Vec3d& v : mesh.vertices)
      for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
    anchor_ = {0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])};
    for (const Vec3d& v : mesh.vertices)
      for (int a = 0; a < 3; ++a) radius_ = std::max(radius_, std::abs(v[a] - anchor_[a]));
    order_.resize(nf);
    cen_.resize(nf);
    flo_.resize(nf), fhi_.resize(nf);
    for (std::size_t f = 0; f < nf; ++f) {
      order_[f] = static_cast<std::uint32_t>(f);
      const auto& F = mesh.faces[f];
      for (int a = 0; a < 3; ++a) {
        const double x0 = mesh.vertices[F[0]][a], x1 = mesh.vertices[F[1]][a], x2 = mesh.vertices[F[2]][a];
        flo_[f][a] = std::min({x0, x1, x2}), fhi_[f][a] = std::max({x0, x1, x2});
        cen_[f][a] = 0.5 * (flo_[f][a] + fhi_[f][a]);
      }
    }
    const int root = build(0, static_cast<int>(nf));
    nodes_.reserve(nf / 2);
    if (bottom_up) plan_.resize(bnodes_.size()), plan(root);
    make_wide(root);
    if (huge) {
      rehome(nodes_);
      rehome(blocks_);
    }
  }

  std::size_t bytes() const {
    return nodes_.size() * sizeof(WNode) + blocks_.size() * sizeof(Block) + mesh_.faces.size() * 12 +
           mesh_.vertices.size() * 24;
  }
  std::size_t node_count() const { return nodes_.size(); }
  void histogram() const {
    std::size_t h[9] = {}, leaves = 0;
    for (const WNode& n : nodes_) {
      int c = 0;
      for (int s = 0; s < 8; ++s) c += n.box[0][0][s] != kInfF, leaves += (n.box[0][0][s] != kInfF) && (n.ref[s] & kLeafBit);
      ++h[c];
    }
    std::printf("children:");
    for (int c = 0; c <= 8; ++c) std::printf(" %zu", h[c]);
    std::printf("; leaf children %zu\n", leaves);
  }
  std::size_t block_count() const { return blocks_.size(); }

  template <std::size_t kLanes>
  void first_hits(std::span<const snell::Ray> rays, std::span<std::optional<snell::Hit>> hits) const;
  template <std::size_t kLanes>
  void first_hits_branchy(std::span<const snell::Ray> rays, std::span<std::optional<snell::Hit>> hits) const;

 private:
  int build(int first, int count) {
    BNode n;
    n.first = first, n.count = count;
    for (int a = 0; a < 3; ++a) n.lo[a] = 1e300, n.hi[a] = -1e300;
    double clo[3] = {1e300, 1e300, 1e300}, chi[3] = {-1e300, -1e300, -1e300};
    for (int i = first; i < first + count; ++i) {
      const std::uint32_t f = order_[i];
      for (int a = 0; a < 3; ++a) {
        n.lo[a] = std::min(n.lo[a], flo_[f][a]), n.hi[a] = std::max(n.hi[a], fhi_[f][a]);
        clo[a] = std::min(clo[a], cen_[f][a]), chi[a] = std::max(chi[a], cen_[f][a]);
      }
    }
    const int idx = static_cast<int>(bnodes_.size());
    bnodes_.push_back(n);
    if (count == 1) return idx;
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (chi[a] - clo[a] > chi[axis] - clo[axis]) axis = a;
    const double ext = chi[axis] - clo[axis];
    int mid = first + count / 2;
    bool leaf = false;
    if (ext <= 0) {
      leaf = count <= max_leaf_;
      if (!leaf) std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count);
    } else {
      constexpr int kBins = 16;
      int bn[kBins] = {};
      double blo[kBins][3], bhi[kBins][3];
      for (int b = 0; b < kBins; ++b)
        for (int a = 0; a < 3; ++a) blo[b][a] = 1e300, bhi[b][a] = -1e300;
      const auto bin_of = [&](std::uint32_t f) {
        return std::min(kBins - 1, static_cast<int>((cen_[f][axis] - clo[axis]) / ext * kBins));
      };
      for (int i = first; i < first + count; ++i) {
        const std::uint32_t f = order_[i];
        const int b = bin_of(f);
        ++bn[b];
        for (int a = 0; a < 3; ++a) blo[b][a] = std::min(blo[b][a], flo_[f][a]), bhi[b][a] = std::max(bhi[b][a], fhi_[f][a]);
      }
      double best = 1e300;
      int best_split = -1;
      for (int s = 1; s < kBins; ++s) {
        double llo[3] = {1e300, 1e300, 1e300}, lhi[3] = {-1e300, -1e300, -1e300};
        double rlo[3] = {1e300, 1e300, 1e300}, rhi[3] = {-1e300, -1e300, -1e300};
        int nl = 0, nr = 0;
        for (int b = 0; b < kBins; ++b) {
          double* L = b < s ? llo : rlo;
          double* H = b < s ? lhi : rhi;
          (b < s ? nl : nr) += bn[b];
          for (int a = 0; a < 3; ++a) L[a] = std::min(L[a], blo[b][a]), H[a] = std::max(H[a], bhi[b][a]);
        }
        if (nl == 0 || nr == 0) continue;
        const double c = area(llo, lhi) * nl + area(rlo, rhi) * nr;
        if (c < best) best = c, best_split = s;
      }
      const double leaf_cost = face_cost_ * count, split_cost = 1.0 + face_cost_ * best / area(n.lo, n.hi);
      if (count <= max_leaf_ && (best_split < 0 || leaf_cost <= split_cost)) {
        leaf = true;
      } else if (best_split < 0) {
        std::nth_element(order_.begin() + first, order_.begin() + mid, order_.begin() + first + count,
                         [&](std::uint32_t a, std::uint32_t b) { return cen_[a][axis] < cen_[b][axis]; });
      } else {
        mid = static_cast<int>(std::partition(order_.begin() + first, order_.begin() + first + count,
                                              [&](std::uint32_t f) { return bin_of(f) < best_split; }) -
                               order_.begin());
      }
    }
    if (leaf) return idx;
    const int l = build(first, mid - first);
    const int r = build(mid, first + count - mid);
    bnodes_[idx].left = l, bnodes_[idx].right = r;
    return idx;
  }

  std::uint32_t make_block(const BNode& b) {
    Block k{};
    double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
    for (int i = 0; i < b.count; ++i)
      for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) {
          const double x = mesh_.vertices[mesh_.faces[order_[b.first + i]][c]][a] - anchor_[a];
          lo[a] = std::min(lo[a], x), hi[a] = std::max(hi[a], x);
        }
    double h = 0;
    for (int a = 0; a < 3; ++a) {
      k.origin[a] = static_cast<float>(0.5 * (lo[a] + hi[a]));
      h = std::max({h, std::abs(hi[a] - k.origin[a]), std::abs(lo[a] - k.origin[a])});
    }
    double step = 0x1p-126;
    while (h / step > 32000) step *= 2;
    k.step = static_cast<float>(step);
    for (int i = 0; i < 8; ++i) {
      const std::uint32_t f = order_[b.first + std::min(i, b.count - 1)];
      k.face[i] = f;
      for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) {
          const double x = mesh_.vertices[mesh_.faces[f][c]][a] - anchor_[a];
          const double qv = std::nearbyint((x - k.origin[a]) / step);
          if (std::abs(qv) > 32767 || std::abs(k.origin[a] + qv * step - x) > 0.5 * step) std::abort();
          k.q[c][a][i] = static_cast<std::int16_t>(qv);
        }
    }
    blocks_.push_back(k);
    return kLeafBit | (static_cast<std::uint32_t>(blocks_.size() - 1) << 3) | static_cast<std::uint32_t>(b.count - 1);
  }

  // Bottom-up: a binary node's kids are its two children, and then, smallest first, those
  // children's own kids in their place (the child dissolved) while they fit in eight.
  template <class T>
  static void rehome(std::vector<T>& v) {
    std::vector<T> w;
    w.reserve(v.size() + (std::size_t{4} << 20) / sizeof(T));
    constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
    const auto begin = reinterpret_cast<std::uintptr_t>(w.data());
    const std::uintptr_t first = (begin + kHuge - 1) & ~(kHuge - 1), last = (begin + w.capacity() * sizeof(T)) & ~(kHuge - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
    w.assign(v.begin(), v.end());
    v.swap(w);
  }
  void plan(int b) {
    const BNode& n = bnodes_[b];
    if (n.left < 0) return;
    plan(n.left), plan(n.right);
    std::vector<int> kids = {n.left, n.right};
    for (;;) {
      int pick = -1;
      std::size_t smallest = 99;
      for (std::size_t i = 0; i < kids.size(); ++i) {
        const int k = kids[i];
        if (bnodes_[k].left < 0) continue;
        const std::size_t sz = plan_[k].size();
        if (kids.size() - 1 + sz <= 8 && sz < smallest) smallest = sz, pick = static_cast<int>(i);
      }
      if (pick < 0) break;
      const int k = kids[pick];
      kids.erase(kids.begin() + pick);
      kids.insert(kids.end(), plan_[k].begin(), plan_[k].end());
    }
    plan_[b] = kids;
  }

  std::uint32_t make_wide(int b) {
    std::vector<int> kids = {bnodes_[b].left, bnodes_[b].right};
    if (bottom_up) kids = plan_[b];
    while (!bottom_up && kids.size() < 8) {
      int pick = -1;
      double best = -1;
      for (std::size_t i = 0; i < kids.size(); ++i) {
        const BNode& k = bnodes_[kids[i]];
        const double score = collapse_by_count ? double(k.count) : area(k.lo, k.hi);
        if (k.left >= 0 && score > best) best = score, pick = static_cast<int>(i);
      }
      if (pick < 0) break;
      const int k = kids[pick];
      kids[pick] = bnodes_[k].left;
      kids.push_back(bnodes_[k].right);
    }
    const std::uint32_t idx = static_cast<std::uint32_t>(nodes_.size());
    WNode w{};
    for (int s = 0; s < 8; ++s)
      for (int a = 0; a < 3; ++a) w.box[0][a][s] = kInfF, w.box[1][a][s] = -kInfF;
    nodes_.push_back(w);
    for (std::size_t s = 0; s < kids.size(); ++s) {
      const BNode& k = bnodes_[kids[s]];
      const std::uint32_t ref = k.left < 0 ? make_block(k) : make_wide(kids[s]);
      WNode& n = nodes_[idx];
      n.ref[s] = ref;
      for (int a = 0; a < 3; ++a) n.box[0][a][s] = round_down(k.lo[a] - anchor_[a]), n.box[1][a][s] = round_up(k.hi[a] - anchor_[a]);
    }
    return idx;
  }

  const snell::TriangleMesh& mesh_;
  int max_leaf_;
  double face_cost_;
  Vec3d anchor_;
  double radius_ = 0;
  std::vector<std::uint32_t> order_;
  std::vector<std::array<double, 3>> cen_, flo_, fhi_;
  std::vector<BNode> bnodes_;
  std::vector<std::vector<int>> plan_;
  std::vector<WNode> nodes_;
  std::vector<Block> blocks_;
 public:
  mutable std::size_t certified_ = 0;
};


inline std::int32_t fkey(float f) {
  std::int32_t b;
  std::memcpy(&b, &f, 4);
  return b ^ static_cast<std::int32_t>(static_cast<std::uint32_t>(b >> 31) >> 1);
}

template <int kTakeMax>
[[gnu::always_inline]] inline __m256i cmpx(__m256i k, __m256i p) {
  return _mm256_blend_epi32(_mm256_min_epi32(k, p), _mm256_max_epi32(k, p), kTakeMax);
}
// Eight keys in descending order (a bitonic network, min and max roles swapped).
[[gnu::always_inline]] inline __m256i sort8_descending(__m256i k) {
  k = cmpx<0x99>(k, _mm256_shuffle_epi32(k, 0xb1));
  k = cmpx<0xC3>(k, _mm256_shuffle_epi32(k, 0x4e));
  k = cmpx<0xA5>(k, _mm256_shuffle_epi32(k, 0xb1));
  k = cmpx<0x0F>(k, _mm256_permute2x128_si256(k, k, 1));
  k = cmpx<0x33>(k, _mm256_shuffle_epi32(k, 0x4e));
  k = cmpx<0x55>(k, _mm256_shuffle_epi32(k, 0xb1));
  return k;
}

template <std::size_t kLanes>
void Wide::first_hits(std::span<const snell::Ray> rays, std::span<std::optional<snell::Hit>> hits) const {
  struct SEntry {
    std::uint32_t ref;
    std::int32_t key;
  };
  struct Lane {
    const snell::Ray* ray;
    std::optional<snell::Hit>* out;
    float of[3], inv[3], df[3];
    int near_off[3], far_off[3];
    float bound, kstep, tmin, tmax;
    double d1, o_norm, o_rel[3], dd[3];
    alignas(32) float sp[3][8];
    float sbound;
    std::int32_t bound_key;  // fkey(tmax) | 7: an entry whose key exceeds it lies beyond tmax
    std::optional<snell::Hit> best;
    std::uint32_t best_face;
    unsigned stage;
    unsigned pending;
    std::uint32_t pblock;
    std::size_t top;
    alignas(32) SEntry stack[128];
  };
  std::array<Lane, kLanes> lanes;
  snell::detail::ScreenedEdges screened;
  std::size_t next = 0;
  const char* node_base = reinterpret_cast<const char*>(nodes_.data());
  const char* block_base = reinterpret_cast<const char*>(blocks_.data());
  const auto address = [&](std::uint32_t ref) {
    const char* leaf = block_base + static_cast<std::size_t>((ref & ~kLeafBit) >> 3) * sizeof(Block);
    const char* node = node_base + static_cast<std::size_t>(ref) * sizeof(WNode);
    return (ref & kLeafBit) ? leaf : node;
  };
  const auto prefetch_top = [&](const Lane& l) {
    const char* p = address(l.stack[l.top - 1].ref);  // top 0: stack[-1] is the sentinel below
    _mm_prefetch(p, _MM_HINT_T0), _mm_prefetch(p + 64, _MM_HINT_T0), _mm_prefetch(p + 128, _MM_HINT_T0),
        _mm_prefetch(p + 192, _MM_HINT_T0);
  };
  const auto start = [&](Lane& l) {
    const snell::Ray& ray = rays[next];
    l.ray = &ray, l.out = &hits[next];
    ++next;
    const Vec3d& o = ray.origin;
    const Vec3d& d = ray.direction;
    double o_norm = 0;
    for (int a = 0; a < 3; ++a) {
      const double rel = o[a] - anchor_[a];
      o_norm = std::max(o_norm, std::abs(rel));
      l.of[a] = static_cast<float>(rel);
      l.df[a] = static_cast<float>(d[a]);
      l.inv[a] = 1.0f / l.df[a];
      l.near_off[a] = (l.inv[a] >= 0 ? 0 : 24) + 8 * a;
      l.far_off[a] = (l.inv[a] >= 0 ? 24 : 0) + 8 * a;
    }
    const double M = radius_ + o_norm, d1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
    l.bound = static_cast<float>(wide_bound_scale * d1 * M * M);
    l.kstep = static_cast<float>(wide_kstep * d1 * M);
    l.d1 = d1, l.o_norm = o_norm;
    for (int a = 0; a < 3; ++a) l.o_rel[a] = o[a] - anchor_[a], l.dd[a] = d[a];
    l.tmin = round_down(ray.t_min), l.tmax = round_up(ray.t_max);
    l.bound_key = fkey(l.tmax) | 7;
    l.best.reset();
    l.stage = 0;
    l.top = 2;  // stack[0] a sentinel (the root, never popped), stack[1] the root
    l.stack[0] = {0, 0};
    l.stack[1] = {0, fkey(l.tmin) & ~7};
    prefetch_top(l);
  };
  std::size_t live = std::min(kLanes, rays.size());
  for (std::size_t i = 0; i < kLanes; ++i) lanes[i].ray = nullptr, lanes[i].top = 1, lanes[i].stage = 0;
  for (std::size_t i = 0; i < live; ++i) start(lanes[i]);
  const __m256 shrink = _mm256_set1_ps(1 - 0x1p-20f), grow = _mm256_set1_ps(1 + 0x1p-20f);
  const __m256i slots = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  std::size_t i = kLanes - 1;
  while (live > 0) {
    i = (i + 1) & (kLanes - 1);
    Lane& l = lanes[i];
    if (l.stage != 0) {
      const Block& B = blocks_[l.pblock];
      if (l.stage == 1) {  // the survivors' corner indices are in cache: fetch their vertices
        for (unsigned m = l.pending; m != 0; m &= m - 1) {
          const auto& F = mesh_.faces[B.face[std::countr_zero(m)]];
          _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[0]]), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[1]]), _MM_HINT_T0);
          _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[2]]), _MM_HINT_T0);
        }
        l.stage = 2;
        continue;
      }
      for (unsigned m = l.pending; m != 0; m &= m - 1) {
        const unsigned lane = static_cast<unsigned>(std::countr_zero(m));
        const std::uint32_t face = B.face[lane];
        if (no_cert) {  // an upper bound: no certified test, t from the float corners
          const float pa = l.sp[0][lane], pb = l.sp[1][lane], pc = l.sp[2][lane];
          if (!((pa > 0 && pb > 0 && pc > 0) || (pa < 0 && pb < 0 && pc < 0))) continue;
          float q[3][3];
          for (int c = 0; c < 3; ++c)
            for (int ax = 0; ax < 3; ++ax) q[c][ax] = B.q[c][ax][lane] * B.step + (B.origin[ax] - l.of[ax]);
          const float e1[3] = {q[1][0] - q[0][0], q[1][1] - q[0][1], q[1][2] - q[0][2]};
          const float e2[3] = {q[2][0] - q[0][0], q[2][1] - q[0][1], q[2][2] - q[0][2]};
          const float n[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
          const float t = (q[0][0] * n[0] + q[0][1] * n[1] + q[0][2] * n[2]) / (l.df[0] * n[0] + l.df[1] * n[1] + l.df[2] * n[2]);
          if (!(t > l.tmin) || t > l.tmax) continue;
          snell::Hit hh;
          hh.face = face, hh.t = t;
          l.best = hh, l.best_face = face;
          l.tmax = t;
          l.bound_key = fkey(l.tmax) | 7;
          continue;
        }
        const snell::detail::ScreenedEdges* se = nullptr;
        if (reuse_edges) {
          screened.ab[lane] = l.sp[0][lane], screened.bc[lane] = l.sp[1][lane], screened.ca[lane] = l.sp[2][lane];
          screened.bound = l.sbound;
          se = &screened;
        }
        const std::optional<snell::Hit> h = snell::detail::intersect_without_point(*l.ray, mesh_, face, mesh_.faces[face], se, lane);
        if (h && (!l.best || snell::nearer(*l.ray, mesh_, *h, *l.best))) {
          l.best = h;
          l.best_face = face;
          l.tmax = std::min(l.tmax, round_up(h->t + h->t_error));
          l.bound_key = fkey(l.tmax) | 7;
        }
      }
      l.stage = 0;
      continue;
    }
    bool stepped = false;
    while (l.top > 1 && !stepped) {
      const SEntry e = l.stack[--l.top];
      if (e.key > l.bound_key) continue;
      prefetch_top(l);
      stepped = true;
      if (!(e.ref & kLeafBit)) {
        const WNode& n = nodes_[e.ref];
        const float* base = &n.box[0][0][0];
        __m256 t0 = _mm256_broadcast_ss(&l.tmin), t1 = _mm256_broadcast_ss(&l.tmax);
        for (int a = 0; a < 3; ++a) {
          const __m256 O = _mm256_broadcast_ss(&l.of[a]), I = _mm256_broadcast_ss(&l.inv[a]);
          t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(base + l.near_off[a]), O), I), t0);
          t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(base + l.far_off[a]), O), I), t1);
        }
        const __m256 en = _mm256_min_ps(_mm256_mul_ps(t0, shrink), _mm256_mul_ps(t0, grow));
        const __m256 ex = _mm256_max_ps(_mm256_mul_ps(t1, grow), _mm256_mul_ps(t1, shrink));
        const __m256i met = _mm256_castps_si256(_mm256_cmp_ps(en, ex, _CMP_LE_OQ));
        const __m256i b = _mm256_castps_si256(en);
        const __m256i dk = _mm256_xor_si256(b, _mm256_srli_epi32(_mm256_srai_epi32(b, 31), 1));
        const __m256i key_met = _mm256_or_si256(_mm256_and_si256(dk, _mm256_set1_epi32(~7)), slots);
        const __m256i key_unmet = _mm256_or_si256(_mm256_set1_epi32(std::numeric_limits<std::int32_t>::min()), slots);
        const __m256i key = sort8_descending(_mm256_blendv_epi8(key_unmet, key_met, met));
        const __m256i ref = _mm256_load_si256(reinterpret_cast<const __m256i*>(n.ref));
        const __m256i sref = _mm256_permutevar8x32_epi32(ref, key);
        const __m256i lo = _mm256_unpacklo_epi32(sref, key), hi = _mm256_unpackhi_epi32(sref, key);
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(&l.stack[l.top]), _mm256_permute2x128_si256(lo, hi, 0x20));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(&l.stack[l.top + 4]), _mm256_permute2x128_si256(lo, hi, 0x31));
        l.top += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(_mm256_movemask_ps(_mm256_castsi256_ps(met)))));
        prefetch_top(l);
      } else {
        const std::uint32_t block = (e.ref & ~kLeafBit) >> 3;
        const Block& B = blocks_[block];
        const unsigned count = (e.ref & 7) + 1;
        const __m256 S = _mm256_broadcast_ss(&B.step);
        const __m256 D[3] = {_mm256_broadcast_ss(&l.df[0]), _mm256_broadcast_ss(&l.df[1]), _mm256_broadcast_ss(&l.df[2])};
        __m256 p0, p1, p2;
        float eb;
        if (w_form) {
          // P(a, b) = d.((a - o) x (b - o)) = d.(alpha x beta) + (alpha - beta).(w x d), alpha = a - c,
          // beta = b - c, w = c - o (c: the block's origin). alpha = q s exactly (to within the
          // quantisation eps), alpha - beta exactly; n = w x d is small for a ray near the block.
          constexpr double u = 0x1p-24;
          const double w0 = double(B.origin[0]) - l.o_rel[0], w1 = double(B.origin[1]) - l.o_rel[1],
                       w2 = double(B.origin[2]) - l.o_rel[2];
          const double n0 = w1 * l.dd[2] - w2 * l.dd[1], n1 = w2 * l.dd[0] - w0 * l.dd[2], n2 = w0 * l.dd[1] - w1 * l.dd[0];
          const __m256 N[3] = {_mm256_set1_ps(static_cast<float>(n0)), _mm256_set1_ps(static_cast<float>(n1)),
                               _mm256_set1_ps(static_cast<float>(n2))};
          const double sd = B.step, A = 32768 * sd, eps = 0.5 * sd + 0x1p-52 * radius_;
          const double W = std::max({std::abs(w0), std::abs(w1), std::abs(w2)});
          const double n_1 = std::abs(n0) + std::abs(n1) + std::abs(n2);
          const double bound = l.d1 * (4 * A * eps + 2 * eps * eps + 13 * u * A * A) + n_1 * (2 * eps + 12 * u * A) +
                               4 * A * l.d1 * 0x1p-49 * (l.o_norm + W);
          eb = static_cast<float>(bound * (1 + 0x1p-16));
          __m256 Al[3][3];
          for (int c = 0; c < 3; ++c)
            for (int ax = 0; ax < 3; ++ax)
              Al[c][ax] = _mm256_mul_ps(_mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(B.q[c][ax])))), S);
          const auto edge = [&](const __m256(&P)[3], const __m256(&Q)[3]) {
            const __m256 cx = _mm256_fmsub_ps(P[1], Q[2], _mm256_mul_ps(P[2], Q[1]));
            const __m256 cy = _mm256_fmsub_ps(P[2], Q[0], _mm256_mul_ps(P[0], Q[2]));
            const __m256 cz = _mm256_fmsub_ps(P[0], Q[1], _mm256_mul_ps(P[1], Q[0]));
            const __m256 t1 = _mm256_fmadd_ps(D[2], cz, _mm256_fmadd_ps(D[1], cy, _mm256_mul_ps(D[0], cx)));
            const __m256 t2 = _mm256_fmadd_ps(_mm256_sub_ps(P[2], Q[2]), N[2],
                                              _mm256_fmadd_ps(_mm256_sub_ps(P[1], Q[1]), N[1], _mm256_mul_ps(_mm256_sub_ps(P[0], Q[0]), N[0])));
            return _mm256_add_ps(t1, t2);
          };
          p0 = edge(Al[0], Al[1]), p1 = edge(Al[1], Al[2]), p2 = edge(Al[2], Al[0]);
        } else {
        __m256 base[3];
        float base_s[3];
        for (int a = 0; a < 3; ++a) base_s[a] = B.origin[a] - l.of[a], base[a] = _mm256_set1_ps(base_s[a]);
        __m256 X[3][3];
        for (int c = 0; c < 3; ++c)
          for (int a = 0; a < 3; ++a) {
            const __m256 qf = _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(B.q[c][a]))));
            X[c][a] = _mm256_fmadd_ps(qf, S, base[a]);
          }
        const auto edge = [&](const __m256(&P)[3], const __m256(&Q)[3]) {
          const __m256 cx = _mm256_fmsub_ps(P[1], Q[2], _mm256_mul_ps(P[2], Q[1]));
          const __m256 cy = _mm256_fmsub_ps(P[2], Q[0], _mm256_mul_ps(P[0], Q[2]));
          const __m256 cz = _mm256_fmsub_ps(P[0], Q[1], _mm256_mul_ps(P[1], Q[0]));
          return _mm256_fmadd_ps(D[2], cz, _mm256_fmadd_ps(D[1], cy, _mm256_mul_ps(D[0], cx)));
        };
        if (per_block_bound) {
          constexpr double u = 0x1p-24;
          const double sd = B.step;
          const double mb = std::max({std::abs(double(base_s[0])), std::abs(double(base_s[1])), std::abs(double(base_s[2]))}) + 32769 * sd;
          const double delta = 0.5 * sd + u * (l.o_norm + 2 * mb + 32768 * sd) * (1 + 0x1p-20);
          const double m = mb + delta;
          eb = static_cast<float>(l.d1 * (11 * u * m * m + 4 * m * delta + 2 * delta * delta) * (1 + 0x1p-16));
        } else {
          eb = std::fma(B.step, l.kstep, l.bound);
        }
        p0 = edge(X[0], X[1]), p1 = edge(X[1], X[2]), p2 = edge(X[2], X[0]);
        }
        const __m256 E = _mm256_set1_ps(eb), mE = _mm256_set1_ps(-eb);
        const __m256 pos = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(p0, E, _CMP_GT_OQ), _mm256_cmp_ps(p1, E, _CMP_GT_OQ)),
                                        _mm256_cmp_ps(p2, E, _CMP_GT_OQ));
        const __m256 neg = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(p0, mE, _CMP_LT_OQ), _mm256_cmp_ps(p1, mE, _CMP_LT_OQ)),
                                        _mm256_cmp_ps(p2, mE, _CMP_LT_OQ));
        const unsigned maybe = ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_and_ps(pos, neg))) & ((1u << count) - 1);
        if (maybe) {
          certified_ += static_cast<std::size_t>(std::popcount(maybe));
          if (reuse_edges) {
            _mm256_store_ps(l.sp[0], p0), _mm256_store_ps(l.sp[1], p1), _mm256_store_ps(l.sp[2], p2);
            l.sbound = eb;
          }
          if (one_stage) {
            for (unsigned m = maybe; m != 0; m &= m - 1) {
              const auto& F = mesh_.faces[B.face[std::countr_zero(m)]];
              _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[0]]), _MM_HINT_T0);
              _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[1]]), _MM_HINT_T0);
              _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[2]]), _MM_HINT_T0);
            }
            l.pending = maybe, l.pblock = block, l.stage = 2;
          } else {
            for (unsigned m = maybe; m != 0; m &= m - 1)
              _mm_prefetch(reinterpret_cast<const char*>(&mesh_.faces[B.face[std::countr_zero(m)]]), _MM_HINT_T0);
            l.pending = maybe, l.pblock = block, l.stage = 1;
          }
        }
      }
    }
    if (stepped) continue;
    if (!l.ray) continue;
    if (l.best && !no_cert) snell::detail::complete_point(*l.ray, mesh_, *l.best, mesh_.faces[l.best_face]);
    *l.out = l.best;
    if (next < rays.size()) {
      start(l);
    } else {
      l.ray = nullptr;
      --live;
    }
  }
}

template <std::size_t kLanes>
void Wide::first_hits_branchy(std::span<const snell::Ray> rays, std::span<std::optional<snell::Hit>> hits) const {
  struct SEntry {
    std::uint32_t ref;
    float t;
  };
  struct Lane {
    const snell::Ray* ray;
    std::optional<snell::Hit>* out;
    float of[3], inv[3], df[3];
    int near_off[3], far_off[3];
    float bound, kstep, tmin, tmax;
    std::optional<snell::Hit> best;
    std::uint32_t best_face;
    std::uint32_t cur;
    unsigned stage;    // 0 traverse; 1 survivors' faces fetched; 2 their vertices fetched
    unsigned pending;  // survivors' lanes in block pblock
    std::uint32_t pblock;
    int top;
    SEntry stack[96];
  };
  std::array<Lane, kLanes> lanes;
  std::size_t next = 0;
  const auto prefetch = [&](std::uint32_t ref) {
    const char* p = (ref & kLeafBit) ? reinterpret_cast<const char*>(&blocks_[(ref & ~kLeafBit) >> 3])
                                     : reinterpret_cast<const char*>(&nodes_[ref]);
    _mm_prefetch(p, _MM_HINT_T0), _mm_prefetch(p + 64, _MM_HINT_T0), _mm_prefetch(p + 128, _MM_HINT_T0);
    if (!(ref & kLeafBit)) _mm_prefetch(p + 192, _MM_HINT_T0);
  };
  const auto start = [&](Lane& l) {
    const snell::Ray& ray = rays[next];
    l.ray = &ray, l.out = &hits[next];
    ++next;
    const Vec3d& o = ray.origin;
    const Vec3d& d = ray.direction;
    double o_norm = 0;
    for (int a = 0; a < 3; ++a) {
      const double rel = o[a] - anchor_[a];
      o_norm = std::max(o_norm, std::abs(rel));
      l.of[a] = static_cast<float>(rel);
      l.df[a] = static_cast<float>(d[a]);
      l.inv[a] = 1.0f / l.df[a];
      l.near_off[a] = (l.inv[a] >= 0 ? 0 : 24) + 8 * a;
      l.far_off[a] = (l.inv[a] >= 0 ? 24 : 0) + 8 * a;
    }
    const double M = radius_ + o_norm, d1 = std::abs(d.x) + std::abs(d.y) + std::abs(d.z);
    l.bound = static_cast<float>(wide_bound_scale * d1 * M * M);
    l.kstep = static_cast<float>(wide_kstep * d1 * M);
    l.tmin = round_down(ray.t_min), l.tmax = round_up(ray.t_max);
    l.best.reset();
    l.cur = 0, l.top = 0, l.stage = 0;
    prefetch(0);
  };
  std::size_t live = std::min(kLanes, rays.size());
  for (std::size_t i = 0; i < kLanes; ++i) lanes[i].ray = nullptr;
  for (std::size_t i = 0; i < live; ++i) start(lanes[i]);
  const __m256 shrink = _mm256_set1_ps(1 - 0x1p-20f), grow = _mm256_set1_ps(1 + 0x1p-20f);
  std::size_t i = kLanes - 1;
  while (live > 0) {
    i = (i + 1) & (kLanes - 1);
    Lane& l = lanes[i];
    if (!l.ray) continue;
    const std::uint32_t cur = l.cur;
    if (l.stage == 1) {  // the survivors' corner indices are in cache: fetch their vertices
      const Block& B = blocks_[l.pblock];
      for (unsigned m = l.pending; m != 0; m &= m - 1) {
        const auto& F = mesh_.faces[B.face[std::countr_zero(m)]];
        _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[0]]), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[1]]), _MM_HINT_T0);
        _mm_prefetch(reinterpret_cast<const char*>(&mesh_.vertices[F[2]]), _MM_HINT_T0);
      }
      l.stage = 2;
      continue;
    }
    if (l.stage == 2) {  // certify the survivors
      const Block& B = blocks_[l.pblock];
      for (unsigned m = l.pending; m != 0; m &= m - 1) {
        const std::uint32_t face = B.face[std::countr_zero(m)];
        const std::optional<snell::Hit> h = snell::detail::intersect_without_point(*l.ray, mesh_, face, mesh_.faces[face]);
        if (h && (!l.best || snell::nearer(*l.ray, mesh_, *h, *l.best))) {
          l.best = h;
          l.best_face = face;
          l.tmax = std::min(l.tmax, round_up(h->t + h->t_error));
        }
      }
      l.stage = 0;
    } else if (!(cur & kLeafBit)) {
      const float* base = &nodes_[cur].box[0][0][0];
      __m256 t0 = _mm256_broadcast_ss(&l.tmin), t1 = _mm256_broadcast_ss(&l.tmax);
      for (int a = 0; a < 3; ++a) {
        const __m256 O = _mm256_broadcast_ss(&l.of[a]), I = _mm256_broadcast_ss(&l.inv[a]);
        t0 = _mm256_max_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(base + l.near_off[a]), O), I), t0);
        t1 = _mm256_min_ps(_mm256_mul_ps(_mm256_sub_ps(_mm256_load_ps(base + l.far_off[a]), O), I), t1);
      }
      const __m256 e = _mm256_min_ps(_mm256_mul_ps(t0, shrink), _mm256_mul_ps(t0, grow));
      const __m256 x = _mm256_max_ps(_mm256_mul_ps(t1, grow), _mm256_mul_ps(t1, shrink));
      unsigned mask = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(e, x, _CMP_LE_OQ)));
      if (mask != 0) {
        const std::uint32_t* ref = nodes_[cur].ref;
        const unsigned a = static_cast<unsigned>(std::countr_zero(mask));
        mask &= mask - 1;
        if (mask == 0) {
          l.cur = ref[a];
          prefetch(l.cur);
          continue;
        }
        alignas(32) float dist[8];
        _mm256_store_ps(dist, e);
        const unsigned b = static_cast<unsigned>(std::countr_zero(mask));
        mask &= mask - 1;
        if (mask == 0) {
          if (dist[a] <= dist[b]) {
            l.stack[l.top++] = {ref[b], dist[b]};
            l.cur = ref[a];
          } else {
            l.stack[l.top++] = {ref[a], dist[a]};
            l.cur = ref[b];
          }
          prefetch(l.cur);
          continue;
        }
        const int base_top = l.top;
        l.stack[l.top++] = {ref[a], dist[a]};
        l.stack[l.top++] = {ref[b], dist[b]};
        for (; mask != 0; mask &= mask - 1) {
          const unsigned c = static_cast<unsigned>(std::countr_zero(mask));
          l.stack[l.top++] = {ref[c], dist[c]};
        }
        for (int j0 = base_top + 1; j0 < l.top; ++j0) {
          const SEntry v = l.stack[j0];
          int j = j0;
          for (; j > base_top && l.stack[j - 1].t < v.t; --j) l.stack[j] = l.stack[j - 1];
          l.stack[j] = v;
        }
        l.cur = l.stack[--l.top].ref;
        prefetch(l.cur);
        continue;
      }
    } else {
      const std::uint32_t block = (cur & ~kLeafBit) >> 3;
      const Block& B = blocks_[block];
      const unsigned count = (cur & 7) + 1;
      const __m256 S = _mm256_broadcast_ss(&B.step);
      __m256 base[3];
      for (int a = 0; a < 3; ++a) base[a] = _mm256_set1_ps(B.origin[a] - l.of[a]);
      const __m256 D[3] = {_mm256_broadcast_ss(&l.df[0]), _mm256_broadcast_ss(&l.df[1]), _mm256_broadcast_ss(&l.df[2])};
      __m256 X[3][3];
      for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a) {
          const __m256 qf = _mm256_cvtepi32_ps(_mm256_cvtepi16_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(B.q[c][a]))));
          X[c][a] = _mm256_fmadd_ps(qf, S, base[a]);
        }
      const auto edge = [&](const __m256(&P)[3], const __m256(&Q)[3]) {
        const __m256 cx = _mm256_fmsub_ps(P[1], Q[2], _mm256_mul_ps(P[2], Q[1]));
        const __m256 cy = _mm256_fmsub_ps(P[2], Q[0], _mm256_mul_ps(P[0], Q[2]));
        const __m256 cz = _mm256_fmsub_ps(P[0], Q[1], _mm256_mul_ps(P[1], Q[0]));
        return _mm256_fmadd_ps(D[2], cz, _mm256_fmadd_ps(D[1], cy, _mm256_mul_ps(D[0], cx)));
      };
      const float eb = std::fma(B.step, l.kstep, l.bound);
      const __m256 E = _mm256_set1_ps(eb), mE = _mm256_set1_ps(-eb);
      const __m256 p0 = edge(X[0], X[1]), p1 = edge(X[1], X[2]), p2 = edge(X[2], X[0]);
      const __m256 pos = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(p0, E, _CMP_GT_OQ), _mm256_cmp_ps(p1, E, _CMP_GT_OQ)),
                                      _mm256_cmp_ps(p2, E, _CMP_GT_OQ));
      const __m256 neg = _mm256_or_ps(_mm256_or_ps(_mm256_cmp_ps(p0, mE, _CMP_LT_OQ), _mm256_cmp_ps(p1, mE, _CMP_LT_OQ)),
                                      _mm256_cmp_ps(p2, mE, _CMP_LT_OQ));
      const unsigned maybe = ~static_cast<unsigned>(_mm256_movemask_ps(_mm256_and_ps(pos, neg))) & ((1u << count) - 1);
      if (maybe) {
        certified_ += static_cast<std::size_t>(std::popcount(maybe));
        for (unsigned m = maybe; m != 0; m &= m - 1)
          _mm_prefetch(reinterpret_cast<const char*>(&mesh_.faces[B.face[std::countr_zero(m)]]), _MM_HINT_T0);
        l.pending = maybe, l.pblock = block, l.stage = 1;
        continue;
      }
    }
    // pop
    bool popped = false;
    while (l.top > 0) {
      const SEntry s = l.stack[--l.top];
      if (s.t <= l.tmax) {
        l.cur = s.ref;
        prefetch(l.cur);
        popped = true;
        break;
      }
    }
    if (popped) continue;
    if (l.best) snell::detail::complete_point(*l.ray, mesh_, *l.best, mesh_.faces[l.best_face]);
    *l.out = l.best;
    if (next < rays.size()) {
      start(l);
    } else {
      l.ray = nullptr;
      --live;
    }
  }
}

double cpu_now() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) {
  const int k = argc > 1 ? std::atoi(argv[1]) : 5;
  const std::size_t n = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1'000'000;
  const int rounds = argc > 3 ? std::atoi(argv[3]) : 3;
  const int max_leaf = argc > 4 ? std::atoi(argv[4]) : 8;
  const double face_cost = argc > 5 ? std::atof(argv[5]) : 1.0;
  const char* only = argc > 6 ? argv[6] : "";
  const snell::TriangleMesh mesh = snell::icosphere(k);
  const snell::Bvh bvh(mesh);
  const Wide wide(mesh, max_leaf, face_cost);
  wide.histogram();
  auto embree = snell::bench::make_embree_engine(true);
  embree->build(mesh);
  std::printf("icosphere %d: %zu faces; snell %.1f B/tri; wide %zu nodes, %zu blocks, %.1f B/tri; embree robust %.1f B/tri\n", k,
              mesh.faces.size(), double(bvh.memory_bytes()) / double(mesh.faces.size()), wide.node_count(),
              wide.block_count(), double(wide.bytes()) / double(mesh.faces.size()),
              double(embree->bytes()) / double(mesh.faces.size()));
  std::vector<snell::bench::Ray> rays = snell::bench::incoherent_rays(n);
  const std::size_t distinct = argc > 7 ? std::strtoull(argv[7], nullptr, 10) : 0;
  if (distinct > 0)
    for (std::size_t i = distinct; i < rays.size(); ++i) rays[i] = rays[i % distinct];
  const double bound_scale = argc > 8 ? std::atof(argv[8]) : 0x1p-18;
  wide_bound_scale = bound_scale;
  std::vector<snell::Ray> q;
  for (const auto& r : rays) q.push_back({r.o, r.d});
  // Agreement: the prototype against snell's first_hits, face and t to the bit.
  if (!*only || std::strchr(only, 'a')) {
    std::vector<std::optional<snell::Hit>> ref(q.size()), lw(q.size());
    bvh.first_hits(q, ref);
    wide.first_hits<8>(q, lw);
    std::size_t diff = 0, hits = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      hits += lw[i].has_value();
      if (lw[i].has_value() != ref[i].has_value() || (lw[i] && (lw[i]->face != ref[i]->face || lw[i]->t != ref[i]->t))) ++diff;
    }
    std::printf("agreement: %zu of %zu differ; %zu hits; %.3f faces certified a ray\n", diff, q.size(), hits,
                double(wide.certified_) / double(q.size()));
  }
  constexpr int kMethods = 4;
  std::vector<double> best(kMethods, 0);
  std::vector<std::vector<double>> all(kMethods);
  const char* names[kMethods] = {"snell first_hits (batch)", "embree robust rtcIntersect1", "wide branch-free (8 lanes)",
                                 "wide branchy (8 lanes)"};
  std::vector<std::optional<snell::Hit>> out(512);
  for (int r = 0; r < rounds; ++r) {
    for (int m = 0; m < kMethods; ++m) {
      if (*only && !std::strchr(only, '0' + m)) continue;
      std::size_t hits = 0;
      const double c0 = cpu_now();
      if (m == 1) {
        for (const auto& x : rays) hits += embree->first_hit(x.o, x.d).has_value();
      } else {
        for (std::size_t b = 0; b < q.size(); b += 512) {
          const std::size_t len = std::min<std::size_t>(512, q.size() - b);
          const std::span<const snell::Ray> in(q.data() + b, len);
          const std::span<std::optional<snell::Hit>> o(out.data(), len);
          if (m == 0) bvh.first_hits(in, o);
          else if (m == 2) wide.first_hits<8>(in, o);
          else wide.first_hits_branchy<8>(in, o);
          for (std::size_t j = 0; j < len; ++j) hits += out[j].has_value();
        }
      }
      const double mr = double(q.size()) / (cpu_now() - c0) * 1e-6;
      best[m] = std::max(best[m], mr);
      all[m].push_back(mr);
      if (hits == 0) std::printf("?");
    }
  }
  for (int m = 0; m < kMethods; ++m) {
    if (all[m].empty()) continue;
    std::sort(all[m].begin(), all[m].end());
    std::printf("%-30s best %.3f median %.3f Mrays/s; best / embree robust %.2f\n", names[m], best[m],
                all[m][all[m].size() / 2], best[1] > 0 ? best[m] / best[1] : 0.0);
  }
}
