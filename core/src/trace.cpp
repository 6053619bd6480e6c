// The non-sequential tracer (trace.hpp): ray trees through closed solids, media by containment.
#include <snell/core/bvh.hpp>
#include <snell/core/intersect.hpp>
#include <snell/core/refraction.hpp>
#include <snell/core/trace.hpp>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <utility>

namespace snell {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

bool finite(const Vec3d& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// The direction of the point-in-solid parity ray: fixed, and far from any axis or coordinate
// plane, so that it does not lie in the plane of a face of any mesh a person builds by hand
// (a ray in a face's plane never crosses that face, which would spoil the parity).
const Vec3d kParityDirection{0.3141592653589793, 0.5772156649015329, 0.7548776662466927};

// A crossing waiting to be traced.
struct Pending {
  Vec3d origin, direction;  // direction unit
  double weight;
  std::vector<std::int32_t> inside;  // objects containing the ray, sorted
  std::int32_t parent;
  std::uint16_t depth;
  SegmentStart how;
  // What the origin lies on: mesh faces of the interface just crossed (never hit again at t ≈ 0)
  // and analytic surfaces (object, surface) whose root at the origin is dropped.
  std::vector<std::uint32_t> start_faces;
  std::vector<std::pair<std::int32_t, int>> start_surfaces;
};

// One candidate crossing, mesh or analytic, on the way to grouping the coincident ones.
struct Candidate {
  double t, t_error;
  Vec3d point, normal;  // normal: the geometric one (a mesh face's, an analytic surface's)
  std::int32_t object;
  std::optional<Hit> mesh_hit;  // set for mesh faces
  int surface = -1;             // analytic surface
};

bool overlaps(const Candidate& a, const Candidate& b) {
  return std::abs(a.t - b.t) <= a.t_error + b.t_error;
}

}  // namespace

struct Tracer::Impl {
  Scene scene;
  std::optional<Bvh> bvh;                  // every mesh object, merged
  std::vector<std::int32_t> face_object;   // merged face -> object
  // Unit shading normals of the merged faces (3 per face; a flat face's own normal where its mesh
  // has none), or empty when no mesh has any.
  std::vector<Vec3d> corner_normals;
  std::vector<std::int32_t> analytic;      // analytic objects
  bool mesh_objects_may_touch = false;     // two mesh objects' boxes overlap
  Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};  // bounded objects

  // Rank of an object for "which medium wins": (priority, index).
  bool outranks(std::int32_t a, std::int32_t b) const {
    const int pa = scene.objects[a].priority, pb = scene.objects[b].priority;
    return pa != pb ? pa > pb : a > b;
  }
  std::int32_t medium_of(const std::vector<std::int32_t>& inside) const {
    std::int32_t best = -1;
    for (std::int32_t o : inside)
      if (best < 0 || outranks(o, best)) best = o;
    return best;
  }
  const Medium& medium(std::int32_t object) const {
    return object < 0 ? scene.ambient : scene.objects[object].medium;
  }

  std::vector<std::int32_t> containing(const Vec3d& p) const;
  /// The normal to refract at: a mesh face's corner normals interpolated at the hit point
  /// (barycentric, clamped to the face), else the geometric normal.
  Vec3d shading_normal(const Candidate& c) const;
  std::optional<std::vector<Candidate>> next_interface(const Pending& p) const;
  /// Makes p start on the interface `group` going in `direction`: the surfaces it lies on (never
  /// hit again at t ≈ 0), and its origin spawned off the first mesh face (spawn()), or, with
  /// only analytic surfaces, exactly the crossing point.
  void leave_interface(Pending& p, const std::vector<Candidate>& group, const Vec3d& direction) const;
  void trace_one(const SourceRay& source, std::uint32_t index, double escape_length,
                 const TraceOptions& options, std::vector<Segment>& out, RayRecord& record,
                 TraceStats& stats) const;
};

