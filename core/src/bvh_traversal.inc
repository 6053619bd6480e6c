// core/src/bvh_traversal.inc — the loops of the Bvh's queries, included by bvh.cpp once per
// instruction set it compiles them for (no include guard): in namespace baseline with
// SNELL_BVH_AVX2 0, and, with GCC on x86-64, in namespace v3 with SNELL_BVH_AVX2 1 under
// `#pragma GCC target("arch=x86-64-v3")`, which Bvh uses where the CPU has AVX2. Only what must
// be compiled for the loop's instruction set is here: the loops, the push, whose box test and
// child addresses the v3 copy writes in AVX2, and a leaf's visit, whose screening it writes in
// AVX2 too (a function for AVX2 cannot be inlined into one compiled without it, and the
// preprocessor does not see the pragma's target in C++). The helpers they inline (slab_ray,
// prefetch_top, detail::faces_maybe_crossed, …) are in bvh.cpp, once. The two
// copies give the same answers to the bit (mesh_robustness_test compares them; intersect_test's
// Bvh tests run on each).

#if SNELL_BVH_AVX2
// box_hits in one AVX2 vector of four doubles (x86-64-v3): the same operations, in the same
// order, on each lane, so the same entry distances and mask to the bit (maxpd and minpd return
// the second operand on a NaN at either width; _CMP_LE_OQ is cmplepd's predicate). A tenth of
// first_hits' instructions on icosphere 5, against box_hits compiled for x86-64-v3 (cachegrind:
// 3,731 against 4,110 a ray; the baseline loop 4,470).
template <class NodeT>
[[gnu::always_inline]] inline unsigned box_hits_avx2(const NodeT& n, const SlabRay& r, double t_bound,
                                                     double (&t_enter)[4]) {
  constexpr double kShrink = 1 - 2 * gamma3, kGrow = 1 + 2 * gamma3;
  __m256d t0 = _mm256_set1_pd(-std::numeric_limits<double>::infinity());
  __m256d t1 = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < 3; ++i) {
    const __m256d on = _mm256_broadcast_sd(&r.o_near[i]), of = _mm256_broadcast_sd(&r.o_far[i]);
    const __m256d inv = _mm256_broadcast_sd(&r.inv[i]);
    const __m256d near = _mm256_cvtps_pd(_mm_load_ps(box_row(n, r.near_row[i])));
    const __m256d far = _mm256_cvtps_pd(_mm_load_ps(box_row(n, r.far_row[i])));
    t0 = _mm256_max_pd(_mm256_mul_pd(_mm256_sub_pd(near, on), inv), t0);  // a NaN leaves t0
    t1 = _mm256_min_pd(_mm256_mul_pd(_mm256_sub_pd(far, of), inv), t1);
  }
  const __m256d shrink = _mm256_set1_pd(kShrink), grow = _mm256_set1_pd(kGrow);
  __m256d e = _mm256_min_pd(_mm256_mul_pd(t0, shrink), _mm256_mul_pd(t0, grow));
  __m256d x = _mm256_max_pd(_mm256_mul_pd(t1, grow), _mm256_mul_pd(t1, shrink));
  e = _mm256_max_pd(e, _mm256_broadcast_sd(&r.t_min));
  x = _mm256_min_pd(x, _mm256_set1_pd(t_bound));
  _mm256_store_pd(t_enter, e);
  return static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(e, x, _CMP_LE_OQ)));
}
#endif

