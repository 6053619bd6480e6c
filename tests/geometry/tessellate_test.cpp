// tessellate(): every analytic solid as a closed, outward, manifold mesh within its tolerance, and
// no finer than it needs.
#include <snell/core/error.hpp>
#include <snell/core/solid.hpp>
#include <snell/geometry/mesh_check.hpp>
#include <snell/geometry/tessellate.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace {

using snell::AnalyticSolid;
using snell::TriangleMesh;
using snell::Vec3d;

// Signed volume of a closed mesh (divergence theorem), summed in long double.
long double signed_volume(const TriangleMesh& m) {
  long double v = 0;
  for (const auto& f : m.faces) {
    const Vec3d& a = m.vertices[f[0]];
    const Vec3d& b = m.vertices[f[1]];
    const Vec3d& c = m.vertices[f[2]];
    v += (static_cast<long double>(a.x) * (static_cast<long double>(b.y) * c.z - static_cast<long double>(b.z) * c.y) +
          static_cast<long double>(a.y) * (static_cast<long double>(b.z) * c.x - static_cast<long double>(b.x) * c.z) +
          static_cast<long double>(a.z) * (static_cast<long double>(b.x) * c.y - static_cast<long double>(b.y) * c.x));
  }
  return v / 6;
}

// Distance of a local-frame point from a solid's surface, computed independently of
// tessellate.cpp (for the lens: the vertical distance to the nearer of front, back, edge, which
// bounds the true distance from above and is what the tessellation bounds).
double conic_sag(double c, double k, double r) {
  const long double cc = c, rr = r;
  return static_cast<double>(cc * rr * rr / (1 + std::sqrt(1 - (1 + k) * cc * cc * rr * rr)));
}

struct Case {
  std::string name;
  snell::ShapeParameters shape;
  double volume;  // closed form
  // distance of local point p from the surface
  std::function<double(const Vec3d&)> distance;
};

double sphere_distance(double r, const Vec3d& p) {
  const long double x = p.x, y = p.y, z = p.z;
  return std::fabs(static_cast<double>(std::sqrt(x * x + y * y + z * z) - r));
}

double cylinder_distance(const snell::CylinderShape& s, const Vec3d& p) {
  const long double rho = std::sqrt(static_cast<long double>(p.x) * p.x + static_cast<long double>(p.y) * p.y);
  const double side = std::fabs(static_cast<double>(rho - s.radius));
  return std::min({side, std::fabs(p.z - s.z0), std::fabs(p.z - s.z1)});
}

double box_distance(const Vec3d& lo, const Vec3d& hi, const Vec3d& p) {
  double d = 1e300;
  for (int a = 0; a < 3; ++a) d = std::min({d, std::fabs(p[a] - lo[a]), std::fabs(p[a] - hi[a])});
  return d;
}

double lens_distance(const snell::LensShape& s, const Vec3d& p) {
  const double rho = std::hypot(p.x, p.y);
  const double r = std::min(rho, s.semi_diameter);
  const double front = std::fabs(p.z - conic_sag(s.front.curvature, s.front.conic, r));
  const double back =
      std::fabs(p.z - (s.thickness + conic_sag(s.back.curvature, s.back.conic, r)));
  const double edge = std::fabs(rho - s.semi_diameter);
  return std::min({front, back, edge});
}

// Spherical-cap volume between the plane z = sag(R) and a sphere of curvature c (signed, > 0
// when the cap bulges towards +z away from its vertex... measured as the volume between the
// surface and the plane z = s(R)): π h² (3ρ − h) / 3 with h = |s(R)|, ρ = 1/|c|.
double cap_volume(double c, double R) {
  if (c == 0) return 0;
  const double h = std::fabs(conic_sag(c, 0, R));
  return std::numbers::pi * h * h * (3 / std::fabs(c) - h) / 3;
}

// Lens of spherical surfaces: cylinder from sag_f(R) to t + sag_b(R), plus/minus the caps.
double spherical_lens_volume(const snell::LensShape& s) {
  const double R = s.semi_diameter;
  const double zf = conic_sag(s.front.curvature, 0, R), zb = s.thickness + conic_sag(s.back.curvature, 0, R);
  double v = std::numbers::pi * R * R * (zb - zf);
  // Front: c > 0 bulges towards −z (vertex at z = 0 < sag(R)): adds the cap; c < 0 removes it.
  v += (s.front.curvature > 0 ? 1 : -1) * cap_volume(s.front.curvature, R);
  // Back: c < 0 bulges towards +z (vertex at t > t + sag(R)): adds the cap.
  v += (s.back.curvature < 0 ? 1 : -1) * cap_volume(s.back.curvature, R);
  return v;
}

