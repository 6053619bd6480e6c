// tessellate(): analytic solids as closed meshes at a stated chord tolerance (tessellate.hpp).
//
// Every shape is built in its local frame and moved to the world by the solid's placement at the
// end. How fine each curved surface is sampled follows from a bound on the distance of every
// point of every triangle from the true surface (docs/MESHES.md, "Analytic solids as meshes"):
//   sphere    a geodesic (class I) subdivision of the icosahedron of frequency n, 20 n² faces; the
//             farthest point of a triangle with corners on the sphere is at most r − d from it,
//             d the distance of the triangle's plane from the centre. All 20 faces of the
//             icosahedron are congruent, so the max over one face is the max over the mesh, and n
//             is the smallest frequency whose measured max is <= tolerance.
//   cylinder  n sides with sagitta r (1 − cos(π/n)) <= tolerance, the smallest such n; the side
//             triangles lie in the chord planes, so the sagitta is their exact max distance.
//   lens      rings in r, each with its own number of vertices. Each surface is the graph of
//             f(x, y) = s(√(x² + y²)); a linear interpolant over a triangle of longest edge L
//             (in xy) differs from f by at most M L² / 6 (M bounds f's second directional
//             derivative on the triangle: Waldron's/Shewchuk's bound M ρ² / 2 with the
//             min-containment radius ρ <= L / √3, Jung). The Hessian eigenvalues of the conic sag
//             are s'' = c / w³ (radial) and s'/r = c / w (azimuthal), w = √(1 − (1 + k) c² r²),
//             both monotone in r, so M over a band is their max at its two radii. Rings and
//             angular steps are chosen so that every edge of a band is <= L = √(6 tol / M); the
//             vertical deviation, which bounds the distance, is then <= tol. The edge is a
//             cylinder band with sagitta <= tol, on the rims the two surfaces share.
//   box, slab flat: 12 triangles (a slab cut to the square of half-width slab_half_width).
// Flat polygons (cylinder caps, a flat lens surface) are triangulated as a zig-zag strip: n − 2
// triangles, the fewest an n-gon allows, without the slivers of a fan from one corner.
#include <snell/core/error.hpp>
#include <snell/geometry/tessellate.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace snell {
namespace {

using Index = std::uint32_t;

std::string number(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

// Throws the max_faces error: names the argument, the count needed and the limit.
// approximate: faces is an estimate (printed as "about"), refused only when 0.9 × it is too many.
void check_face_count(double faces, const TessellationOptions& o, const char* what,
                      bool approximate = false) {
  // 32-bit indices: vertices <= faces / 2 + 2 for a closed surface, so faces below 2^32 suffice.
  const double hard_limit = 4.0e9;
  const double sure = approximate ? 0.9 * faces : faces;
  if (!(sure <= static_cast<double>(o.max_faces)) || !(sure <= hard_limit)) {
    std::ostringstream os;
    os.precision(6);
    os << "tessellate: tolerance = " << o.tolerance << " would need ";
    if (std::isinf(faces)) os << "unboundedly many";
    else os << (approximate ? "about " : "") << std::fixed << std::setprecision(0) << faces;
    os << " faces for the " << what
       << ", more than max_faces = " << o.max_faces;
    if (!(sure <= hard_limit) && !std::isinf(faces)) os << " (and more than 32-bit indices allow)";
    throw InvalidInput(os.str());
  }
}

struct Builder {
  TriangleMesh m;
  /// The true surface's outward normal at a vertex of the surface being built (local
  /// coordinates), or empty for a flat face, whose corners take the face's own normal. Every face
  /// gets its three corner normals; tessellate() drops them unless shading normals were asked for.
  std::function<Vec3d(const Vec3d&)> surface_normal;
  Index add(double x, double y, double z) {
    m.vertices.emplace_back(x, y, z);
    return static_cast<Index>(m.vertices.size() - 1);
  }
  void face(Index a, Index b, Index c) {
    m.faces.push_back({a, b, c});
    if (surface_normal) {
      for (const Index v : {a, b, c}) m.corner_normals.push_back(surface_normal(m.vertices[v]));
    } else {
      const Vec3d n = cross(m.vertices[b] - m.vertices[a], m.vertices[c] - m.vertices[a]);
      for (int k = 0; k < 3; ++k) m.corner_normals.push_back(n);
    }
  }
  // A convex polygon, counter-clockwise seen from outside, as a zig-zag strip of n − 2 triangles.
  void polygon(const std::vector<Index>& v) {
    std::size_t lo = 0, hi = v.size() - 1;
    bool advance_lo = true;
    while (hi - lo >= 2) {
      if (advance_lo) {
        face(v[lo], v[lo + 1], v[hi]);
        ++lo;
      } else {
        face(v[lo], v[hi - 1], v[hi]);
        --hi;
      }
      advance_lo = !advance_lo;
    }
  }
};

// The smallest n >= 3 with r (1 − cos(π/n)) <= tol. 1 − cos x = 2 sin²(x/2), evaluated without
// cancellation.
std::uint64_t circle_segments(double r, double tol) {
  const auto sagitta = [r](double n) {
    const double s = std::sin(std::numbers::pi / (2 * n));
    return 2 * r * s * s;
  };
  // Estimate from sagitta ≈ r π² / (2 n²), then correct by a few steps either way.
  double n = std::max(3.0, std::ceil(std::numbers::pi * std::sqrt(r / (2 * tol))));
  if (n > 1e12) return static_cast<std::uint64_t>(n);  // far beyond any max_faces: caller throws
  while (sagitta(n) > tol) n += 1;
  while (n > 3 && sagitta(n - 1) <= tol) n -= 1;
  return static_cast<std::uint64_t>(n);
}

// ---- sphere ------------------------------------------------------------------------------------
struct Icosahedron {
  std::array<Vec3d, 12> corners;
  static constexpr int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  Icosahedron() {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    const double c[12][3] = {{-1, t, 0}, {1, t, 0},   {-1, -t, 0}, {1, -t, 0},
                             {0, -1, t}, {0, 1, t},   {0, -1, -t}, {0, 1, -t},
                             {t, 0, -1}, {t, 0, 1},   {-t, 0, -1}, {-t, 0, 1}};
    for (int i = 0; i < 12; ++i) corners[i] = normalized(Vec3d{c[i][0], c[i][1], c[i][2]});
  }
};

// The point (i, j) of the frequency-n grid on the flat face (a, b, c), projected to the unit
// sphere: a + (i/n)(b − a) + (j/n)(c − a), normalised.
Vec3d grid_point(const Vec3d& a, const Vec3d& b, const Vec3d& c, std::uint64_t i, std::uint64_t j,
                 std::uint64_t n) {
  const double u = static_cast<double>(i) / static_cast<double>(n);
  const double v = static_cast<double>(j) / static_cast<double>(n);
  return normalized(a + u * (b - a) + v * (c - a));
}

// max over the triangles of one icosahedron face at frequency n of 1 − d (unit sphere), d the
// distance of the triangle's plane from the centre: the largest distance of a mesh point from
// the sphere, relative to r. Long double keeps 1 − d accurate when it is ~1e-12.
double sphere_chord_error(std::uint64_t n) {
  const Icosahedron ico;
  const Vec3d a = ico.corners[0], b = ico.corners[11], c = ico.corners[5];
  std::vector<Vec3d> row0, row1;
  double worst = 0;
  const auto plane_gap = [](const Vec3d& p, const Vec3d& q, const Vec3d& r) {
    const long double ux = q.x - (long double)p.x, uy = q.y - (long double)p.y,
                      uz = q.z - (long double)p.z;
    const long double vx = r.x - (long double)p.x, vy = r.y - (long double)p.y,
                      vz = r.z - (long double)p.z;
    const long double nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    const long double len = std::sqrt(nx * nx + ny * ny + nz * nz);
    const long double d = std::fabs(nx * p.x + ny * p.y + nz * p.z) / len;
    return static_cast<double>(1.0L - d);
  };
  // Rows of constant j: row j has points i = 0 .. n − j.
  row0.resize(n + 1);
  for (std::uint64_t i = 0; i <= n; ++i) row0[i] = grid_point(a, b, c, i, 0, n);
  for (std::uint64_t j = 0; j < n; ++j) {
    row1.resize(n - j);
    for (std::uint64_t i = 0; i + j + 1 <= n; ++i) row1[i] = grid_point(a, b, c, i, j + 1, n);
    for (std::uint64_t i = 0; i + j < n; ++i) {
      worst = std::max(worst, plane_gap(row0[i], row0[i + 1], row1[i]));
      if (i + j + 1 < n) worst = std::max(worst, plane_gap(row0[i + 1], row1[i + 1], row1[i]));
    }
    std::swap(row0, row1);
  }
  return worst;
}

std::uint64_t sphere_frequency(double r, const TessellationOptions& o) {
  const double rel = o.tolerance / r;
  if (sphere_chord_error(1) <= rel) return 1;
  // The error falls as ~C / n²; C from n = 8 (its triangles are already nearly uniform).
  const double c8 = sphere_chord_error(8) * 64;
  double estimate = std::max(1.0, std::ceil(std::sqrt(c8 / rel)));
  // Check the count before measuring: a face of frequency n costs n² to measure.
  check_face_count(20 * estimate * estimate, o, "sphere", /*approximate=*/true);
  auto n = static_cast<std::uint64_t>(estimate);
  while (sphere_chord_error(n) > rel) ++n;
  while (n > 1 && sphere_chord_error(n - 1) <= rel) --n;
  return n;
}

TriangleMesh sphere_mesh(double r, const TessellationOptions& o) {
  const std::uint64_t n = sphere_frequency(r, o);
  check_face_count(20.0 * static_cast<double>(n) * static_cast<double>(n), o, "sphere");
  const Icosahedron ico;
  Builder b;
  b.surface_normal = [](const Vec3d& p) { return p; };  // the centre is the origin
  b.m.vertices.reserve(10 * n * n + 2);
  b.m.faces.reserve(20 * n * n);
  const auto add_unit = [&](const Vec3d& u) { return b.add(r * u.x, r * u.y, r * u.z); };
  std::array<Index, 12> corner{};
  for (int i = 0; i < 12; ++i) corner[i] = add_unit(ico.corners[i]);
  // Points inside an edge are made once, from the edge's lower-numbered corner, and shared by
  // the two faces on it (so the mesh is welded by index).
  std::map<std::pair<int, int>, std::vector<Index>> edge_points;
  const auto edge = [&](int p, int q) -> const std::vector<Index>& {
    const auto key = std::minmax(p, q);
    auto it = edge_points.find(key);
    if (it == edge_points.end()) {
      std::vector<Index> pts(n + 1);
      pts[0] = corner[key.first];
      pts[n] = corner[key.second];
      const Vec3d a = ico.corners[key.first], c = ico.corners[key.second];
      for (std::uint64_t k = 1; k < n; ++k) pts[k] = add_unit(grid_point(a, c, c, k, 0, n));
      it = edge_points.emplace(key, std::move(pts)).first;
    }
    return it->second;
  };
  // Vertex of grid point k along the edge from p to q (k = 0 at p).
  const auto on_edge = [&](int p, int q, std::uint64_t k) {
    const auto& pts = edge(p, q);
    return p < q ? pts[k] : pts[n - k];
  };
  std::vector<Index> grid;
  for (const auto& f : Icosahedron::faces) {
    const int ia = f[0], ib = f[1], ic = f[2];
    const Vec3d a = ico.corners[ia], bb = ico.corners[ib], c = ico.corners[ic];
    // grid[(j)(n + 1) + i] for i + j <= n.
    grid.assign((n + 1) * (n + 1), 0);
    const auto at = [&](std::uint64_t i, std::uint64_t j) -> Index& { return grid[j * (n + 1) + i]; };
    for (std::uint64_t j = 0; j <= n; ++j) {
      for (std::uint64_t i = 0; i + j <= n; ++i) {
        if (j == 0) at(i, j) = on_edge(ia, ib, i);                 // edge a–b
        else if (i == 0) at(i, j) = on_edge(ia, ic, j);            // edge a–c
        else if (i + j == n) at(i, j) = on_edge(ib, ic, j);        // edge b–c
        else at(i, j) = add_unit(grid_point(a, bb, c, i, j, n));
      }
    }
    for (std::uint64_t j = 0; j < n; ++j) {
      for (std::uint64_t i = 0; i + j < n; ++i) {
        b.face(at(i, j), at(i + 1, j), at(i, j + 1));
        if (i + j + 1 < n) b.face(at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
      }
    }
  }
  return std::move(b.m);
}

// ---- cylinder ----------------------------------------------------------------------------------
TriangleMesh cylinder_mesh(const CylinderShape& s, const TessellationOptions& o) {
  const std::uint64_t n64 = circle_segments(s.radius, o.tolerance);
  check_face_count(4.0 * static_cast<double>(n64) - 4, o, "cylinder");
  const auto n = static_cast<Index>(n64);
  Builder b;
  std::vector<Index> bottom(n), top(n);
  for (Index i = 0; i < n; ++i) {
    const double theta = 2 * std::numbers::pi * i / n;
    const double x = s.radius * std::cos(theta), y = s.radius * std::sin(theta);
    bottom[i] = b.add(x, y, s.z0);
    top[i] = b.add(x, y, s.z1);
  }
  b.surface_normal = [](const Vec3d& p) { return Vec3d{p.x, p.y, 0}; };
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    b.face(bottom[i], bottom[j], top[j]);
    b.face(bottom[i], top[j], top[i]);
  }
  b.surface_normal = nullptr;  // the caps are flat
  std::vector<Index> seen_from_below(n);
  for (Index k = 0; k < n; ++k) seen_from_below[k] = bottom[(n - k) % n];
  b.polygon(seen_from_below);
  b.polygon(top);
  return std::move(b.m);
}

// ---- box and slab ------------------------------------------------------------------------------
TriangleMesh box_mesh(const Vec3d& lo, const Vec3d& hi) {
  Builder b;
  for (Index i = 0; i < 8; ++i) {
    b.add((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z);
  }
  constexpr Index quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                 {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    b.face(q[0], q[1], q[2]);
    b.face(q[0], q[2], q[3]);
  }
  return std::move(b.m);
}

// ---- lens --------------------------------------------------------------------------------------
struct Conic {
  double c, k;
  double w(double r) const { return std::sqrt(std::max(0.0, 1 - (1 + k) * c * c * r * r)); }
  double sag(double r) const { return c * r * r / (1 + w(r)); }
  // max over r in [r0, r1] of |s''| and |s'/r|: each is |c| times a power of 1/w, monotone in r.
  double hessian_bound(double r0, double r1) const {
    if (c == 0) return 0;
    double m = 0;
    for (const double r : {r0, r1}) {
      const double wr = w(r);
      if (!(wr > 0)) return std::numeric_limits<double>::infinity();
      m = std::max({m, std::fabs(c) / (wr * wr * wr), std::fabs(c) / wr});
    }
    return m;
  }
};

// The rings of one surface: radii r[0] = 0 < r[1] < ... < r[m] = R and vertex counts count[j]
// (count[0] = 1: the vertex). A flat surface is the rim alone (m = 0 and r = {R}).
struct RingPlan {
  std::vector<double> r;
  std::vector<std::uint64_t> count;
  bool flat = false;
};

RingPlan plan_rings(const Conic& s, double R, double tol, const TessellationOptions& o) {
  RingPlan p;
  if (s.c == 0) {
    p.flat = true;
    p.r = {R};
    p.count = {3};
    return p;
  }
  // Edge length allowed where the second derivative is at most M (the bound in the file comment).
  const auto edge_for = [tol](double M) { return std::sqrt(6 * tol / M); };
  std::vector<double> band_edge;  // L of band j (between r[j] and r[j + 1])
  p.r.push_back(0);
  const double inv_sqrt2 = 1 / std::sqrt(2.0);
  while (p.r.back() < R) {
    const double r0 = p.r.back();
    // Δ = L(M on [r0, r0 + Δ]) / √2, found by a decreasing fixed-point iteration: M grows with
    // the band only where w shrinks, so each step can only shrink Δ, and the final Δ satisfies
    // the bound on its own band.
    double L = edge_for(s.hessian_bound(r0, r0));
    double step = L * inv_sqrt2;
    for (int it = 0; it < 200; ++it) {
      const double L1 = edge_for(s.hessian_bound(r0, std::min(R, r0 + step)));
      L = L1;
      if (L1 * inv_sqrt2 >= step) break;
      step = L1 * inv_sqrt2;
    }
    if (!(step > 0) || !(r0 + step > r0) || p.r.size() > o.max_faces) {
      check_face_count(std::numeric_limits<double>::infinity(), o,
                       "lens (its sag's curvature grows without bound towards the rim)");
    }
    band_edge.push_back(L);
    p.r.push_back(r0 + step >= R ? R : r0 + step);
  }
  const std::size_t m = p.r.size() - 1;
  p.count.assign(m + 1, 1);
  // Ring j's angular step Δθ must satisfy r[j + 1] Δθ <= L_j / √2 (its outer band, whose cross
  // edges span up to one step at radius r[j + 1]) and r[j] Δθ <= L_{j−1} / √2 (its inner band).
  for (std::size_t j = 1; j <= m; ++j) {
    double need = p.r[j] / (band_edge[j - 1] * inv_sqrt2);
    if (j < m) need = std::max(need, p.r[j + 1] / (band_edge[j] * inv_sqrt2));
    const double n = std::ceil(2 * std::numbers::pi * need);
    if (!(n <= 4e9)) check_face_count(std::numeric_limits<double>::infinity(), o, "lens");
    p.count[j] = std::max<std::uint64_t>(3, static_cast<std::uint64_t>(n));
  }
  return p;
}

double plan_faces(const RingPlan& p, std::uint64_t rim) {
  if (p.flat) return static_cast<double>(rim) - 2;
  double f = 0;
  const std::size_t m = p.r.size() - 1;
  for (std::size_t j = 1; j <= m; ++j) {
    const double outer = static_cast<double>(j == m ? rim : p.count[j]);
    const double inner = j == 1 ? 0 : static_cast<double>(p.count[j - 1]);
    f += inner + outer;
  }
  return f;
}

// Adds one lens surface at z = z_vertex + s(r); returns the rim's vertices (angle order).
// Triangles face +z when up, else −z.
std::vector<Index> lens_surface(Builder& b, const Conic& s, double z_vertex, const RingPlan& p,
                                std::uint64_t rim, bool up) {
  const auto face = [&](Index x, Index y, Index z) {
    if (up) b.face(x, y, z);
    else b.face(x, z, y);
  };
  const auto ring = [&](double r, std::uint64_t n) {
    std::vector<Index> v(n);
    const double z = z_vertex + s.sag(r);
    for (std::uint64_t i = 0; i < n; ++i) {
      const double theta = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      v[i] = b.add(r * std::cos(theta), r * std::sin(theta), z);
    }
    return v;
  };
  const std::size_t m = p.r.size() - 1;
  // The conic's normal ∝ ∇(z − sag) = (−c x/w, −c y/w, 1) (d sag/dr = c r / w), outward +z for
  // the back surface (up), −z for the front; flat surfaces keep the face normal.
  if (p.flat) {
    b.surface_normal = nullptr;
  } else {
    const double sign = up ? 1 : -1;
    b.surface_normal = [s, sign](const Vec3d& q) {
      const double w = s.w(std::hypot(q.x, q.y));
      return Vec3d{-sign * s.c * q.x / w, -sign * s.c * q.y / w, sign};
    };
  }
  if (p.flat) {
    std::vector<Index> v = ring(p.r[0], rim);
    if (up) {
      b.polygon(v);
    } else {
      std::vector<Index> rev(v.size());
      for (std::size_t k = 0; k < v.size(); ++k) rev[k] = v[(v.size() - k) % v.size()];
      b.polygon(rev);
    }
    return v;
  }
  const Index centre = b.add(0, 0, z_vertex);
  std::vector<Index> inner;
  for (std::size_t j = 1; j <= m; ++j) {
    const std::uint64_t n = j == m ? rim : p.count[j];
    std::vector<Index> outer = ring(p.r[j], n);
    if (j == 1) {
      for (std::uint64_t i = 0; i < n; ++i) face(centre, outer[i], outer[(i + 1) % n]);
    } else {
      // Merge the two rings by angle: advance on whichever ring's next vertex comes first.
      const std::uint64_t na = inner.size(), nb = n;
      std::uint64_t i = 0, k = 0;
      while (i < na || k < nb) {
        const bool advance_inner = k == nb || (i < na && (i + 1) * nb < (k + 1) * na);
        if (advance_inner) {
          face(inner[i % na], outer[k % nb], inner[(i + 1) % na]);
          ++i;
        } else {
          face(inner[i % na], outer[k % nb], outer[(k + 1) % nb]);
          ++k;
        }
      }
    }
    inner = std::move(outer);
  }
  return inner;
}

TriangleMesh lens_mesh(const LensShape& s, const TessellationOptions& o) {
  const Conic front{s.front.curvature, s.front.conic}, back{s.back.curvature, s.back.conic};
  const double R = s.semi_diameter;
  const RingPlan pf = plan_rings(front, R, o.tolerance, o);
  const RingPlan pb = plan_rings(back, R, o.tolerance, o);
  // The rim is shared by the front, the back and the edge cylinder: the finest of the three.
  const std::uint64_t rim =
      std::max({pf.count.back(), pb.count.back(), circle_segments(R, o.tolerance)});
  const double faces = plan_faces(pf, rim) + plan_faces(pb, rim) + 2.0 * static_cast<double>(rim);
  check_face_count(faces, o, "lens");
  Builder b;
  const std::vector<Index> rf = lens_surface(b, front, 0, pf, rim, /*up=*/false);
  const std::vector<Index> rb = lens_surface(b, back, s.thickness, pb, rim, /*up=*/true);
  const auto n = static_cast<Index>(rim);
  b.surface_normal = [](const Vec3d& q) { return Vec3d{q.x, q.y, 0}; };  // the edge cylinder
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    b.face(rf[i], rf[j], rb[j]);  // outward: radially out, like a cylinder's side
    b.face(rf[i], rb[j], rb[i]);
  }
  return std::move(b.m);
}

}  // namespace

TriangleMesh tessellate(const AnalyticSolid& solid, const TessellationOptions& options) {
  const TessellationOptions& o = options;
  if (!(o.tolerance > 0) || !std::isfinite(o.tolerance)) {
    throw InvalidInput("tessellate: tolerance = " + number(o.tolerance) +
                       " is not a positive finite number (mm)");
  }
  if (o.max_faces < 12) {
    throw InvalidInput("tessellate: max_faces = " + std::to_string(o.max_faces) +
                       " is below 12, the fewest faces of any solid's mesh");
  }
  TriangleMesh local;
  const ShapeParameters& shape = solid.shape();
  if (const auto* sp = std::get_if<SphereShape>(&shape)) {
    local = sphere_mesh(sp->radius, o);
  } else if (const auto* bx = std::get_if<BoxShape>(&shape)) {
    local = box_mesh(bx->lo, bx->hi);
  } else if (const auto* cy = std::get_if<CylinderShape>(&shape)) {
    local = cylinder_mesh(*cy, o);
  } else if (const auto* sl = std::get_if<SlabShape>(&shape)) {
    const double w = o.slab_half_width;
    if (!(w > 0) || !std::isfinite(w)) {
      throw InvalidInput("tessellate: slab_half_width = " + number(w) +
                         " is not a positive finite number (mm)");
    }
    local = box_mesh({-w, -w, sl->z0}, {w, w, sl->z1});
  } else {
    local = lens_mesh(std::get<LensShape>(shape), o);
  }
  const RigidTransform& t = solid.placement();
  for (Vec3d& v : local.vertices) v = t.to_world_point(v);
  if (o.shading_normals) {
    for (Vec3d& n : local.corner_normals) n = normalized(t.to_world_vector(n));
  } else {
    local.corner_normals.clear();
    local.corner_normals.shrink_to_fit();
  }
  return local;
}

}  // namespace snell