namespace {

void check_closed(const TriangleMesh& m, const std::string& who) {
  validate_mesh_arrays(m, who);
  if (m.faces.empty()) throw InvalidInput(who + ": the mesh has no faces");
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = f[k], b = f[(k + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [edge, count] : uses)
    if (count != 2)
      throw InvalidInput(who + ": the mesh is not closed: edge (" + std::to_string(edge.first) +
                         ", " + std::to_string(edge.second) + ") is shared by " +
                         std::to_string(count) + " face(s), not 2 (a solid's boundary must be "
                         "closed so that inside and outside are defined)");
}

Vec3d face_normal(const TriangleMesh& m, std::size_t f) {
  const auto& [a, b, c] = m.faces[f];
  return cross(m.vertices[b] - m.vertices[a], m.vertices[c] - m.vertices[a]);
}

bool boxes_overlap(const Vec3d& alo, const Vec3d& ahi, const Vec3d& blo, const Vec3d& bhi) {
  return alo.x <= bhi.x && blo.x <= ahi.x && alo.y <= bhi.y && blo.y <= ahi.y &&
         alo.z <= bhi.z && blo.z <= ahi.z;
}

}  // namespace

Tracer::Tracer(Scene scene) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.scene = std::move(scene);
  TriangleMesh merged;
  std::vector<std::pair<Vec3d, Vec3d>> mesh_boxes;
  for (std::size_t i = 0; i < I.scene.objects.size(); ++i) {
    const SceneObject& obj = I.scene.objects[i];
    const std::string who = "scene object " + std::to_string(i) + " '" + obj.name + "'";
    if (const auto* mesh = std::get_if<TriangleMesh>(&obj.shape)) {
      check_closed(*mesh, who);
      const auto base = static_cast<std::uint32_t>(merged.vertices.size());
      Vec3d lo{inf, inf, inf}, hi{-inf, -inf, -inf};
      for (const Vec3d& v : mesh->vertices) {
        merged.vertices.push_back(v);
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], v[k]);
          hi[k] = std::max(hi[k], v[k]);
        }
      }
      if (!mesh->corner_normals.empty() && I.corner_normals.size() < 3 * merged.faces.size())
        for (std::size_t f = I.corner_normals.size() / 3; f < merged.faces.size(); ++f)
          for (int k = 0; k < 3; ++k) I.corner_normals.push_back(normalized(face_normal(merged, f)));
      for (std::size_t f = 0; f < mesh->faces.size(); ++f) {
        const auto& face = mesh->faces[f];
        merged.faces.push_back({face[0] + base, face[1] + base, face[2] + base});
        I.face_object.push_back(static_cast<std::int32_t>(i));
        if (!mesh->corner_normals.empty()) {
          for (int k = 0; k < 3; ++k) I.corner_normals.push_back(normalized(mesh->corner_normals[3 * f + static_cast<std::size_t>(k)]));
        } else if (!I.corner_normals.empty()) {
          for (int k = 0; k < 3; ++k) I.corner_normals.push_back(normalized(face_normal(merged, merged.faces.size() - 1)));
        }
      }
      for (const auto& [blo, bhi] : mesh_boxes)
        if (boxes_overlap(lo, hi, blo, bhi)) I.mesh_objects_may_touch = true;
      mesh_boxes.emplace_back(lo, hi);
      for (int k = 0; k < 3; ++k) {
        I.lo[k] = std::min(I.lo[k], lo[k]);
        I.hi[k] = std::max(I.hi[k], hi[k]);
      }
    } else {
      const auto& solid = std::get<AnalyticSolid>(obj.shape);
      I.analytic.push_back(static_cast<std::int32_t>(i));
      Vec3d lo, hi;
      solid.bounds(lo, hi);
      for (int k = 0; k < 3; ++k)
        if (std::isfinite(lo[k]) && std::isfinite(hi[k])) {
          I.lo[k] = std::min(I.lo[k], lo[k]);
          I.hi[k] = std::max(I.hi[k], hi[k]);
        }
    }
  }
  if (!merged.faces.empty()) I.bvh.emplace(std::move(merged));
}

Tracer::~Tracer() = default;
Tracer::Tracer(Tracer&&) noexcept = default;
Tracer& Tracer::operator=(Tracer&&) noexcept = default;

const Scene& Tracer::scene() const { return impl_->scene; }

std::vector<std::int32_t> Tracer::Impl::containing(const Vec3d& p) const {
  std::vector<std::int32_t> inside;
  if (bvh) {
    // Parity of exact crossings along one ray, per object (Simulation of Simplicity makes a ray
    // through an edge or vertex cross exactly one of the faces there).
    std::map<std::int32_t, int> crossings;
    for (const Hit& h : bvh->all_crossings({p, kParityDirection}))
      crossings[face_object[h.face]] ^= 1;
    for (const auto& [object, odd] : crossings)
      if (odd) inside.push_back(object);
  }
  for (std::int32_t o : analytic)
    if (std::get<AnalyticSolid>(scene.objects[o].shape).contains(p)) inside.push_back(o);
  std::sort(inside.begin(), inside.end());
  return inside;
}