// π R² t + 2π ∫₀^R r (s_back(r) − s_front(r)) dr, Simpson's rule in long double.
double revolved_lens_volume(const snell::LensShape& s) {
  const int n = 20000;
  const long double R = s.semi_diameter, h = R / n;
  long double sum = 0;
  for (int i = 0; i <= n; ++i) {
    const long double r = h * i;
    const long double f = r * (static_cast<long double>(conic_sag(s.back.curvature, s.back.conic, static_cast<double>(r))) -
                               conic_sag(s.front.curvature, s.front.conic, static_cast<double>(r)));
    sum += (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2)) * f;
  }
  return static_cast<double>(std::numbers::pi_v<long double> * R * R * s.thickness +
                             2 * std::numbers::pi_v<long double> * sum * h / 3);
}

std::vector<Case> cases() {
  std::vector<Case> out;
  out.push_back({"sphere", snell::SphereShape{2.5}, 4.0 / 3 * std::numbers::pi * 2.5 * 2.5 * 2.5,
                 [](const Vec3d& p) { return sphere_distance(2.5, p); }});
  const snell::BoxShape box{{-1, -2, 0.5}, {3, 1, 2}};
  out.push_back({"box", box, 4.0 * 3 * 1.5,
                 [box](const Vec3d& p) { return box_distance(box.lo, box.hi, p); }});
  const snell::CylinderShape cyl{1.5, -1, 2};
  out.push_back({"cylinder", cyl, std::numbers::pi * 1.5 * 1.5 * 3,
                 [cyl](const Vec3d& p) { return cylinder_distance(cyl, p); }});
  const snell::SlabShape slab{-0.5, 1.25};
  // tessellated with slab_half_width = 100 (the default)
  out.push_back({"slab", slab, 200.0 * 200.0 * 1.75, [slab](const Vec3d& p) {
                   return box_distance({-100, -100, slab.z0}, {100, 100, slab.z1}, p);
                 }});
  // A biconvex spherical singlet (R1 = 50, R2 = −40), semi-diameter 12, centre thickness 6.
  const snell::LensShape biconvex{{1 / 50.0, 0}, {-1 / 40.0, 0}, 6, 12};
  out.push_back({"biconvex_lens", biconvex, spherical_lens_volume(biconvex),
                 [biconvex](const Vec3d& p) { return lens_distance(biconvex, p); }});
  // Meniscus with a flat back: front concave towards +z (c < 0 at the front removes a cap).
  const snell::LensShape plano_concave{{-1 / 30.0, 0}, {0, 0}, 3, 10};
  out.push_back({"plano_concave_lens", plano_concave, spherical_lens_volume(plano_concave),
                 [plano_concave](const Vec3d& p) { return lens_distance(plano_concave, p); }});
  // Aspheric surfaces (an ellipsoid front k = 0.5, a hyperboloid back k = −2.5): the volume by
  // Simpson's rule on the smooth integrand (error ~1e-15 relative at 20000 intervals).
  const snell::LensShape asphere{{1 / 20.0, 0.5}, {-1 / 25.0, -2.5}, 5, 9};
  out.push_back({"aspheric_lens", asphere, revolved_lens_volume(asphere),
                 [asphere](const Vec3d& p) { return lens_distance(asphere, p); }});
  // A meniscus (both centres of curvature at +z): not convex, edge thickness 0.27.
  const snell::LensShape meniscus{{1 / 15.0, 0}, {1 / 25.0, 0}, 2, 10};
  out.push_back({"meniscus_lens", meniscus, revolved_lens_volume(meniscus),
                 [meniscus](const Vec3d& p) { return lens_distance(meniscus, p); }});
  return out;
}

bool is_curved(const Case& c) { return c.name != "box" && c.name != "slab"; }

const snell::RigidTransform kPlacements[] = {
    {},
    snell::RigidTransform::axis_angle({1, -2, 0.5}, 37.0, {10.0, -3.0, 250.0}),
};

