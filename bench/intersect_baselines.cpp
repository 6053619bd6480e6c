// The Embree 3 and CGAL AABB_tree engines of intersect_bench; intersect_baselines.hpp states the
// contract and what each engine's figures mean.
#include "intersect_baselines.hpp"

#include <embree3/rtcore.h>

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/version.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <vector>

namespace snell::bench {
namespace {

// ---- Embree 3 ------------------------------------------------------------------------------------

// Net bytes allocated through one device (the memory monitor is called for every allocation, with
// bytes > 0, and every release, with bytes < 0, possibly from several build threads at once).
struct MemoryCounter {
  std::atomic<long long> current{0};
};

bool memory_monitor(void* user, ssize_t bytes, bool /*post*/) {
  static_cast<MemoryCounter*>(user)->current += static_cast<long long>(bytes);
  return true;  // never refuse an allocation
}

// Embree calls this from C code (possibly a build thread): no exception may cross it.
void embree_error(void* /*user*/, RTCError code, const char* message) {
  std::fprintf(stderr, "intersect_bench: Embree error %d: %s\n", static_cast<int>(code),
               message ? message : "");
  std::abort();
}

// The context handed to rtcIntersect1 by count_crossings: Embree's context first, so that the filter
// can cast back (the documented way to pass per-ray data to a context filter).
struct CollectContext {
  RTCIntersectContext context;
  std::vector<unsigned>* faces;
};

// Context filter: record the candidate's face (once, whatever the number of references a spatial
// split made of it) and reject it, so that traversal goes on and finds every hit along the ray.
void collect_and_reject(const RTCFilterFunctionNArguments* args) {
  auto* c = reinterpret_cast<CollectContext*>(args->context);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned face = RTCHitN_primID(args->hit, args->N, i);
    if (std::find(c->faces->begin(), c->faces->end(), face) == c->faces->end())
      c->faces->push_back(face);
    args->valid[i] = 0;
  }
}

RTCRay embree_ray(const Vec3d& o, const Vec3d& d) {
  RTCRay r{};
  r.org_x = static_cast<float>(o.x);
  r.org_y = static_cast<float>(o.y);
  r.org_z = static_cast<float>(o.z);
  r.dir_x = static_cast<float>(d.x);
  r.dir_y = static_cast<float>(d.y);
  r.dir_z = static_cast<float>(d.z);
  r.tnear = 0.0f;
  r.tfar = std::numeric_limits<float>::infinity();
  r.mask = 0xFFFFFFFFu;
  r.flags = 0;
  return r;
}

class EmbreeEngine final : public Engine {
 public:
  explicit EmbreeEngine(bool robust) : robust_(robust) {
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw std::runtime_error("rtcNewDevice failed");
    rtcSetDeviceErrorFunction(device_, embree_error, nullptr);
    rtcSetDeviceMemoryMonitorFunction(device_, memory_monitor, &memory_);
  }
  ~EmbreeEngine() override {
    if (scene_) rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeEngine(const EmbreeEngine&) = delete;
  EmbreeEngine& operator=(const EmbreeEngine&) = delete;

  std::string name() const override { return robust_ ? "embree-robust" : "embree"; }

  void build(const TriangleMesh& mesh) override {
    const long long before = memory_.current;
    scene_ = rtcNewScene(device_);
    // CONTEXT_FILTER_FUNCTION lets count_crossings pass its filter in the context; first_hit passes
    // none, so it traverses as an unfiltered scene would.
    int flags = RTC_SCENE_FLAG_CONTEXT_FILTER_FUNCTION;
    if (robust_) flags |= RTC_SCENE_FLAG_ROBUST;
    rtcSetSceneFlags(scene_, static_cast<RTCSceneFlags>(flags));
    rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);

    RTCGeometry geom = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (std::size_t k = 0; k < 3; ++k)  // round to nearest: Embree has no double vertices
        v[3 * i + k] = static_cast<float>(mesh.vertices[i][k]);
    auto* idx = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), mesh.faces.size()));
    for (std::size_t f = 0; f < mesh.faces.size(); ++f)
      for (std::size_t k = 0; k < 3; ++k) idx[3 * f + k] = mesh.faces[f][k];
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene_, geom);  // the only geometry: primID is the face index
    rtcReleaseGeometry(geom);
    rtcCommitScene(scene_);
    bytes_ = static_cast<std::size_t>(memory_.current - before);
  }

  std::optional<Hit> first_hit(const Vec3d& o, const Vec3d& d) const override {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh{};
    rh.ray = embree_ray(o, d);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
    return Hit{rh.hit.primID, static_cast<double>(rh.ray.tfar)};
  }

  std::size_t count_first_hits(std::span<const Ray> rays) const override {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_INCOHERENT;
    std::vector<RTCRayHit> rh(rays.size());
    for (std::size_t i = 0; i < rays.size(); ++i) {
      rh[i] = RTCRayHit{};
      rh[i].ray = embree_ray(rays[i].o, rays[i].d);
      rh[i].hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh[i].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect1M(scene_, &context, rh.data(), static_cast<unsigned>(rh.size()), sizeof(RTCRayHit));
    std::size_t hits = 0;
    for (const RTCRayHit& h : rh) hits += h.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    return hits;
  }

  int count_crossings(const Vec3d& o, const Vec3d& d) const override {
    std::vector<unsigned> faces;
    faces.reserve(8);
    CollectContext c;
    rtcInitIntersectContext(&c.context);
    c.context.filter = collect_and_reject;
    c.faces = &faces;
    RTCRayHit rh{};
    rh.ray = embree_ray(o, d);
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &c.context, &rh);
    return static_cast<int>(faces.size());
  }

  std::size_t bytes() const override { return bytes_; }
  std::string bytes_note() const override {
    return "measured: net bytes through rtcSetDeviceMemoryMonitorFunction (BVH + float32 buffers)";
  }

 private:
  bool robust_;
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
  MemoryCounter memory_;
  std::size_t bytes_ = 0;
};