int Tracer::medium_at(const Vec3d& p) const {
  if (!finite(p)) throw InvalidInput("Tracer::medium_at: the point must be finite");
  return impl_->medium_of(impl_->containing(p));
}

// The crossings at the nearest interface along p (several when surfaces coincide), or nothing
// when the ray leaves the scene.
Vec3d Tracer::Impl::shading_normal(const Candidate& c) const {
  if (corner_normals.empty() || !c.mesh_hit) return c.normal;
  const std::size_t f = c.mesh_hit->face;
  const TriangleMesh& m = bvh->mesh();
  const auto& [ia, ib, ic] = m.faces[f];
  const Vec3d &a = m.vertices[ia], &b = m.vertices[ib], &q = m.vertices[ic];
  // Barycentric weights of the hit point from the sub-triangle areas (signed along the face
  // normal), clamped to the face: the point lies on it to rounding, and a weight a rounding below
  // 0 must not flip a corner's contribution.
  const double area = dot(c.normal, c.normal);
  double wa = std::max(0.0, dot(cross(q - b, c.point - b), c.normal) / area);
  double wb = std::max(0.0, dot(cross(a - q, c.point - q), c.normal) / area);
  double wc = std::max(0.0, 1 - wa - wb);
  const double sum = wa + wb + wc;
  wa /= sum, wb /= sum, wc /= sum;
  const Vec3d n = wa * corner_normals[3 * f] + wb * corner_normals[3 * f + 1] + wc * corner_normals[3 * f + 2];
  // A zero-area face (no normal of its own to fill in) or opposed corner normals: the face decides.
  const double length2 = dot(n, n);
  return length2 > 0 && std::isfinite(length2) ? n : c.normal;
}

std::optional<std::vector<Candidate>> Tracer::Impl::next_interface(const Pending& p) const {
  std::vector<Candidate> all;
  Ray ray{p.origin, p.direction};
  if (bvh) {
    std::optional<Hit> h = bvh->first_hit(ray);
    // A face of the interface just left can only come back at t ≈ 0 when two objects' faces
    // are coplanar but not identical; skip such re-hits.
    while (h && std::find(p.start_faces.begin(), p.start_faces.end(), h->face) !=
                    p.start_faces.end()) {
      ray.t_min = h->t;
      h = bvh->first_hit(ray);
    }
    if (h) {
      const TriangleMesh& m = bvh->mesh();
      const auto& f = m.faces[h->face];
      const Vec3d n = cross(m.vertices[f[1]] - m.vertices[f[0]], m.vertices[f[2]] - m.vertices[f[0]]);
      all.push_back({h->t, h->t_error, h->point, n, face_object[h->face], h, -1});
      if (mesh_objects_may_touch) {
        // Other mesh objects' faces at the same place (a shared face): every crossing whose t
        // interval may overlap this one's.
        Ray near = ray;
        near.t_max = h->t + 4 * h->t_error + std::abs(h->t) * 0x1p-40;
        for (const Hit& g : bvh->all_crossings(near)) {
          if (g.face == h->face) continue;
          if (std::find(p.start_faces.begin(), p.start_faces.end(), g.face) != p.start_faces.end())
            continue;
          const auto& gf = m.faces[g.face];
          const Vec3d gn =
              cross(m.vertices[gf[1]] - m.vertices[gf[0]], m.vertices[gf[2]] - m.vertices[gf[0]]);
          all.push_back({g.t, g.t_error, g.point, gn, face_object[g.face], g, -1});
        }
      }
    }
  }
  for (std::int32_t o : analytic) {
    int start = -1;
    for (const auto& [obj, surface] : p.start_surfaces)
      if (obj == o) start = surface;
    const auto& solid = std::get<AnalyticSolid>(scene.objects[o].shape);
    if (auto c = solid.first_crossing(ray, start))
      all.push_back({c->t, c->t_error, c->point, c->normal, o, std::nullopt, c->surface});
  }
  if (all.empty()) return std::nullopt;
  // The nearest; then everything that may coincide with it. Among meshes the nearest is already
  // the exact one (the BVH's), so comparisons here only matter between different kinds.
  const auto nearest = std::min_element(all.begin(), all.end(), [](const Candidate& a, const Candidate& b) {
    if (a.t != b.t) return a.t < b.t;
    return a.mesh_hit.has_value() && !b.mesh_hit.has_value();
  });
  std::vector<Candidate> group{*nearest};
  for (auto it = all.begin(); it != all.end(); ++it)
    if (it != nearest && overlaps(*it, *nearest)) group.push_back(*it);
  return group;
}