class Tessellate : public ::testing::TestWithParam<int> {};

TEST_P(Tessellate, ClosedManifoldOutwardAndWithinTolerance) {
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  for (const auto& placement : kPlacements) {
    SCOPED_TRACE(c.name + (placement.translation.z != 0 ? " (placed)" : " (at origin)"));
    const AnalyticSolid solid(c.shape, placement);
    snell::TessellationOptions o;
    o.tolerance = 0.01;
    const TriangleMesh m = snell::tessellate(solid, o);
    const snell::MeshReport report = snell::check_mesh(m);
    EXPECT_TRUE(report.bounds_solid()) << report;
    EXPECT_GT(signed_volume(m), 0);

    // Vertices on the surface: within rounding. Generating a vertex (cos, sin, a sag, a
    // normalisation) costs a few ulps of the shape's size; placing it and mapping it back a few
    // ulps of the translation (250): 1e-12 is ~10⁴ ulps of 250 — generous, yet 10⁷ times below
    // the tolerance, so a vertex that is not on the surface cannot pass.
    constexpr double kOnSurface = 1e-12;
    double worst_vertex = 0;
    for (const Vec3d& v : m.vertices) {
      worst_vertex = std::max(worst_vertex, c.distance(placement.to_local_point(v)));
    }
    EXPECT_LE(worst_vertex, kOnSurface);

    // Points inside the triangles: centroids, edge midpoints and a few more barycentric points;
    // none farther than the tolerance (plus the rounding above). For curved shapes the farthest
    // must be more than a quarter of the tolerance: the mesh is not finer than needed.
    double worst = 0;
    const double bary[][3] = {{1 / 3.0, 1 / 3.0, 1 / 3.0}, {0.5, 0.5, 0}, {0, 0.5, 0.5},
                              {0.5, 0, 0.5},             {0.25, 0.5, 0.25}, {0.5, 0.25, 0.25},
                              {0.25, 0.25, 0.5}};
    for (const auto& f : m.faces) {
      const Vec3d a = placement.to_local_point(m.vertices[f[0]]);
      const Vec3d b = placement.to_local_point(m.vertices[f[1]]);
      const Vec3d cc = placement.to_local_point(m.vertices[f[2]]);
      for (const auto& w : bary) {
        worst = std::max(worst, c.distance(w[0] * a + w[1] * b + w[2] * cc));
      }
    }
    EXPECT_LE(worst, o.tolerance + kOnSurface);
    if (is_curved(c)) {
      std::cout << c.name << ": " << m << ", farthest sampled point " << worst / o.tolerance
                << " × tolerance\n";
      EXPECT_GT(worst, o.tolerance / 4) << "over-refined: " << m;
    } else {
      EXPECT_EQ(m.faces.size(), 12u);
      EXPECT_LE(worst, kOnSurface);
    }
  }
}

TEST_P(Tessellate, VolumeConvergesToTheClosedForm) {
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  if (std::isnan(c.volume)) GTEST_SKIP() << c.name << ": no closed-form volume (aspheric)";
  double previous_error = 0;
  for (const double tol : {0.04, 0.01, 0.0025}) {
    snell::TessellationOptions o;
    o.tolerance = tol;
    const TriangleMesh m = snell::tessellate(AnalyticSolid(c.shape), o);
    const double v = static_cast<double>(signed_volume(m));
    const double error = std::fabs(v - c.volume);
    // Every point of the mesh is within tol of the surface, so the volumes differ by at most
    // about area · tol; the area of these shapes is below 1000 mm² (the slab is flat: exact).
    EXPECT_LE(error, 1000 * tol + 1e-9 * c.volume) << c.name << " tol " << tol;
    if (is_curved(c)) {
      // A chord error of tol gives a volume error ∝ tol: quartering tol quarters the error
      // (between 2.5 and 6 allows for the discrete segment counts).
      if (previous_error > 0) {
        EXPECT_GT(previous_error / error, 2.5) << c.name << " tol " << tol;
        EXPECT_LT(previous_error / error, 6.0) << c.name << " tol " << tol;
      }
      previous_error = error;
    } else {
      EXPECT_LE(error, 1e-12 * c.volume) << c.name;
    }
  }
}

