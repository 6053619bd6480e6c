// chart.hpp: charts rendered off-screen (needs an X server: xvfb-run -a) and read back with
// vtkPNGReader — the requested size, not blank, each series' colour present, log axes with markers —
// the automatic scale rule, the CSV text, atomic writes, and the errors (checked before any
// rendering, so those tests need no display).
#include "png_image.hpp"

#include <snell/core/error.hpp>
#include <snell/viz/chart.hpp>
#include <snell/viz/colormap.hpp>
#include <snell/viz/png.hpp>


#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <limits>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

constexpr const char* kNoDisplay =
    "no X display (DISPLAY unset): VTK's OpenGL window needs an X server even off-screen; "
    "run the tests under `xvfb-run -a ctest`";

// A pixel "has" a colour when every channel is within this (of 255): anti-aliased edges miss,
// the inside of a 2-px line or a 7-px marker does not.
constexpr int kColourTolerance = 24;
// A series of a handful of points as a 2-px line with 7-px markers across a 640-px plot covers
// well over a thousand pixels; 150 fails if it were not drawn (or drawn in another colour).
constexpr int kMinSeriesPixels = 150;

fs::path scratch_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("snell_viz_chart_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}


using snell_test::Image;
using snell_test::read_png;

int pixels_like(const Image& im, const snell::Rgb& c) {
  const std::array<int, 3> want{static_cast<int>(std::lround(c.r * 255)),
                                static_cast<int>(std::lround(c.g * 255)),
                                static_cast<int>(std::lround(c.b * 255))};
  int n = 0;
  for (const auto& p : im.pixels) {
    bool near = true;
    for (std::size_t k = 0; k < 3; ++k) near = near && std::abs(p[k] - want[k]) <= kColourTolerance;
    n += near ? 1 : 0;
  }
  return n;
}

double ink_fraction(const Image& im) {
  int ink = 0;
  for (const auto& p : im.pixels) ink += p != std::array<int, 3>{255, 255, 255} ? 1 : 0;
  return im.pixels.empty() ? 0 : static_cast<double>(ink) / static_cast<double>(im.pixels.size());
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

snell::ChartSeries series(std::string name, std::vector<std::pair<double, double>> points,
                         snell::SeriesStyle style = snell::SeriesStyle::line_and_points) {
  snell::ChartSeries s;
  s.name = std::move(name);
  s.points = std::move(points);
  s.style = style;
  return s;
}

/// Issue 5's shape: RMS spot error falling over four decades of triangle counts, two lenses,
/// and the coarsest mesh meeting 1e-6 marked both ways.
snell::Chart mesh_chart() {
  snell::Chart c;
  c.title = "lens as meshes";
  c.x = {"triangles", snell::AxisScale::automatic};
  c.y = {"RMS spot error (mm)", snell::AxisScale::automatic};
  c.series.push_back(series("singlet", {{1e2, 3e-3}, {1e3, 2e-4}, {1e4, 1.5e-5}, {1e5, 1e-6}, {1e6, 8e-8}}));
  c.series.push_back(series("triplet", {{3e2, 8e-3}, {3e3, 6e-4}, {3e4, 4e-5}, {3e5, 3e-6}}));
  c.series[0].markers.push_back({"singlet: coarsest meeting 1e-6", 1e5, 1e-6});
  c.series[1].markers.push_back({"triplet: 1e-6 expected", 1e6, 0, snell::ChartMarker::Kind::vertical_line});
  return c;
}

/// Linear axes: throughput against error of a few methods, as points only and as a line only.
snell::Chart linear_chart() {
  snell::Chart c;
  c.title = "methods";
  c.x = {"error (ulp)", snell::AxisScale::linear};
  c.y = {"throughput (Mrays/s)", snell::AxisScale::linear};
  c.series.push_back(series("double", {{0.5, 40}, {1.0, 38}, {2.0, 35}, {3.0, 30}}, snell::SeriesStyle::points));
  c.series.push_back(series("certified", {{0.1, 10}, {0.6, 20}, {1.5, 25}, {2.5, 12}}, snell::SeriesStyle::line));
  return c;
}

template <class F> std::string error_of(F&& f) {
  try {
    f();
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  return "(no snell::InvalidInput thrown)";
}

TEST(ChartScale, AutomaticIsLogForPositiveValuesSpanningMoreThanAHundredfold) {
  snell::Chart c = mesh_chart();
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::log);
  EXPECT_EQ(snell::resolved_scale(c, 'y'), snell::AxisScale::log);
  c = linear_chart();
  c.x.scale = c.y.scale = snell::AxisScale::automatic;
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::linear);  // 0.1 .. 3: 30-fold
  c.series[0].points.push_back({10.0, 1});                              // 0.1 .. 10: exactly 100
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::linear);
  c.series[1].markers.push_back({"far", 10.5, 0, snell::ChartMarker::Kind::vertical_line});
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::log);  // markers count
  c.series[0].points.push_back({0.0, 1});  // a zero: never log by itself
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::linear);
  c.x.scale = snell::AxisScale::log;  // an explicit scale is kept as it is
  EXPECT_EQ(snell::resolved_scale(c, 'x'), snell::AxisScale::log);
  EXPECT_NE(error_of([&] { snell::resolved_scale(c, 'z'); }).find("'z'"), std::string::npos);
}