void Tracer::Impl::leave_interface(Pending& p, const std::vector<Candidate>& group,
                                   const Vec3d& direction) const {
  p.start_faces.clear();
  p.start_surfaces.clear();
  p.origin = group.front().point;
  for (const Candidate& c : group) {
    if (c.mesh_hit) p.start_faces.push_back(c.mesh_hit->face);
    else p.start_surfaces.emplace_back(c.object, c.surface);
  }
  for (const Candidate& c : group)
    if (c.mesh_hit) {
      p.origin = spawn(*c.mesh_hit, bvh->mesh(), direction).origin;
      break;
    }
}

void Tracer::Impl::trace_one(const SourceRay& source, std::uint32_t index, double escape_length,
                             const TraceOptions& options, std::vector<Segment>& out,
                             RayRecord& record, TraceStats& stats) const {
  ++stats.rays;
  // The message is only composed for a ray that is refused (a stream per ray cost ~10 % of a
  // trace).
  const auto refusal = [&]() -> std::string {
    std::ostringstream why;
    if (!finite(source.origin)) why << "origin " << source.origin << " is not finite";
    else if (!finite(source.direction) || squared_norm(source.direction) == 0)
      why << "direction " << source.direction << " must be finite and non-zero";
    else if (!(std::isfinite(source.weight) && source.weight > 0))
      why << "weight " << source.weight << " must be finite and > 0";
    else {
      const auto check = [&](const Medium& m, const std::string& where) {
        if (why.tellp() == 0 && !m.valid_range().contains(source.wavelength_um))
          why << "wavelength " << source.wavelength_um << " um is outside the valid range "
              << m.valid_range() << " of " << m.name() << " (" << where << ")";
      };
      check(scene.ambient, "the ambient medium");
      for (const SceneObject& o : scene.objects) check(o.medium, "object '" + o.name + "'");
    }
    return why.str();
  };
  bool acceptable = finite(source.origin) && finite(source.direction) &&
                    squared_norm(source.direction) != 0 && std::isfinite(source.weight) &&
                    source.weight > 0 && scene.ambient.valid_range().contains(source.wavelength_um);
  for (std::size_t i = 0; acceptable && i < scene.objects.size(); ++i)
    acceptable = scene.objects[i].medium.valid_range().contains(source.wavelength_um);
  if (!acceptable) {
    record.error = "ray " + std::to_string(index) + ": " + refusal();
    ++stats.refused;
    return;
  }
  const double lambda = source.wavelength_um;
  const Vec3d d0 = normalized(source.direction);
  if (!finite(d0)) {  // |d| overflowed or underflowed: the direction alone still counts
    record.error = "ray " + std::to_string(index) + ": direction cannot be normalised";
    ++stats.refused;
    return;
  }

  std::vector<Pending> stack;
  stack.push_back({source.origin, d0, source.weight, containing(source.origin), -1, 0,
                   SegmentStart::source, {}, {}});
  while (!stack.empty()) {
    Pending p = std::move(stack.back());
    stack.pop_back();
    Segment seg;
    seg.start = p.origin;
    seg.direction = p.direction;
    seg.wavelength_um = lambda;
    seg.weight = p.weight;
    seg.medium = medium_of(p.inside);
    seg.parent = p.parent;
    seg.ray = index;
    seg.depth = p.depth;
    seg.how_started = p.how;
    const std::int32_t self = static_cast<std::int32_t>(out.size());

    // Walk through crossings that do not change the medium; stop at the first that does.
    std::optional<std::vector<Candidate>> group;
    std::vector<std::int32_t> after;
    for (int pass = 0;; ++pass) {
      group = next_interface(p);
      if (!group) break;
      after = p.inside;
      for (const Candidate& c : *group) {
        auto it = std::lower_bound(after.begin(), after.end(), c.object);
        if (it != after.end() && *it == c.object) after.erase(it);
        else after.insert(it, c.object);
      }
      if (medium_of(after) != seg.medium) break;
      // Same medium on both sides: no interface, go straight on from here.
      p.inside = after;
      leave_interface(p, *group, p.direction);
      // A ray cannot cross more than every surface of the scene twice and still be in one
      // medium; this only guards against a geometry bug looping for ever.
      if (pass > 1'000'000) {
        record.error = "ray " + std::to_string(index) + ": no progress after 10^6 crossings";
        group.reset();
        break;
      }
    }
    if (!group) {
      seg.end = p.origin + escape_length * p.direction;
      seg.how_ended = SegmentEnd::escaped;
      ++stats.escaped;
      stats.escaped_weight += seg.weight;
      out.push_back(seg);
      continue;
    }

    const Candidate& hit = group->front();
    seg.end = hit.point;
    seg.hit_object = hit.object;
    seg.how_ended = SegmentEnd::interface;
    const std::int32_t medium_after = medium_of(after);
    const double n1 = medium(seg.medium).index(lambda);
    const double n2 = medium(medium_after).index(lambda);
    // Refract at the shading normal; but where the interpolated normal would send the refracted
    // ray back across the face, or the reflected one through it (grazing rays near a corner whose
    // normal leans away), the face's own normal decides: every ray keeps the side the media
    // bookkeeping expects.
    Interaction<double> it = interact(p.direction, shading_normal(hit), n1, n2);
    if (hit.mesh_hit && !corner_normals.empty()) {
      const double side = dot(p.direction, hit.normal);
      const bool refracted = it.refraction.crossing == Crossing::refracted;
      const bool reflected_ok = !(dot(it.reflected, hit.normal) * side > 0);
      const bool refracted_ok = !refracted || dot(it.refraction.direction, hit.normal) * side > 0;
      if (!reflected_ok || !refracted_ok) it = interact(p.direction, hit.normal, n1, n2);
    }

    // Children, pushed so that the refracted one is traced first.
    struct Child {
      Vec3d direction;
      double weight;
      SegmentStart how;
      bool crosses;
    };
    std::vector<Child> children;
    switch (it.refraction.crossing) {
      case Crossing::total_internal_reflection:
        ++stats.total_internal_reflections;
        children.push_back({it.reflected, p.weight, SegmentStart::total_internal_reflection, false});
        break;
      case Crossing::tangent:  // runs along the surface: it goes on, on the side it came from
        children.push_back({p.direction, p.weight, SegmentStart::reflected, false});
        break;
      case Crossing::refracted:
        ++stats.refractions;
        if (options.fresnel_reflections) {
          ++stats.reflections;
          children.push_back({it.reflected, p.weight * it.fresnel.R, SegmentStart::reflected, false});
        }
        children.push_back({it.refraction.direction, p.weight * it.fresnel.transmittance,
                            SegmentStart::refracted, true});
        break;
    }
    out.push_back(seg);
    if (p.depth + 1 > options.max_depth) {
      out[self].how_ended = SegmentEnd::depth_limit;
      stats.depth_cut += children.size();
      for (const Child& c : children) stats.cut_weight += c.weight;
      continue;
    }
    bool any = false;
    for (const Child& c : children) {
      if (c.weight < options.min_weight || c.weight == 0) {
        ++stats.weight_cut;
        stats.cut_weight += c.weight;
        continue;
      }
      any = true;
      Pending child{hit.point, c.direction, c.weight, c.crosses ? after : p.inside, self,
                    static_cast<std::uint16_t>(p.depth + 1), c.how, {}, {}};
      leave_interface(child, *group, c.direction);
      stack.push_back(std::move(child));
    }
    if (!any) out[self].how_ended = SegmentEnd::weight_limit;
  }
}

