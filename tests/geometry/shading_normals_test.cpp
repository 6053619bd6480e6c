// Shading normals (TriangleMesh::corner_normals, TessellationOptions::shading_normals) in the
// Tracer: a ball lens as a mesh refracts like the analytic ball to an error that falls with the
// tolerance itself, where flat facets' falls with its square root; and every ray still crosses the
// surface it meets (the media bookkeeping holds).
#include <snell/core/medium.hpp>
#include <snell/core/scene.hpp>
#include <snell/core/solid.hpp>
#include <snell/core/trace.hpp>
#include <snell/geometry/tessellate.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using snell::Vec3d;

constexpr double kRadius = 10, kIndex = 1.5;

std::vector<snell::SourceRay> beam() {
  // A collimated beam along +z over 80 % of the ball's radius (the edge rays meet the surface at
  // up to 53° incidence), on a skewed grid so that rays fall everywhere on the facets.
  std::vector<snell::SourceRay> rays;
  for (int i = -12; i <= 12; ++i)
    for (int j = -12; j <= 12; ++j) {
      const double x = 0.66 * i + 0.013 * j, y = 0.66 * j - 0.017 * i;
      if (std::hypot(x, y) < 0.8 * kRadius) rays.push_back({{x, y, -20}, {0, 0, 1}, 0.5875618, 1});
    }
  return rays;
}

/// The last segment's direction of every ray, and how many rays ended in the ambient medium after
/// exactly two refractions (in, out).
struct Exit {
  std::vector<Vec3d> directions;
  int clean = 0;
};
Exit trace(const snell::SceneObject& ball) {
  snell::Scene scene;
  scene.objects = {ball};
  const snell::Tracer tracer(scene);
  snell::TraceOptions options;
  options.fresnel_reflections = false;
  const std::vector<snell::SourceRay> rays = beam();
  const snell::TraceResult r = tracer.trace(rays, options);
  Exit e;
  for (const snell::RayRecord& rec : r.rays) {
    const snell::Segment& last = r.segments[rec.first + rec.count - 1];
    e.directions.push_back(last.direction);
    if (rec.count == 3 && last.medium == -1 && r.segments[rec.first + 1].medium == 0 &&
        last.how_ended == snell::SegmentEnd::escaped)
      ++e.clean;
  }
  return e;
}

double worst_angle(const Exit& a, const Exit& b) {
  double worst = 0;
  for (std::size_t i = 0; i < a.directions.size(); ++i)
    worst = std::max(worst, std::atan2(snell::norm(snell::cross(a.directions[i], b.directions[i])),
                                       snell::dot(a.directions[i], b.directions[i])));
  return worst;
}

TEST(ShadingNormals, ABallLensMeshRefractsLikeTheBallToTheTolerance) {
  const snell::Medium glass = snell::Medium::constant(kIndex, "glass");
  const snell::SceneObject analytic{"ball", glass, 0, snell::AnalyticSolid(snell::SphereShape{kRadius})};
  const Exit exact = trace(analytic);
  const int n = static_cast<int>(exact.directions.size());
  ASSERT_EQ(exact.clean, n);
  double flat_error[2], shaded_error[2];
  const double tolerances[2] = {1e-2, 1e-3};
  for (int t = 0; t < 2; ++t) {
    for (const bool shaded : {false, true}) {
      snell::TessellationOptions o;
      o.tolerance = tolerances[t];
      o.shading_normals = shaded;
      const snell::SceneObject mesh{"ball", glass, 0,
                                    snell::tessellate(snell::AnalyticSolid(snell::SphereShape{kRadius}), o)};
      const Exit e = trace(mesh);
      EXPECT_EQ(e.clean, n) << "shaded " << shaded << ", tolerance " << o.tolerance;
      (shaded ? shaded_error : flat_error)[t] = worst_angle(exact, e);
    }
    // Facets tilt by up to ~√(2 tol / R) (0.045 rad at 1e-2 mm, 0.014 at 1e-3); interpolated
    // corner normals err by O(tol / R) (1e-3, 1e-4 rad), and each of the ball's two refractions
    // turns a normal error into at most about as large a ray-angle error: the bound 4 tol / R,
    // ~4× what was measured (1.05e-3 and 1.1e-4 rad; flat facets 0.036 and 0.010 rad), and flat
    // facets must be ≥ 10× worse at the same triangle count (measured 34× and 93×).
    EXPECT_LE(shaded_error[t], 4 * tolerances[t] / kRadius) << tolerances[t];
    EXPECT_GE(flat_error[t], 10 * shaded_error[t]) << tolerances[t];
    RecordProperty(t == 0 ? "flat_1e-2_rad" : "flat_1e-3_rad", std::to_string(flat_error[t]));
    RecordProperty(t == 0 ? "shaded_1e-2_rad" : "shaded_1e-3_rad", std::to_string(shaded_error[t]));
  }
  // A decade of tolerance: shading's error falls about tenfold (∝ tol; measured 9.5×), the
  // facets' about √10 (measured 3.5×).
  EXPECT_GE(shaded_error[0] / shaded_error[1], 6);
  EXPECT_LE(flat_error[0] / flat_error[1], 5);
}

}  // namespace