TEST(ChartPng, WritesTheRequestedSizeNotBlankInEachSeriesColour) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const fs::path dir = scratch_dir("size");
  for (const snell::Chart& chart : {mesh_chart(), linear_chart()}) {
    SCOPED_TRACE(chart.title);
    const std::string path = (dir / (chart.title + ".png")).string();
    const auto t0 = std::chrono::steady_clock::now();
    snell::write_chart_png(chart, path, 640, 480);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "write_chart_png '" << chart.title << "' 640 x 480: " << ms << " ms\n";
    const Image im = read_png(path);
    EXPECT_EQ(im.width, 640);
    EXPECT_EQ(im.height, 480);
    EXPECT_EQ(im.components, 3);
    EXPECT_EQ(im.pixels.front(), (std::array<int, 3>{255, 255, 255})) << "white background";
    const double ink = ink_fraction(im);
    EXPECT_GT(ink, 0.01) << path;
    EXPECT_LT(ink, 0.5) << path;
    for (std::size_t k = 0; k < chart.series.size(); ++k)
      EXPECT_GT(pixels_like(im, snell::depth_rgb(static_cast<int>(k))), kMinSeriesPixels)
          << chart.series[k] << " in " << path;
  }
}

TEST(ChartPng, AnotherSizeAndASinglePoint) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  snell::Chart c;
  c.x = {"x (mm)", snell::AxisScale::log};  // one value: half a decade either side
  c.y = {"y (mm)", snell::AxisScale::linear};
  c.series.push_back(series("one", {{2.0, 3.0}}, snell::SeriesStyle::points));
  const std::string path = (scratch_dir("single") / "one.png").string();
  snell::write_chart_png(c, path, 300, 200);
  const Image im = read_png(path);
  EXPECT_EQ(im.width, 300);
  EXPECT_EQ(im.height, 200);
  EXPECT_GT(pixels_like(im, snell::depth_rgb(0)), 20) << path;
}

TEST(ChartPng, ValuesNearTheLimitsOfDoubleStillDraw) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  snell::Chart c;
  c.x = {"x", snell::AxisScale::linear};
  c.y = {"y", snell::AxisScale::log};
  c.series.push_back(series("wide", {{-1e300, 1e-300}, {1e300, 1e300}}));
  c.series.push_back(series("subnormal", {{0, 4.9e-324}, {1, 1e300}}));
  const std::string path = (scratch_dir("limits") / "wide.png").string();
  snell::write_chart_png(c, path, 320, 240);
  EXPECT_EQ(read_png(path).width, 320);
  c.series = {series("lone", {{1e300, -1e300}})};
  c.y.scale = snell::AxisScale::linear;
  snell::write_chart_png(c, path, 320, 240);
  EXPECT_EQ(read_png(path).height, 240);
}

TEST(ChartPng, ASpanOfAFewUlpsStillDraws) {  // VTK's tick layout hung on 1 .. 1 + 2.2e-16
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const double e = std::numeric_limits<double>::epsilon();
  const std::string path = (scratch_dir("ulps") / "ulps.png").string();
  for (snell::AxisScale scale : {snell::AxisScale::linear, snell::AxisScale::log}) {
    snell::Chart c;
    c.x = {"x", scale};
    c.y = {"y", scale};
    c.series.push_back(series("ulps", {{1, 1}, {1 + e, 1 + 2 * e}}));
    snell::write_chart_png(c, path, 320, 240);
    EXPECT_EQ(read_png(path).width, 320) << scale;
  }
}

TEST(ChartErrors, ValuesBeyondTenToThe300AreRefused) {  // VTK's tick layout hung on 1.7e308
  snell::Chart c = linear_chart();
  c.series[1].points[2].first = 1.7e308;
  const std::string e = snell::chart_problem(c);
  EXPECT_NE(e.find("series 1 ('certified'): point 2 (x = 1.7e+308, y = 25) lies beyond ±1e300"),
            std::string::npos) << e;
  c = mesh_chart();
  c.series[0].markers[0].y = -1e301;
  EXPECT_NE(snell::chart_problem(c).find("marker 0 ('singlet: coarsest meeting 1e-6') lies beyond"),
            std::string::npos) << snell::chart_problem(c);
}