// ---- CGAL AABB_tree ------------------------------------------------------------------------------

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Triangles = std::vector<K::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<K, Triangles::const_iterator>;
using Traits = CGAL::AABB_traits<K, Primitive>;
using Tree = CGAL::AABB_tree<Traits>;

K::Ray_3 cgal_ray(const Vec3d& o, const Vec3d& d) {
  return {K::Point_3(o.x, o.y, o.z), K::Vector_3(d.x, d.y, d.z)};
}

class CgalEngine final : public Engine {
 public:
  std::string name() const override { return "cgal"; }

  void build(const TriangleMesh& mesh) override {
    triangles_.reserve(mesh.faces.size());
    const auto P = [&](std::uint32_t i) {
      const Vec3d& p = mesh.vertices[i];
      return K::Point_3(p.x, p.y, p.z);
    };
    for (const auto& f : mesh.faces) triangles_.emplace_back(P(f[0]), P(f[1]), P(f[2]));
    tree_ = std::make_unique<Tree>(triangles_.cbegin(), triangles_.cend());
    tree_->build();  // explicitly: otherwise the first (concurrent) query would build it
  }

  std::optional<Hit> first_hit(const Vec3d& o, const Vec3d& d) const override {
    const auto r = tree_->first_intersection(cgal_ray(o, d));
    if (!r) return std::nullopt;
    const auto face = static_cast<std::uint32_t>(r->second - triangles_.cbegin());
    // t from the constructed (double, inexact) hit point; a segment when the ray lies in the plane.
    const double dd = squared_norm(d);
    const auto t_of = [&](const K::Point_3& p) {
      return ((p.x() - o.x) * d.x + (p.y() - o.y) * d.y + (p.z() - o.z) * d.z) / dd;
    };
    if (const auto* p = boost::get<K::Point_3>(&r->first)) return Hit{face, t_of(*p)};
    if (const auto* s = boost::get<K::Segment_3>(&r->first))
      return Hit{face, std::min(t_of(s->source()), t_of(s->target()))};
    return std::nullopt;
  }

  int count_crossings(const Vec3d& o, const Vec3d& d) const override {
    return static_cast<int>(tree_->number_of_intersected_primitives(cgal_ray(o, d)));
  }

  std::size_t bytes() const override {
    const std::size_t n = triangles_.size();
    return (n > 0 ? n - 1 : 0) * sizeof(CGAL::AABB_node<Traits>) + n * sizeof(Primitive) +
           n * sizeof(K::Triangle_3);
  }
  std::string bytes_note() const override {
    return "estimate: (n-1) nodes x " + std::to_string(sizeof(CGAL::AABB_node<Traits>)) +
           " B + n primitives x " + std::to_string(sizeof(Primitive)) + " B + n Triangle_3 x " +
           std::to_string(sizeof(K::Triangle_3)) + " B";
  }

 private:
  Triangles triangles_;
  std::unique_ptr<Tree> tree_;
};

}  // namespace

std::unique_ptr<Engine> make_embree_engine(bool robust) {
  return std::make_unique<EmbreeEngine>(robust);
}

std::unique_ptr<Engine> make_cgal_engine() { return std::make_unique<CgalEngine>(); }

std::string embree_version() {
  RTCDevice device = rtcNewDevice(nullptr);
  const auto major = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION_MAJOR);
  const auto minor = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION_MINOR);
  const auto patch = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_VERSION_PATCH);
  const auto tasking = rtcGetDeviceProperty(device, RTC_DEVICE_PROPERTY_TASKING_SYSTEM);
  rtcReleaseDevice(device);
  return std::to_string(major) + "." + std::to_string(minor) + "." + std::to_string(patch) +
         (tasking == 1 ? " (TBB tasking)" : tasking == 0 ? " (internal tasking)" : "");
}

std::string cgal_version() { return CGAL_VERSION_STR; }

}  // namespace snell::bench
