// core/src/bvh_traversal.inc — the loops of the Bvh's queries, included by bvh.cpp once per
// instruction set it compiles them for (no include guard): in namespace baseline with
// SNELL_BVH_AVX2 0, and, with GCC on x86-64, in namespace v3 with SNELL_BVH_AVX2 1 under
// `#pragma GCC target("arch=x86-64-v3")`, which Bvh uses where the CPU has AVX2. Only what must
// be compiled for the loop's instruction set is here: the loops, the push, whose box test and
// sort the v3 copy writes in AVX2, and a leaf's visit, whose screening it writes in
// AVX2 too (a function for AVX2 cannot be inlined into one compiled without it, and the
// preprocessor does not see the pragma's target in C++). The helpers they inline (slab_ray,
// prefetch_top, detail::faces_maybe_crossed, …) are in bvh.cpp, once. The two
// copies give the same answers to the bit (mesh_robustness_test compares them; intersect_test's
// Bvh tests run on each).

#if SNELL_BVH_AVX2
// box_hits in one AVX2 vector of four doubles (x86-64-v3): the same operations, in the same
// order, on each lane, so the same entry distances and met boxes to the bit (maxpd and minpd return
// the second operand on a NaN at either width; _CMP_LE_OQ is cmplepd's predicate). A tenth of
// first_hits' instructions on icosphere 5, against box_hits compiled for x86-64-v3 (cachegrind:
// 3,731 against 4,110 a ray; the baseline loop 4,470).
template <class NodeT>
[[gnu::always_inline]] inline __m128i box_hits_avx2(const NodeT& n, const SlabRay& r, double t_bound,
                                                    __m256d& t_enter) {
  constexpr double kShrink = 1 - 2 * gamma3, kGrow = 1 + 2 * gamma3;
  const __m256d t_min = _mm256_broadcast_sd(&r.t_min), t_max = _mm256_set1_pd(t_bound);
  __m256d t0 = t_min, t1 = t_max;  // box_hits: the same as starting from ∓inf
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
  e = _mm256_max_pd(e, t_min);
  x = _mm256_min_pd(x, t_max);
  t_enter = e;
  // The comparison's four 64-bit masks as four 32-bit ones (each mask's low half).
  const __m256i met = _mm256_castpd_si256(_mm256_cmp_pd(e, x, _CMP_LE_OQ));
  return _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(met, _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6)));
}
#endif

// Tests node n's four boxes and pushes the children the ray may meet far to near (the nearest is
// popped next), and fetches the nearest's lines. Without branches: the four entries are made,
// their keys (Entry: the distance's key and the slot; an unmet child's the least, INT32_MIN and
// the slot) sorted in descending order (sort_descending), and all four stored from the stack
// top, which moves past the met ones only.
template <class NodeT>
[[gnu::always_inline]] inline void push_children(const NodeT& n, const SlabRay& r, double t_bound, const NodeT* storage,
                                                 Entry* stack, std::size_t& top) {
  static_assert(sizeof(NodeT) == 128 && sizeof(Entry) == 8 && offsetof(Entry, key) == 4);
#if SNELL_BVH_AVX2
  __m256d t_enter;
  const __m128i hits = box_hits_avx2(n, r, t_bound, t_enter);  // all ones where the box is met
  // The references (Entry), as the node holds them; an empty slot's, 0, is not met whatever its
  // box (one at ±1e308 from the anchor could see NaN there).
  const __m128i ref = _mm_load_si128(reinterpret_cast<const __m128i*>(n.ref));
  const __m128i met = _mm_andnot_si128(_mm_cmpeq_epi32(ref, _mm_setzero_si128()), hits);
  // The keys: distance_key of each distance rounded to float, as the scalar one computes it.
  const __m128i b = _mm_castps_si128(_mm_add_ps(_mm256_cvtpd_ps(t_enter), _mm_setzero_ps()));
  const __m128i slot = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i key_met = _mm_or_si128(_mm_and_si128(_mm_xor_si128(b, _mm_srli_epi32(_mm_srai_epi32(b, 31), 1)),
                                                     _mm_set1_epi32(~3)),
                                       slot);
  __m128i key = _mm_blendv_epi8(_mm_or_si128(_mm_set1_epi32(std::numeric_limits<std::int32_t>::min()), slot),
                                key_met, met);
  // sort_descending's rounds: each lane meets the lane the shuffle brings it and keeps the
  // larger key where it is the pair's first.
  __m128i partner = _mm_shuffle_epi32(key, 0xb1);  // (0, 1), (2, 3)
  key = _mm_blend_epi32(_mm_max_epi32(key, partner), _mm_min_epi32(key, partner), 0b1010);
  partner = _mm_shuffle_epi32(key, 0x4e);  // (0, 2), (1, 3)
  key = _mm_blend_epi32(_mm_max_epi32(key, partner), _mm_min_epi32(key, partner), 0b1100);
  partner = _mm_shuffle_epi32(key, 0xd8);  // (1, 2)
  key = _mm_blend_epi32(_mm_max_epi32(key, partner), _mm_min_epi32(key, partner), 0b0100);
  // Each sorted key's slot (its low two bits, which permutevar reads) picks its reference.
  const __m128i sorted_ref = _mm_castps_si128(_mm_permutevar_ps(_mm_castsi128_ps(ref), key));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&stack[top]), _mm_unpacklo_epi32(sorted_ref, key));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&stack[top + 2]), _mm_unpackhi_epi32(sorted_ref, key));
  top += static_cast<std::size_t>(std::popcount(static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(met)))));