TEST(ChartErrors, NonPositiveValuesOnALogAxisAreRefusedNamingSeriesAndPoint) {
  const std::string path = (scratch_dir("log") / "never.png").string();
  snell::Chart c = mesh_chart();
  c.y.scale = snell::AxisScale::log;
  c.series[1].points[2].second = 0;
  std::string e = error_of([&] { snell::write_chart_png(c, path); });
  for (const char* part : {"write_chart_png: series 1 ('triplet'): point 2", "y = 0", "log"})
    EXPECT_NE(e.find(part), std::string::npos) << part << " in: " << e;
  e = error_of([&] { snell::write_chart_csv(c, path); });
  EXPECT_NE(e.find("write_chart_csv: series 1 ('triplet'): point 2"), std::string::npos) << e;

  c = mesh_chart();
  c.x.scale = snell::AxisScale::log;
  c.series[0].points[0].first = -5;
  e = error_of([&] { snell::write_chart_png(c, path); });
  for (const char* part : {"series 0 ('singlet'): point 0", "x = -5", "log"})
    EXPECT_NE(e.find(part), std::string::npos) << part << " in: " << e;

  c = mesh_chart();  // markers must be > 0 on a log axis too
  c.x.scale = snell::AxisScale::log;
  c.series[1].markers[0].x = 0;
  e = error_of([&] { snell::write_chart_png(c, path); });
  EXPECT_NE(e.find("series 1 ('triplet'): marker 0 ('triplet: 1e-6 expected'): x = 0"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_empty(fs::path(path).parent_path()));
}

TEST(ChartErrors, NonFiniteValuesAreRefusedNamingSeriesAndIndex) {
  const std::string path = (scratch_dir("nan") / "never.png").string();
  snell::Chart c = linear_chart();
  c.series[1].points[3].second = std::numeric_limits<double>::quiet_NaN();
  std::string e = error_of([&] { snell::write_chart_png(c, path); });
  EXPECT_NE(e.find("write_chart_png: series 1 ('certified'): point 3 (x = 2.5, y = nan) is not finite"),
            std::string::npos) << e;
  c = linear_chart();
  c.series[0].points[1].first = std::numeric_limits<double>::infinity();
  e = error_of([&] { snell::write_chart_csv(c, path); });
  EXPECT_NE(e.find("write_chart_csv: series 0 ('double'): point 1 (x = inf"), std::string::npos) << e;
  c = mesh_chart();
  c.series[0].markers[0].y = std::numeric_limits<double>::quiet_NaN();
  e = error_of([&] { snell::write_chart_png(c, path); });
  EXPECT_NE(e.find("series 0 ('singlet'): marker 0 ('singlet: coarsest meeting 1e-6'): y = nan"),
            std::string::npos) << e;
  EXPECT_EQ(snell::chart_problem(c), e.substr(std::string("write_chart_png: ").size()));
  EXPECT_EQ(snell::chart_problem(mesh_chart()), "");
  EXPECT_TRUE(fs::is_empty(fs::path(path).parent_path()));
}

TEST(ChartErrors, EmptyChartsEmptySeriesAndBadSizes) {
  const std::string path = (scratch_dir("empty") / "never.png").string();
  EXPECT_NE(error_of([&] { snell::write_chart_png(snell::Chart{}, path); })
                .find("write_chart_png: no series to draw"), std::string::npos);
  snell::Chart c = linear_chart();
  c.series[1].points.clear();
  EXPECT_NE(error_of([&] { snell::write_chart_png(c, path); })
                .find("series 1 ('certified') has no points"), std::string::npos);
  EXPECT_NE(error_of([&] { snell::write_chart_png(linear_chart(), path, 10, 480); })
                .find("write_chart_png: width = 10 is outside [64, 8192]"), std::string::npos);
  EXPECT_NE(error_of([&] { snell::write_chart_png(linear_chart(), path, 640, 100000); })
                .find("height = 100000"), std::string::npos);
  EXPECT_TRUE(fs::is_empty(fs::path(path).parent_path()));
}

TEST(ChartFiles, AFailedWriteLeavesTheOldFileUntouched) {
  const fs::path dir = scratch_dir("atomic");
  const fs::path png = dir / "chart.png", csv = dir / "chart.csv";
  { std::ofstream(png) << "old png"; }
  { std::ofstream(csv) << "old csv"; }
  snell::Chart bad = linear_chart();
  bad.series[0].points[0].second = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(snell::write_chart_png(bad, png.string()), snell::InvalidInput);
  EXPECT_THROW(snell::write_chart_csv(bad, csv.string()), snell::InvalidInput);
  EXPECT_EQ(slurp(png), "old png");
  EXPECT_EQ(slurp(csv), "old csv");
  // A write that fails at the end (the rename over a non-empty directory): the directory stays,
  // no temporary file is left, and the error names the path.
  const fs::path taken = dir / "taken";
  fs::create_directories(taken / "inside");
  const std::string e = error_of([&] { snell::write_chart_csv(linear_chart(), taken.string()); });
  EXPECT_NE(e.find("write_chart_csv: could not write '" + taken.string() + "'"), std::string::npos) << e;
  EXPECT_TRUE(fs::is_directory(taken / "inside"));
  EXPECT_NE(error_of([&] { snell::write_chart_csv(linear_chart(), "/nonexistent-snell-dir/c.csv"); })
                .find("/nonexistent-snell-dir/c.csv"), std::string::npos);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path().filename());
  EXPECT_EQ(files.size(), 3u) << "a temporary file was left behind";
}