TraceResult Tracer::trace(std::span<const SourceRay> rays, const TraceOptions& options) const {
  std::string error;
  if (!options.IsValid(&error)) throw InvalidInput("Tracer::trace: " + error);
  const auto t0 = std::chrono::steady_clock::now();
  const Impl& I = *impl_;

  double escape = options.escape_length;
  if (escape == 0) {
    Vec3d lo = I.lo, hi = I.hi;
    for (const SourceRay& r : rays)
      if (finite(r.origin))
        for (int k = 0; k < 3; ++k) {
          lo[k] = std::min(lo[k], r.origin[k]);
          hi[k] = std::max(hi[k], r.origin[k]);
        }
    const double diagonal = lo.x <= hi.x ? norm(hi - lo) : 0;
    escape = std::max(1.0, 2 * diagonal);
  }

  std::vector<std::vector<Segment>> per_ray(rays.size());
  std::vector<RayRecord> records(rays.size());
  std::vector<TraceStats> stats(rays.size());
  auto body = [&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rays.size(), 8),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t i = r.begin(); i != r.end(); ++i)
                          I.trace_one(rays[i], static_cast<std::uint32_t>(i), escape, options,
                                      per_ray[i], records[i], stats[i]);
                      });
  };
  if (options.threads > 0) tbb::task_arena(options.threads).execute(body);
  else body();

  TraceResult result;
  result.rays = std::move(records);
  std::size_t total = 0;
  for (const auto& v : per_ray) total += v.size();
  result.segments.reserve(total);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto base = static_cast<std::int32_t>(result.segments.size());
    result.rays[i].first = static_cast<std::uint32_t>(base);
    result.rays[i].count = static_cast<std::uint32_t>(per_ray[i].size());
    for (Segment s : per_ray[i]) {
      if (s.parent >= 0) s.parent += base;
      result.segments.push_back(s);
    }
    TraceStats& a = result.stats;
    const TraceStats& b = stats[i];
    a.rays += b.rays;
    a.refused += b.refused;
    a.refractions += b.refractions;
    a.reflections += b.reflections;
    a.total_internal_reflections += b.total_internal_reflections;
    a.escaped += b.escaped;
    a.depth_cut += b.depth_cut;
    a.weight_cut += b.weight_cut;
    a.escaped_weight += b.escaped_weight;
    a.cut_weight += b.cut_weight;
  }
  result.stats.segments = result.segments.size();
  result.stats.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