#else
  alignas(16) double t[4];
  const unsigned hits = box_hits(n, r, t_bound, t);
  const std::uint32_t(&ref)[4] = n.ref;
  std::int32_t key[4];
  std::size_t met_count = 0;
  for (std::size_t s = 0; s < 4; ++s) {
    const bool met = ((hits >> s) & 1) != 0 && ref[s] != 0;
    const std::int32_t k = (distance_key(static_cast<float>(t[s])) & ~3) | static_cast<std::int32_t>(s);
    key[s] = met ? k : std::numeric_limits<std::int32_t>::min() | static_cast<std::int32_t>(s);
    met_count += met;
  }
  sort_descending(key);
  for (std::size_t k = 0; k < 4; ++k) stack[top + k] = Entry{ref[key[k] & 3], key[k]};
  top += met_count;
#endif
  // The nearest met child's lines are fetched now (if none was met, the entry below's again:
  // harmless); the others' as the entry below each is popped.
  prefetch_top(stack, top, storage);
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
                                                                     const LeafFaceT* faces, std::uint32_t count,
                                                                     detail::ScreenedEdges& edges) {
  const Vec3d &o = ray.origin, &d = ray.direction;
  const __m256d o_[3] = {_mm256_set1_pd(o.x), _mm256_set1_pd(o.y), _mm256_set1_pd(o.z)};
  const __m256d dx = _mm256_set1_pd(d.x), dy = _mm256_set1_pd(d.y), dz = _mm256_set1_pd(d.z);
  const __m256d e = _mm256_set1_pd(bound), minus_e = _mm256_set1_pd(-bound);
  edges.bound = bound;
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
    _mm256_store_pd(&edges.ab[i], p_ab), _mm256_store_pd(&edges.bc[i], p_bc), _mm256_store_pd(&edges.ca[i], p_ca);
    const __m256d positive = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(p_ab, e, _CMP_GT_OQ), _mm256_cmp_pd(p_bc, e, _CMP_GT_OQ)),
                                          _mm256_cmp_pd(p_ca, e, _CMP_GT_OQ));
    const __m256d negative = _mm256_or_pd(_mm256_or_pd(_mm256_cmp_pd(p_ab, minus_e, _CMP_LT_OQ), _mm256_cmp_pd(p_bc, minus_e, _CMP_LT_OQ)),
                                          _mm256_cmp_pd(p_ca, minus_e, _CMP_LT_OQ));
    // A lane's bit is set unless both signs are certified: the face may be crossed.
    mask |= (~static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_and_pd(positive, negative))) & 15u) << i;
  }
  return mask & ((1u << count) - 1);
}
#endif

// Calls visit(face, edges, lane) for each of a leaf's faces the ray may cross (the others are
// ruled out, all in one pass, by the certified test's edge filter with the ray's screening
// bound: detail::faces_maybe_crossed, or its AVX2 copy above; edges holds the values it
// computed, the face's in lane `lane`, for the certified test) until visit returns true;
// returns whether it did. A leaf holds at most kMaxLeafSize (15) faces.
template <class LeafFaceT, class Visit>
[[gnu::always_inline]] inline bool visit_leaf(const Ray& ray, double screening_bound, const LeafFaceT* faces,
                                              std::uint32_t count, const Vec3d* vertices, Visit&& visit) {
  static_assert(kMaxLeafSize <= 16);
  detail::ScreenedEdges edges;
#if SNELL_BVH_AVX2
  std::uint32_t maybe = faces_maybe_crossed_avx2(ray, screening_bound, vertices, faces, count, edges);
#else
  std::uint32_t maybe = detail::faces_maybe_crossed(ray, screening_bound, vertices, faces, count, edges);
#endif
  // Over the faces the screening kept (about one a ray), not over all: a loop over a leaf's
  // faces and a test of each one's bit mispredicted three times a ray.
  for (; maybe != 0; maybe &= maybe - 1) {
    const auto lane = static_cast<std::uint32_t>(std::countr_zero(maybe));
    if (visit(faces[lane], edges, lane)) return true;
  }
  return false;
}