TEST(ChartFiles, ASuccessfulPngWriteReplacesTheFileLeavingNoTemporary) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const fs::path dir = scratch_dir("replace");
  const fs::path png = dir / "chart.png";
  { std::ofstream(png) << "old"; }
  snell::write_chart_png(mesh_chart(), png.string(), 400, 300);
  EXPECT_EQ(read_png(png.string()).width, 400);
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir)) files.push_back(entry.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0], png);
}

TEST(ChartCsv, OneRowPerPointThenOnePerMarkerQuotedAndExact) {
  snell::Chart c;
  c.x = {"triangles", snell::AxisScale::log};
  c.y = {"error, RMS (mm)", snell::AxisScale::log};
  c.series.push_back(series("a \"fine\" mesh", {{100, 0.1}, {1000, 1e-7}}));
  c.series.push_back(series("b", {{50, 2.5}}));
  c.series[0].markers.push_back({"coarsest meeting 1e-6", 1000, 1e-7});
  c.series[1].markers.push_back({"limit", 75, 0, snell::ChartMarker::Kind::vertical_line});
  const fs::path path = scratch_dir("csv") / "chart.csv";
  snell::write_chart_csv(c, path.string());
  EXPECT_EQ(slurp(path),
            "series,triangles,\"error, RMS (mm)\",marker\n"
            "\"a \"\"fine\"\" mesh\",100,0.1,\n"
            "\"a \"\"fine\"\" mesh\",1000,1e-07,\n"
            "b,50,2.5,\n"
            "\"a \"\"fine\"\" mesh\",1000,1e-07,coarsest meeting 1e-6\n"
            "b,75,,limit\n");
}

TEST(ChartExample, TheHeadersExampleWorks) {  // chart.hpp's example, as it is written there
  const fs::path dir = scratch_dir("example");
  snell::Chart c;
  c.title = "Cooke triplet as meshes";
  c.x = {"triangles", snell::AxisScale::log};
  c.y.label = "RMS spot error (mm)";  // automatic: log here, the values span 5000-fold
  snell::ChartSeries& mesh = c.series.emplace_back();
  mesh.name = "mesh";
  mesh.points = {{1e3, 2e-4}, {1e4, 3e-6}, {1e5, 4e-8}};
  mesh.markers.push_back({"coarsest meeting 1e-6", 3e4, 9e-7, snell::ChartMarker::Kind::point});
  EXPECT_EQ(snell::resolved_scale(c, 'y'), snell::AxisScale::log);
  snell::write_chart_csv(c, (dir / "mesh.csv").string());
  EXPECT_EQ(slurp(dir / "mesh.csv"),
            "series,triangles,RMS spot error (mm),marker\n"
            "mesh,1000,2e-04,\nmesh,10000,3e-06,\nmesh,1e+05,4e-08,\n"  // shortest exact
            "mesh,30000,9e-07,coarsest meeting 1e-6\n");
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  snell::write_chart_png(c, (dir / "mesh.png").string());
  const Image im = read_png((dir / "mesh.png").string());
  EXPECT_EQ(im.width, 800);  // the default size
  EXPECT_EQ(im.height, 600);
  EXPECT_GT(pixels_like(im, snell::depth_rgb(0)), kMinSeriesPixels);
}

TEST(ChartPrint, SeriesAndEnums) {
  std::ostringstream os;
  os << mesh_chart().series[0] << ' ' << snell::AxisScale::log << ' ' << snell::SeriesStyle::points;
  EXPECT_EQ(os.str(), "ChartSeries{'singlet', 5 points, line_and_points, 1 marker} log points");
}

}  // namespace