// Tests node n's four boxes and pushes the children the ray may meet far to near (the nearest is
// popped next), and fetches the nearest's lines. Without branches: which children a ray meets,
// and in what order, is as good as random, and an insertion sort and its loops mispredicted 13
// times a ray (cachegrind, icosphere 5). The order comes from kPushOrders (the distances
// compared in float: rounding keeps their order or makes two equal), each child's place from
// kPushPlaces; all four children are written, the unmet ones to a scratch place above the met,
// and the stack top moves past the met ones only.
template <class NodeT, class LeafFaceT>
[[gnu::always_inline]] inline void push_children(const NodeT& n, const SlabRay& r, double t_bound,
                                                 const NodeT* nodes, const LeafFaceT* leaf_faces,
                                                 Entry* stack, std::size_t& top) {
  alignas(32) double t[4];
#if SNELL_BVH_AVX2
  unsigned mask = box_hits_avx2(n, r, t_bound, t);
#else
  unsigned mask = box_hits(n, r, t_bound, t);
#endif
  // An empty slot (first = count = 0: node 0, the root, is nobody's child) is missed by every
  // ray whose origin bracket is finite; one at ±1e308 from the anchor could see NaN there.
  // The distances are compared in float, so that one SSE comparison makes four of the six.
#if defined(__SSE2__) && UINTPTR_MAX == UINT64_MAX
  const __m128i first = _mm_load_si128(reinterpret_cast<const __m128i*>(n.first));
  const __m128i count = _mm_load_si128(reinterpret_cast<const __m128i*>(n.count));
  const __m128i zero = _mm_setzero_si128();
  mask &= ~static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(_mm_or_si128(first, count), zero))));
  const __m128d t01 = _mm_load_pd(&t[0]), t23 = _mm_load_pd(&t[2]);
  const __m128 tf = _mm_movelh_ps(_mm_cvtpd_ps(t01), _mm_cvtpd_ps(t23));
  const unsigned next = static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(tf, _mm_shuffle_ps(tf, tf, 0x39))));
  const unsigned across = static_cast<unsigned>(_mm_movemask_ps(_mm_cmpgt_ps(tf, _mm_shuffle_ps(tf, tf, 0x4e))));
  const unsigned places = kPushPlaces[next | (across & 3) << 4 | mask << 6];
  // Each child's address, by masks: nodes + first, or (count > 0; counts are below 2^31) the
  // leaf's faces, leaf_faces + first, in 64-bit lanes.
  static_assert(sizeof(NodeT) == 128 && sizeof(LeafFaceT) == 16);
  const __m128i leaf = _mm_cmpgt_epi32(count, zero);
  const auto base = [](const void* p) { return static_cast<long long>(reinterpret_cast<std::uintptr_t>(p)); };
#if SNELL_BVH_AVX2
  // All four in one vector: the base chosen by the mask, the index scaled by a shift of 7 or 4
  // (a third of the SSE2 selection's instructions).
  const __m256i leaf4 = _mm256_cvtepi32_epi64(leaf);
  const __m256i shift = _mm256_sub_epi64(_mm256_set1_epi64x(7), _mm256_and_si256(leaf4, _mm256_set1_epi64x(3)));
  const __m256i at4 = _mm256_add_epi64(
      _mm256_blendv_epi8(_mm256_set1_epi64x(base(nodes)), _mm256_set1_epi64x(base(leaf_faces)), leaf4),
      _mm256_sllv_epi64(_mm256_cvtepu32_epi64(first), shift));
  const __m128i at01 = _mm256_castsi256_si128(at4), at23 = _mm256_extracti128_si256(at4, 1);
#else
  const __m128i node_base = _mm_set1_epi64x(base(nodes)), leaf_base = _mm_set1_epi64x(base(leaf_faces));
  const auto address = [&](__m128i first2, __m128i leaf2) {
    const __m128i node_at = _mm_add_epi64(node_base, _mm_slli_epi64(first2, 7));
    const __m128i leaf_at = _mm_add_epi64(leaf_base, _mm_slli_epi64(first2, 4));
    return _mm_or_si128(_mm_and_si128(leaf2, leaf_at), _mm_andnot_si128(leaf2, node_at));
  };
  const __m128i at01 = address(_mm_unpacklo_epi32(first, zero), _mm_unpacklo_epi32(leaf, leaf));
  const __m128i at23 = address(_mm_unpackhi_epi32(first, zero), _mm_unpackhi_epi32(leaf, leaf));
#endif
  // The four entries {at, count, t_enter} made in registers and each stored to its place.
  static_assert(sizeof(Entry) == 16 && offsetof(Entry, count) == 8 && offsetof(Entry, t_enter) == 12);
  const __m128i ct01 = _mm_unpacklo_epi32(count, _mm_castps_si128(tf)), ct23 = _mm_unpackhi_epi32(count, _mm_castps_si128(tf));
  const __m128i entry[4] = {_mm_unpacklo_epi64(at01, ct01), _mm_unpackhi_epi64(at01, ct01),
                            _mm_unpacklo_epi64(at23, ct23), _mm_unpackhi_epi64(at23, ct23)};
  for (std::size_t s = 0; s < 4; ++s)
    _mm_storeu_si128(reinterpret_cast<__m128i*>(&stack[top + ((places >> (3 * s)) & 7)]), entry[s]);