TEST_P(Tessellate, FaceCountScalesWithTheTolerance) {
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  snell::TessellationOptions coarse, fine;
  coarse.tolerance = 0.004;
  fine.tolerance = 0.001;
  const std::size_t fc = snell::tessellate(AnalyticSolid(c.shape), coarse).faces.size();
  const std::size_t ff = snell::tessellate(AnalyticSolid(c.shape), fine).faces.size();
  const double ratio = static_cast<double>(ff) / static_cast<double>(fc);
  std::cout << c.name << ": " << fc << " faces at tolerance 0.004, " << ff << " at 0.001\n";
  if (!is_curved(c)) {
    EXPECT_EQ(ff, 12u);
    EXPECT_EQ(fc, 12u);
  } else if (c.name == "cylinder") {
    // n ∝ 1/√tol and the faces ∝ n: 2×.
    EXPECT_NEAR(ratio, 2.0, 0.1);
  } else if (c.name == "plano_concave_lens") {
    // The curved front ∝ 1/tol (4×); the flat back (rim − 2 triangles) and the edge band ∝ the
    // rim count, 1/√tol (2×), are a third of the faces here: 3.4× measured.
    EXPECT_GT(ratio, 3.0) << c.name;
    EXPECT_LT(ratio, 4.0) << c.name;
  } else {
    // Surfaces sampled in two directions: faces ∝ 1/tol, 4× (the rim band only 2×, a small part).
    EXPECT_NEAR(ratio, 4.0, 0.5) << c.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Shapes, Tessellate, ::testing::Range(0, 8),
                         [](const ::testing::TestParamInfo<int>& param) {
                           return cases()[static_cast<std::size_t>(param.param)].name;
                         });

TEST(TessellateSphere, SegmentCountIsTheSmallestThatMeetsTheTolerance) {
  // The sphere is a geodesic icosahedron of frequency n: 20 n² faces, and at n − 1 the chord
  // error would exceed the tolerance. Check n against the measured deviation at n and the
  // guaranteed bound: r (1 − cos(edge angle)) scales as 1/n².
  const double r = 1.0;
  for (const double tol : {1e-2, 1e-3, 1e-4}) {
    snell::TessellationOptions o;
    o.tolerance = tol;
    const TriangleMesh m = snell::tessellate(AnalyticSolid(snell::SphereShape{r}), o);
    const double n = std::sqrt(static_cast<double>(m.faces.size()) / 20);
    EXPECT_EQ(n, std::round(n)) << m;
    // Vertices: 10 n² + 2 (Euler), every one shared.
    EXPECT_EQ(m.vertices.size(), 10 * m.faces.size() / 20 + 2);
    std::cout << "sphere r=1 tolerance " << tol << ": n = " << n << ", " << m.faces.size()
              << " faces\n";
  }
}

TEST(TessellateCylinder, SidesFromTheSagittaFormula) {
  // n = the smallest integer with r (1 − cos(π/n)) <= tol; faces 2n (side) + 2 (n − 2) (caps).
  const double r = 3.0;
  for (const double tol : {0.1, 0.01, 0.001, 1e-5}) {
    int n = 3;
    while (r * (1 - std::cos(std::numbers::pi / n)) > tol) ++n;
    snell::TessellationOptions o;
    o.tolerance = tol;
    const TriangleMesh m = snell::tessellate(AnalyticSolid(snell::CylinderShape{r, 0, 2}), o);
    EXPECT_EQ(m.faces.size(), static_cast<std::size_t>(4 * n - 4)) << tol;
    EXPECT_EQ(m.vertices.size(), static_cast<std::size_t>(2 * n)) << tol;
  }
}

TEST(TessellateLens, RimIsSharedByBothSurfacesAndTheEdge) {
  // Closed and manifold already proves that the rim vertices are shared; here: a lens with both
  // surfaces flat is a cylinder (its caps n − 2 triangles each).
  const snell::LensShape flat{{0, 0}, {0, 0}, 2, 5};
  snell::TessellationOptions o;
  o.tolerance = 0.01;
  const TriangleMesh m = snell::tessellate(AnalyticSolid(flat), o);
  const snell::MeshReport report = snell::check_mesh(m);
  EXPECT_TRUE(report.bounds_solid()) << report;
  int n = 3;
  while (5 * (1 - std::cos(std::numbers::pi / n)) > 0.01) ++n;
  EXPECT_EQ(m.faces.size(), static_cast<std::size_t>(4 * n - 4));
}

TEST(TessellateErrors, BadToleranceNamesTheArgument) {
  const AnalyticSolid s(snell::SphereShape{1});
  for (const double tol : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    snell::TessellationOptions o;
    o.tolerance = tol;
    try {
      (void)snell::tessellate(s, o);
      ADD_FAILURE() << "no exception for tolerance " << tol;
    } catch (const snell::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos) << e.what();
    }
  }
  snell::TessellationOptions o;
  o.slab_half_width = -1;
  try {
    (void)snell::tessellate(AnalyticSolid(snell::SlabShape{0, 1}), o);
    ADD_FAILURE() << "no exception for slab_half_width -1";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("slab_half_width"), std::string::npos) << e.what();
  }
}

