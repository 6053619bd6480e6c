#pragma once
// bench/intersect_baselines.hpp — the baseline ray–mesh engines of intersect_bench (issue 3, §6)
// behind one small interface, so that the bench loops treat Embree, CGAL and (later) snell alike.
//
// The contract every engine keeps (snell's BVH will keep it too):
//   build(mesh)              builds the acceleration structure over exactly these triangles; may be
//                            called once. Timed by the caller (wall clock, whatever threads the
//                            engine uses: Embree builds with TBB on all cores, CGAL serially).
//   first_hit(o, d)          the nearest hit with t >= 0 on the ray o + t d (d unnormalised), face
//                            index into mesh.faces and t in units of d; nullopt on a miss. Thread
//                            safe: called concurrently from TBB workers after build().
//   count_first_hits(rays)   first_hit for a batch of rays, through the engine's batch interface
//                            where it has one (snell: Bvh::first_hits; Embree: rtcIntersect1M,
//                            its stream interface, incoherent); the number of hits. Thread safe.
//   count_crossings(o, d)    the number of distinct faces the ray hits, t >= 0 — every hit along the
//                            ray, each face counted once even if the engine reports it twice. This
//                            is what exposes a leak (0 from inside) or a double hit on a shared edge
//                            or vertex (> 1 from inside). Thread safe as first_hit.
//   bytes()                  memory the structure holds after build(), including the engine's own
//                            copy of the geometry; bytes_note() says how it was obtained.
//
// Engines are polymorphic (one virtual call per ray, a few ns against ~100 ns+ per traversal, the
// same for every engine).
#include "ray_sets.hpp"

#include <snell/core/mesh.hpp>
#include <snell/core/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

namespace snell::bench {

struct Hit {
  std::uint32_t face;
  double t;
};

class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string name() const = 0;
  virtual void build(const TriangleMesh& mesh) = 0;
  virtual std::optional<Hit> first_hit(const Vec3d& o, const Vec3d& d) const = 0;
  /// Engines without a batch interface: first_hit, ray by ray.
  virtual std::size_t count_first_hits(std::span<const Ray> rays) const {
    std::size_t hits = 0;
    for (const Ray& r : rays) hits += first_hit(r.o, r.d).has_value();
    return hits;
  }
  virtual int count_crossings(const Vec3d& o, const Vec3d& d) const = 0;
  virtual std::size_t bytes() const = 0;
  virtual std::string bytes_note() const = 0;
};

/// Embree 3 ("embree", or "embree-robust" with RTC_SCENE_FLAG_ROBUST), RTC_BUILD_QUALITY_HIGH.
/// The mesh and the rays are rounded to float32 (Embree's only vertex format for triangles): Embree
/// intersects a copy of the mesh whose vertices moved by up to 2^-24 relative — still closed, as
/// vertices stay shared. first_hit is rtcIntersect1; count_crossings is rtcIntersect1 with a context
/// filter that records each candidate hit's primID and rejects it so traversal continues. bytes() is
/// the net allocation seen by the device's memory monitor callback across build().
/// Note: RTC_BUILD_QUALITY_HIGH only takes effect without ROBUST. Embree 3.13's
/// Scene::createTriangleAccel picks, for a static scene, BVH8Triangle4 with the HIGH_QUALITY
/// (spatial-split) builder and the FAST intersector when not robust, but BVH8Triangle4v with the
/// STATIC (plain SAH) builder and the ROBUST intersector when robust — whatever quality was asked.
std::unique_ptr<Engine> make_embree_engine(bool robust);

/// CGAL's AABB_tree over a std::vector of Epick Triangle_3 (AABB_triangle_primitive). first_hit is
/// AABB_tree::first_intersection (hit point constructed in double, t recomputed from it);
/// count_crossings is number_of_intersected_primitives, i.e. exact do_intersect against closed
/// triangles — a ray through a shared edge or vertex meets every triangle that touches it. bytes()
/// is an estimate: (n - 1) nodes × sizeof(node) + n primitives × sizeof(primitive) + the triangles.
std::unique_ptr<Engine> make_cgal_engine();

/// snell's own BVH (bench/intersect_snell.cpp): certified first hit, crossings by exact predicates.
std::unique_ptr<Engine> make_snell_engine();

/// The versions in use, for the report header: "3.13.5 (TBB tasking)", "5.5.1".
std::string embree_version();
std::string cgal_version();

}  // namespace snell::bench