#else
  for (std::size_t s = 0; s < 4; ++s) mask &= ~(unsigned{(n.first[s] | n.count[s]) == 0} << s);
  const float f[4] = {static_cast<float>(t[0]), static_cast<float>(t[1]), static_cast<float>(t[2]),
                      static_cast<float>(t[3])};
  const unsigned next = unsigned{f[0] > f[1]} | unsigned{f[1] > f[2]} << 1 | unsigned{f[2] > f[3]} << 2 |
                        unsigned{f[3] > f[0]} << 3;
  const unsigned across = unsigned{f[0] > f[2]} | unsigned{f[1] > f[3]} << 1;
  const unsigned places = kPushPlaces[next | (across & 3) << 4 | mask << 6];
  for (std::size_t s = 0; s < 4; ++s) {
    const void* at = n.count[s] > 0 ? static_cast<const void*>(leaf_faces + n.first[s])
                                    : static_cast<const void*>(nodes + n.first[s]);
    stack[top + ((places >> (3 * s)) & 7)] = Entry{at, n.count[s], f[s]};
  }
#endif
  top += places >> 12;
  // The nearest met child's lines are fetched now (if none was met, the entry below's again:
  // harmless); the others' as the entry below each is popped.
  prefetch_top(stack, top);
}

#if SNELL_BVH_AVX2
static_assert(sizeof(Vec3d) == 3 * sizeof(double));
// detail::faces_maybe_crossed four faces at a time, in AVX2 vectors of four doubles: four
// faces' corners made into x, y and z vectors by 16-byte loads within each vertex and three
// unpacks (a masked 32-byte load of each vertex was 25 % slower, and an unmasked one would read
// past the last vertex); then each lane computes the scalar edge_value's operations in their
// order, so the same bits as the two-lane copy's.
template <class LeafFaceT>
[[gnu::always_inline]] inline std::uint32_t faces_maybe_crossed_avx2(const Ray& ray, double bound, const Vec3d* vertices,
                                                                     const LeafFaceT* faces, std::uint32_t count) {
  const Vec3d &o = ray.origin, &d = ray.direction;
  const __m256d o_[3] = {_mm256_set1_pd(o.x), _mm256_set1_pd(o.y), _mm256_set1_pd(o.z)};
  const __m256d dx = _mm256_set1_pd(d.x), dy = _mm256_set1_pd(d.y), dz = _mm256_set1_pd(d.z);
  const __m256d e = _mm256_set1_pd(bound), minus_e = _mm256_set1_pd(-bound);
  std::uint32_t mask = 0;
  for (std::uint32_t i = 0; i < count; i += 4) {
    // Lanes past the end repeat the last face; their bits are cleared below.
    const auto& F0 = faces[i].v;
    const auto& F1 = faces[std::min(i + 1, count - 1)].v;
    const auto& F2 = faces[std::min(i + 2, count - 1)].v;
    const auto& F3 = faces[std::min(i + 3, count - 1)].v;
    __m256d X[3][3];  // [corner][axis]: corner − o, a face per lane
    for (std::size_t c = 0; c < 3; ++c) {
      // Two 16-byte loads a corner, (x, y) and (y, z), faces 0 and 2 in one vector's halves and
      // 1 and 3 in another's; within each half an unpack then pairs the faces' x, y or z.
      const auto pair = [&](const double* lo, const double* hi) {
        return _mm256_insertf128_pd(_mm256_castpd128_pd256(_mm_loadu_pd(lo)), _mm_loadu_pd(hi), 1);
      };
      const Vec3d &a0 = vertices[F0[c]], &a1 = vertices[F1[c]], &a2 = vertices[F2[c]], &a3 = vertices[F3[c]];
      const __m256d xy02 = pair(&a0.x, &a2.x), xy13 = pair(&a1.x, &a3.x);
      const __m256d yz02 = pair(&a0.y, &a2.y), yz13 = pair(&a1.y, &a3.y);
      X[c][0] = _mm256_sub_pd(_mm256_unpacklo_pd(xy02, xy13), o_[0]);  // [x0 x1 | x2 x3]
      X[c][1] = _mm256_sub_pd(_mm256_unpackhi_pd(xy02, xy13), o_[1]);
      X[c][2] = _mm256_sub_pd(_mm256_unpackhi_pd(yz02, yz13), o_[2]);
    }
    const auto edge_value = [&](const __m256d (&A)[3], const __m256d (&B)[3]) {
      const __m256d cx = _mm256_sub_pd(_mm256_mul_pd(A[1], B[2]), _mm256_mul_pd(A[2], B[1]));
      const __m256d cy = _mm256_sub_pd(_mm256_mul_pd(A[2], B[0]), _mm256_mul_pd(A[0], B[2]));
      const __m256d cz = _mm256_sub_pd(_mm256_mul_pd(A[0], B[1]), _mm256_mul_pd(A[1], B[0]));
      return _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(dx, cx), _mm256_mul_pd(dy, cy)), _mm256_mul_pd(dz, cz));
    };
    const __m256d p_ab = edge_value(X[0], X[1]), p_bc = edge_value(X[1], X[2]), p_ca = edge_value(X[2], X[0]);
    const __m256d positive = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(p_ab, e, _CMP_GT_OQ), _mm256_cmp_pd(p_bc, e, _CMP_GT_OQ)),
                                          _mm256_cmp_pd(p_ca, e, _CMP_GT_OQ));
    const __m256d negative = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(p_ab, minus_e, _CMP_LT_OQ), _mm256_cmp_pd(p_bc, minus_e, _CMP_LT_OQ)),
                                          _mm256_cmp_pd(p_ca, minus_e, _CMP_LT_OQ));
    // A lane's bit is set unless both signs are certified: the face may be crossed.
    mask |= (~static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_and_pd(positive, negative))) & 15u) << i;
  }
  return count >= 32 ? mask : mask & ((1u << count) - 1);
}
#endif