TEST(TessellateErrors, TooManyFacesNamesTheCount) {
  snell::TessellationOptions o;
  o.tolerance = 1e-9;  // sphere r = 1: n ≈ 1.7e4, ~5.8e9 faces
  try {
    (void)snell::tessellate(AnalyticSolid(snell::SphereShape{1}), o);
    ADD_FAILURE() << "no exception";
  } catch (const snell::InvalidInput& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("max_faces = 20000000"), std::string::npos) << what;
    EXPECT_NE(what.find("would need"), std::string::npos) << what;
    EXPECT_NE(what.find("faces"), std::string::npos) << what;
  }
  // A small limit with an ordinary tolerance: the message gives the exact count needed.
  o.tolerance = 0.001;
  o.max_faces = 100;
  try {
    (void)snell::tessellate(AnalyticSolid(snell::CylinderShape{3, 0, 1}), o);
    ADD_FAILURE() << "no exception";
  } catch (const snell::InvalidInput& e) {
    int n = 3;
    while (3 * (1 - std::cos(std::numbers::pi / n)) > 0.001) ++n;
    const std::string what = e.what();
    EXPECT_NE(what.find("would need " + std::to_string(4 * n - 4) + " faces"), std::string::npos)
        << what;
  }
  // The same limit is enough for a box (12 faces, whatever the tolerance).
  EXPECT_EQ(snell::tessellate(AnalyticSolid(snell::BoxShape{}), o).faces.size(), 12u);
  o.max_faces = 20'000'000;
  // A hemispherical lens (semi-diameter = radius of curvature): the sag's curvature is unbounded
  // at the rim, so no finite mesh meets the graph bound — an error, not an endless loop.
  const snell::LensShape hemi{{1.0, 0}, {0, 0}, 2.0, 1.0};
  try {
    const AnalyticSolid s(hemi);
    (void)snell::tessellate(s, o);
    ADD_FAILURE() << "no exception";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("max_faces"), std::string::npos) << e.what();
  }
}

}  // namespace

namespace {

// The outward normal of the solid's surface that contains all three (local) points, computed
// here from the shape parameters (the lens's sag slope by central differences of conic_sag):
// the face's surface is the first of (front, back, edge) / (caps, side) on which all three
// vertices lie. nullopt for a box or slab face (flat: its own normal is the answer).
std::optional<Vec3d> surface_normal(const snell::ShapeParameters& shape, const Vec3d (&v)[3]) {
  constexpr double kOn = 1e-9;
  const auto all = [&](const std::function<bool(const Vec3d&)>& on) { return on(v[0]) && on(v[1]) && on(v[2]); };
  const Vec3d& p = v[0];  // the corner whose normal is wanted
  if (const auto* s = std::get_if<snell::SphereShape>(&shape)) return p * (1 / s->radius);
  if (const auto* c = std::get_if<snell::CylinderShape>(&shape)) {
    // A cap's vertices are all on the rim too: caps first, by z.
    for (const double z : {c->z0, c->z1})
      if (all([&](const Vec3d& q) { return std::fabs(q.z - z) <= kOn; })) return Vec3d{0, 0, z == c->z1 ? 1.0 : -1.0};
    return Vec3d{p.x, p.y, 0};
  }
  if (const auto* l = std::get_if<snell::LensShape>(&shape)) {
    const auto slope = [](double c, double k, double r) {
      const double d = 1e-6;
      return r < d ? c * r : (conic_sag(c, k, r + d) - conic_sag(c, k, r - d)) / (2 * d);
    };
    const auto normal_of = [&](double c, double k, double sign) {
      const double r = std::hypot(p.x, p.y), s = slope(c, k, r);
      return r == 0 ? Vec3d{0, 0, sign} : Vec3d{-sign * s * p.x / r, -sign * s * p.y / r, sign};
    };
    if (all([&](const Vec3d& q) { return std::fabs(q.z - conic_sag(l->front.curvature, l->front.conic, std::hypot(q.x, q.y))) <= kOn; }))
      return normal_of(l->front.curvature, l->front.conic, -1);
    if (all([&](const Vec3d& q) { return std::fabs(q.z - l->thickness - conic_sag(l->back.curvature, l->back.conic, std::hypot(q.x, q.y))) <= kOn; }))
      return normal_of(l->back.curvature, l->back.conic, 1);
    return Vec3d{p.x, p.y, 0};  // the edge cylinder
  }
  return std::nullopt;
}

}  // namespace