TraceResult Tracer::trace(const TraceOptions& options) const {
  const std::vector<SourceRay> rays = emit(impl_->scene);
  return trace(rays, options);
}

bool TraceOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& e) {
    if (error) *error = e;
    return false;
  };
  if (max_depth < 0 || max_depth > 100000)
    return fail("max_depth must be in [0, 100000], got " + std::to_string(max_depth));
  if (!(min_weight >= 0 && min_weight <= 1))
    return fail("min_weight must be in [0, 1], got " + std::to_string(min_weight));
  if (!(std::isfinite(escape_length) && escape_length >= 0))
    return fail("escape_length must be finite and >= 0, got " + std::to_string(escape_length));
  if (threads < 0) return fail("threads must be >= 0, got " + std::to_string(threads));
  return true;
}

std::ostream& operator<<(std::ostream& os, const TraceOptions& o) {
  return os << "TraceOptions{max_depth=" << o.max_depth << ", min_weight=" << o.min_weight
            << ", fresnel_reflections=" << (o.fresnel_reflections ? "true" : "false")
            << ", escape_length=" << o.escape_length << ", threads=" << o.threads << '}';
}

const char* to_string(SegmentStart s) {
  switch (s) {
    case SegmentStart::source: return "source";
    case SegmentStart::refracted: return "refracted";
    case SegmentStart::reflected: return "reflected";
    case SegmentStart::total_internal_reflection: return "total_internal_reflection";
  }
  return "?";
}

const char* to_string(SegmentEnd e) {
  switch (e) {
    case SegmentEnd::interface: return "interface";
    case SegmentEnd::escaped: return "escaped";
    case SegmentEnd::depth_limit: return "depth_limit";
    case SegmentEnd::weight_limit: return "weight_limit";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, const TraceStats& s) {
  return os << "TraceStats{rays=" << s.rays << ", refused=" << s.refused
            << ", segments=" << s.segments << ", refractions=" << s.refractions
            << ", reflections=" << s.reflections << ", TIR=" << s.total_internal_reflections
            << ", escaped=" << s.escaped << ", depth_cut=" << s.depth_cut
            << ", weight_cut=" << s.weight_cut << ", seconds=" << s.seconds << '}';
}

}  // namespace snell