// Calls visit(face) for each of a leaf's faces the ray may cross (the others are ruled out, 32 at
// a time, by the certified test's edge filter with the ray's screening bound:
// detail::faces_maybe_crossed, or its AVX2 copy above) until visit returns true; returns whether
// it did.
template <class LeafFaceT, class Visit>
[[gnu::always_inline]] inline bool visit_leaf(const Ray& ray, double screening_bound, const LeafFaceT* faces,
                                              std::uint32_t count, const Vec3d* vertices, Visit&& visit) {
  // Over the faces the screening kept (about one a ray), not over all: a loop over a leaf's
  // faces and a test of each one's bit mispredicted three times a ray.
  for (std::uint32_t base = 0; base < count; base += 32) {
    const std::uint32_t n = std::min<std::uint32_t>(32, count - base);
#if SNELL_BVH_AVX2
    std::uint32_t maybe = faces_maybe_crossed_avx2(ray, screening_bound, vertices, faces + base, n);
#else
    std::uint32_t maybe = detail::faces_maybe_crossed(ray, screening_bound, vertices, faces + base, n);
#endif
    for (; maybe != 0; maybe &= maybe - 1)
      if (visit(faces[base + static_cast<std::uint32_t>(std::countr_zero(maybe))])) return true;
  }
  return false;
}

// Visits the faces of every leaf whose box the ray may meet in (t_min, t_max], near to far;
// visit(face) may return true to stop (any hit); all_crossings never stops. first_hit has its
// own loop, first_hits below, which interleaves rays and lowers its bound as hits are found;
// both push and fetch alike. The tree is not empty.
template <class NodeT, class LeafFaceT, class Visit>
void traverse(const NodeT* nodes, const LeafFaceT* leaf_faces, const Vec3d* vertices, const Vec3d& anchor,
              double vertex_radius,
              const Ray& ray, Visit&& visit) {
  const double t_bound = ray.t_max;
  const SlabRay r = slab_ray(ray, anchor, vertex_radius);
  std::array<Entry, kStackSize> stack;
  std::size_t top = 0;
  stack[top++] = {nodes, 0, static_cast<float>(ray.t_min)};
  while (top > 0) {
    const Entry e = stack[--top];
    prefetch_top(stack.data(), top);
    if (e.count > 0) {
      const LeafFaceT* faces = static_cast<const LeafFaceT*>(e.at);
      prefetch_vertices(faces, e.count, vertices);
      if (visit_leaf(ray, r.screening_bound, faces, e.count, vertices, visit)) return;
      continue;
    }
    push_children(*static_cast<const NodeT*>(e.at), r, t_bound, nodes, leaf_faces, stack.data(), top);
  }
}