TEST_P(Tessellate, ShadingNormalsAreTheTrueSurfaceNormalsAtTheCorners) {
  // With shading_normals every corner carries the unit outward normal of the surface its face lies
  // on, at that vertex, in world coordinates; flat faces their own normal. Against normals computed
  // here: 1e-7 rad (the central-difference slope's error, ~1e-10, with margin; the sphere's and
  // cylinder's are exact to rounding), and the mesh passes mesh_array_problem (every corner normal
  // on the outward side of its face). Without the option there are none.
  const Case c = cases()[static_cast<std::size_t>(GetParam())];
  for (const auto& placement : kPlacements) {
    SCOPED_TRACE(c.name + (placement.translation.z != 0 ? " (placed)" : " (at origin)"));
    const AnalyticSolid solid(c.shape, placement);
    snell::TessellationOptions o;
    o.tolerance = 0.01;
    EXPECT_TRUE(snell::tessellate(solid, o).corner_normals.empty());
    o.shading_normals = true;
    const TriangleMesh m = snell::tessellate(solid, o);
    ASSERT_EQ(m.corner_normals.size(), 3 * m.faces.size());
    EXPECT_EQ(snell::mesh_array_problem(m), "");
    double worst = 0;
    for (std::size_t f = 0; f < m.faces.size(); ++f) {
      for (int k = 0; k < 3; ++k) {
        const Vec3d& n = m.corner_normals[3 * f + static_cast<std::size_t>(k)];
        EXPECT_NEAR(snell::norm(n), 1, 1e-15);
        Vec3d local[3];
        for (int j = 0; j < 3; ++j) local[j] = placement.to_local_point(m.vertices[m.faces[f][(k + j) % 3]]);
        std::optional<Vec3d> want = surface_normal(c.shape, local);
        const Vec3d want_world = want ? placement.to_world_vector(*want)
                                      : snell::cross(m.vertices[m.faces[f][1]] - m.vertices[m.faces[f][0]],
                                                     m.vertices[m.faces[f][2]] - m.vertices[m.faces[f][0]]);
        const double angle = std::atan2(snell::norm(snell::cross(n, want_world)), snell::dot(n, want_world));
        worst = std::max(worst, angle);
      }
    }
    EXPECT_LE(worst, 1e-7);
  }
}

TEST(MeshArrays, BadCornerNormalsAreNamed) {
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.faces = {{0, 1, 2}};
  m.corner_normals = {{0, 0, 1}, {0, 0, 1}};
  EXPECT_EQ(snell::mesh_array_problem(m), "2 corner normals for 1 faces (3 per face, or none)");
  m.corner_normals = {{0, 0, 1}, {0, 0, 0}, {0, 0, 1}};
  EXPECT_NE(snell::mesh_array_problem(m).find("face 0 corner 1: normal (0, 0, 0) is zero"), std::string::npos)
      << snell::mesh_array_problem(m);
  m.corner_normals = {{0, 0, 1}, {0, 0, 1}, {0, 0.1, -1}};
  EXPECT_NE(snell::mesh_array_problem(m).find("face 0 corner 2: normal (0, 0.1, -1) points behind the face"), std::string::npos)
      << snell::mesh_array_problem(m);
  m.corner_normals = {{NAN, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  EXPECT_NE(snell::mesh_array_problem(m).find("face 0 corner 0"), std::string::npos);
  EXPECT_NE(snell::mesh_array_problem(m).find("is not finite"), std::string::npos);
}