// Visits the faces of every leaf whose box the ray may meet in (t_min, t_max], near to far;
// visit(face) may return true to stop (any hit); all_crossings never stops. first_hit has its
// own loop, first_hits below, which interleaves rays and lowers its bound as hits are found;
// both push and fetch alike. The tree is not empty.
template <class NodeT, class LeafFaceT, class Visit>
void traverse(const NodeT* storage, const Vec3d* vertices, const Vec3d& anchor,
              double vertex_radius,
              const Ray& ray, Visit&& visit) {
  const double t_bound = ray.t_max;
  const SlabRay r = slab_ray(ray, anchor, vertex_radius);
  std::array<Entry, kStackSize> stack;
  std::size_t top = 0;
  stack[top++] = {0, root_key(ray.t_min)};  // the root
  while (top > 0) {
    const Entry e = stack[--top];
    prefetch_top(stack.data(), top, storage);
    const char* at = ref_address(e.ref, storage);
    if (const std::uint32_t count = ref_count(e.ref); count > 0) {
      const LeafFaceT* faces = std::launder(reinterpret_cast<const LeafFaceT*>(at));
      prefetch_vertices(faces, count, vertices);
      if (visit_leaf(ray, r.screening_bound, faces, count, vertices, visit)) return;
      continue;
    }
    push_children(*std::launder(reinterpret_cast<const NodeT*>(at)), r, t_bound, storage, stack.data(), top);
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
void first_hits(const NodeT* storage, const TriangleMesh& mesh, const Vec3d& anchor,
                double vertex_radius,
                std::span<const Ray> rays, std::span<std::optional<Hit>> hits) {
  struct Lane {
    const Ray* ray;
    std::optional<Hit>* out;
    SlabRay slabs;
    double t_bound;
    std::int32_t bound_key;  // bound_key(t_bound), which entries are dropped against (Entry)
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
    l.t_bound = ray.t_max, l.bound_key = bound_key(ray.t_max);
    l.best.reset(), l.best_face = nullptr;
    l.leaf_count = 0;
    l.top = 0;
    l.stack[l.top++] = {0, root_key(ray.t_min)};  // the root
  };
  // A lane with no ray (fewer rays than lanes, or none left) is idle: no leaf, an empty stack.
  for (Lane& l : lanes) l.ray = nullptr, l.leaf_count = 0, l.top = 0;
  for (std::size_t i = 0; i < n_lanes; ++i) start(lanes[i]);
  std::size_t live = n_lanes;
  // The lanes in turn, round and round: one loop whose condition holds until the last ray is
  // done, and the next lane chosen without a branch (a loop over the eight lanes inside one over
  // rounds mispredicted its exit 1.6 times a ray).
  static_assert(std::has_single_bit(kLanes));
  std::size_t i = kLanes - 1;
  while (live > 0) {
    i = (i + 1) & (kLanes - 1);  // lanes past n_lanes are idle
    Lane& l = lanes[i];
    if (l.leaf_count > 0) {  // the leaf's vertices were fetched a round ago: test its faces
      const Ray& ray = *l.ray;
      visit_leaf(ray, l.slabs.screening_bound, l.leaf, l.leaf_count, mesh.vertices.data(),
                 [&](const LeafFaceT& lf, const detail::ScreenedEdges& edges, std::uint32_t lane) {
                   const std::optional<Hit> h = detail::intersect_without_point(ray, mesh, lf.face, lf.v, &edges, lane);
                   if (h && (!l.best || nearer(ray, mesh, *h, *l.best))) {
                     l.best = h;
                     l.best_face = &lf;
                     l.t_bound = std::min(ray.t_max, h->t + h->t_error);  // an upper bound on its t
                     l.bound_key = bound_key(l.t_bound);
                   }
                   return false;
                 });
      l.leaf_count = 0;
      continue;
    }
    bool stepped = false;
    while (l.top > 0 && !stepped) {
      const Entry e = l.stack[--l.top];
      if (dropped(e, l.bound_key)) continue;  // t_bound shrank since it was pushed
      prefetch_top(l.stack, l.top, storage);
      const char* at = ref_address(e.ref, storage);
      if (const std::uint32_t count = ref_count(e.ref); count > 0) {
        l.leaf = std::launder(reinterpret_cast<const LeafFaceT*>(at)), l.leaf_count = count;
        prefetch_vertices(l.leaf, l.leaf_count, mesh.vertices.data());
      } else {
        push_children(*std::launder(reinterpret_cast<const NodeT*>(at)), l.slabs, l.t_bound, storage, l.stack, l.top);
      }
      stepped = true;
    }
    if (stepped) continue;
    // The stack is empty: the ray is done, or the lane idle (tested only here, not at each step:
    // 38 instructions a ray on icosphere 5).
    if (!l.ray) continue;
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