// Up to kLanes rays are traversed together (Bvh::first_hits: 8; Bvh::first_hit: 1, so that one ray's call
// does not reserve eight rays' stacks, ~38 KB), one step of each in turn: a step pops one node and
// pushes its children (prefetching them), or reads one leaf's face copies and prefetches their
// vertices, or tests those faces. Between a ray's prefetch and its use, the other rays' steps
// run, so one ray's cache misses overlap the others' work instead of stalling the core. Each ray
// keeps its own stack, bound and best hit; a finished ray's lane takes the next ray. The answers
// are those of the plain loop: the pruning is the same and the nearest hit is decided exactly.
// The tree is not empty.
template <std::size_t kLanes, class NodeT, class LeafFaceT>
void first_hits(const NodeT* nodes, const LeafFaceT* leaf_faces, const TriangleMesh& mesh, const Vec3d& anchor,
                double vertex_radius,
                std::span<const Ray> rays, std::span<std::optional<Hit>> hits) {
  struct Lane {
    const Ray* ray;
    std::optional<Hit>* out;
    SlabRay slabs;
    double t_bound;
    float t_bound_f;  // rounded to nearest, as the entries' distances (Entry)
    std::optional<Hit> best;
    const LeafFaceT* best_face;    // its corners: the mesh's copy is not in cache
    const LeafFaceT* leaf;        // a leaf whose vertices are being fetched,
    std::uint32_t leaf_count;     // or 0: none
    std::size_t top;
    Entry stack[kStackSize];
  };
  const std::size_t n_lanes = std::min(kLanes, rays.size());
  std::array<Lane, kLanes> lanes;
  std::size_t next = 0;
  const auto start = [&](Lane& l) {
    const Ray& ray = rays[next];
    l.ray = &ray, l.out = &hits[next];
    ++next;
    l.slabs = slab_ray(ray, anchor, vertex_radius);
    l.t_bound = ray.t_max, l.t_bound_f = static_cast<float>(ray.t_max);
    l.best.reset(), l.best_face = nullptr;
    l.leaf_count = 0;
    l.top = 0;
    l.stack[l.top++] = {nodes, 0, static_cast<float>(ray.t_min)};
  };
  for (Lane& l : lanes) l.ray = nullptr;  // a lane with no ray (fewer rays than lanes) is idle
  for (std::size_t i = 0; i < n_lanes; ++i) start(lanes[i]);
  std::size_t live = n_lanes;
  // The lanes in turn, round and round: one loop whose condition holds until the last ray is
  // done, and the next lane chosen without a branch (a loop over the eight lanes inside one over
  // rounds mispredicted its exit 1.6 times a ray).
  std::size_t i = n_lanes - 1;
  while (live > 0) {
    i = i + 1 == n_lanes ? 0 : i + 1;
    Lane& l = lanes[i];
    if (!l.ray) continue;
    if (l.leaf_count > 0) {  // the leaf's vertices were fetched a round ago: test its faces
      const Ray& ray = *l.ray;
      visit_leaf(ray, l.slabs.screening_bound, l.leaf, l.leaf_count, mesh.vertices.data(),
                 [&](const LeafFaceT& lf) {
                   const std::optional<Hit> h = detail::intersect_without_point(ray, mesh, lf.face, lf.v);
                   if (h && (!l.best || nearer(ray, mesh, *h, *l.best))) {
                     l.best = h;
                     l.best_face = &lf;
                     l.t_bound = std::min(ray.t_max, h->t + h->t_error);  // an upper bound on its t
                     l.t_bound_f = static_cast<float>(l.t_bound);
                   }
                   return false;
                 });
      l.leaf_count = 0;
      continue;
    }
    bool stepped = false;
    while (l.top > 0 && !stepped) {
      const Entry e = l.stack[--l.top];
      if (e.t_enter > l.t_bound_f) continue;  // t_bound shrank since it was pushed
      prefetch_top(l.stack, l.top);
      if (e.count > 0) {
        l.leaf = static_cast<const LeafFaceT*>(e.at), l.leaf_count = e.count;
        prefetch_vertices(l.leaf, l.leaf_count, mesh.vertices.data());
      } else {
        push_children(*static_cast<const NodeT*>(e.at), l.slabs, l.t_bound, nodes, leaf_faces, l.stack, l.top);
      }
      stepped = true;
    }
    if (stepped) continue;
    // The stack is empty: the ray is done.
    if (l.best) detail::complete_point(*l.ray, mesh, *l.best, l.best_face->v);
    *l.out = l.best;
    if (next < rays.size()) {
      start(l);
    } else {
      l.ray = nullptr;
      --live;
    }
  }
}
