// write_ray_fan_png (viz/png.hpp): images read back with vtkPNGReader and judged by pixel
// statistics — not blank, the right size, distinct hues for distinct wavelengths, heavier rays on
// top — plus atomic writes and the errors.
#include "png_image.hpp"
#include "sample_fan.hpp"

#include <snell/core/error.hpp>
#include <snell/core/medium.hpp>
#include <snell/core/trace.hpp>
#include <snell/viz/from_trace.hpp>
#include <snell/viz/png.hpp>


#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The sample fan (seven rays of ~2.2 mm, a 4 mm interface, a 4 × 1.5 mm block) fills a good part
// of a 400 × 300 view; 0.5 % of the pixels fails if, say, only the interface were drawn, and the
// background must still be most of the image.
constexpr double kMinInkFraction = 0.005;
constexpr double kMaxInkFraction = 0.6;
// Each of the spectral fan's three colours covers ~1000 pixels (seven 2-px lines of ~70 px);
// 100 leaves a wide margin for anti-aliasing and framing.
constexpr int kMinHuePixels = 100;
// A channel "dominates" when it exceeds both others by this much (of 255): far above any
// rounding, well below the gap between the channels of a saturated spectral colour.
constexpr int kDominance = 40;

constexpr const char* kNoDisplay =
    "no X display (DISPLAY unset): VTK's OpenGL window needs an X server even off-screen; "
    "run the tests under `xvfb-run -a ctest`";

// One directory per test process: ctest -j runs the tests of one executable side by side.
fs::path scratch_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("snell_viz_png_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}


using snell_test::Image;
using snell_test::read_png;

double ink_fraction(const Image& im) {
  if (im.pixels.empty()) return 0;
  const std::array<int, 3> bg = im.pixels.front();  // a corner: inside the margin
  const auto ink = std::count_if(im.pixels.begin(), im.pixels.end(),
                                 [&](const std::array<int, 3>& p) { return p != bg; });
  return static_cast<double>(ink) / static_cast<double>(im.pixels.size());
}

// Pixels whose channel c exceeds both others by kDominance.
int dominated_by(const Image& im, int c) {
  int n = 0;
  for (const auto& p : im.pixels) {
    const int v = p[static_cast<std::size_t>(c)];
    bool dominant = true;
    for (int k = 0; k < 3; ++k) {
      if (k != c && v < p[static_cast<std::size_t>(k)] + kDominance) dominant = false;
    }
    n += dominant ? 1 : 0;
  }
  return n;
}

snell::ViewOptions small(snell::View view = snell::View::cross_section,
                         snell::Background bg = snell::Background::dark) {
  snell::ViewOptions o;
  o.width = 400;
  o.height = 300;
  o.view = view;
  o.background = bg;
  return o;
}

class RayFanPng
    : public ::testing::TestWithParam<std::tuple<snell::View, snell::Background>> {};

TEST_P(RayFanPng, WritesANonBlankImageOfTheRightSize) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const auto [view, background] = GetParam();
  const snell::ViewOptions options = small(view, background);
  SCOPED_TRACE(::testing::PrintToString(options));
  const std::string path = (scratch_dir("param") / "fan.png").string();

  snell::write_ray_fan_png(snell::test::sample_fan_with_block(), path, options);

  ASSERT_TRUE(fs::exists(path)) << path;
  const Image im = read_png(path);
  EXPECT_EQ(im.width, 400);
  EXPECT_EQ(im.height, 300);
  EXPECT_EQ(im.components, 3);  // RGB
  const double ink = ink_fraction(im);
  EXPECT_GT(ink, kMinInkFraction) << path;
  EXPECT_LT(ink, kMaxInkFraction) << path;
  const std::array<int, 3> corner = im.at(0, 0);
  if (background == snell::Background::white) {
    EXPECT_EQ(corner, (std::array<int, 3>{255, 255, 255}));
  } else {
    EXPECT_LT(corner[0] + corner[1] + corner[2], 3 * 64);
  }
}

INSTANTIATE_TEST_SUITE_P(
    ViewsAndBackgrounds, RayFanPng,
    ::testing::Combine(::testing::Values(snell::View::cross_section, snell::View::perspective),
                       ::testing::Values(snell::Background::dark, snell::Background::white)),
    [](const auto& test_param) {
      const bool section = std::get<0>(test_param.param) == snell::View::cross_section;
      const bool dark = std::get<1>(test_param.param) == snell::Background::dark;
      return std::string(section ? "cross_section_" : "perspective_") + (dark ? "dark" : "white");
    });

TEST(RayFanPngColours, WavelengthsShowAsDistinctHues) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const std::string path = (scratch_dir("hues") / "spectrum.png").string();
  snell::write_ray_fan_png(snell::test::spectral_fan(), path, small());
  const Image im = read_png(path);
  EXPECT_GT(dominated_by(im, 0), kMinHuePixels) << "red (650 nm) " << path;
  EXPECT_GT(dominated_by(im, 1), kMinHuePixels) << "green (530 nm) " << path;
  EXPECT_GT(dominated_by(im, 2), kMinHuePixels) << "blue (450 nm) " << path;
}

TEST(RayFanPngColours, HeavierRaysAreDrawnOnTop) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  // Two rays along the same line: a heavy red one listed first, a faint blue one after it.
  snell::RayFan fan;
  snell::RayPolyline heavy, light;
  heavy.points = light.points = {{-1, 0, 0}, {1, 0, 0}};
  heavy.wavelength_nm = 650;
  heavy.weight = 1;
  light.wavelength_nm = 450;
  light.weight = 0.01;
  fan.rays = {heavy, light};
  fan.interfaces.push_back({{-1, 0, -1}, {1, 0, 1}});  // something to frame a 2 × 2 box
  snell::ViewOptions options = small();
  options.fade_by_weight = false;
  options.line_width = 4;
  const std::string path = (scratch_dir("order") / "order.png").string();
  snell::write_ray_fan_png(fan, path, options);
  const Image im = read_png(path);
  int red = 0, blue = 0;
  for (int x = 150; x < 190; ++x) {  // along the horizontal ray, left of the crossing
    for (int y = im.height / 2 - 3; y <= im.height / 2 + 3; ++y) {
      const auto p = im.at(x, y);
      red += p[0] > p[2] + kDominance ? 1 : 0;
      blue += p[2] > p[0] + kDominance ? 1 : 0;
    }
  }
  EXPECT_GT(red, 40) << path;
  EXPECT_EQ(blue, 0) << path;
}

TEST(RayFanPngColours, ColourByWeightAndDepthDrawSomething) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  snell::RayFan fan = snell::test::sample_fan_with_block();
  for (std::size_t i = 0; i < fan.rays.size(); ++i) fan.rays[i].weight = std::pow(0.3, double(i));
  const fs::path dir = scratch_dir("maps");
  for (snell::ColorBy by : {snell::ColorBy::weight, snell::ColorBy::depth}) {
    snell::ViewOptions options = small();
    options.color_by = by;
    const std::string path = (dir / "map.png").string();
    snell::write_ray_fan_png(fan, path, options);
    EXPECT_GT(ink_fraction(read_png(path)), kMinInkFraction) << by;
  }
}

TEST(RayFanPngViews, OtherPlanesAndAMissedSurfaceDrawSomething) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const fs::path dir = scratch_dir("planes");
  for (snell::SectionPlane plane : {snell::SectionPlane::xy, snell::SectionPlane::yz}) {
    snell::ViewOptions options = small();
    options.plane = plane;
    options.framing = snell::Framing::everything;
    const std::string path = (dir / "plane.png").string();
    snell::write_ray_fan_png(snell::test::sample_fan_with_block(), path, options);
    EXPECT_GT(ink_fraction(read_png(path)), kMinInkFraction) << plane;
  }
  // A section far from the block: the block is drawn whole, translucent.
  snell::RayFan block_only = snell::test::sample_fan_with_block();
  block_only.rays.clear();
  block_only.interfaces.clear();
  snell::ViewOptions options = small();
  options.section_offset = 50.0;
  const std::string path = (dir / "missed.png").string();
  snell::write_ray_fan_png(block_only, path, options);
  EXPECT_GT(ink_fraction(read_png(path)), 0.1) << path;
}

TEST(RayFanPngViews, AnEmptyFanIsJustTheBackground) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const std::string path = (scratch_dir("empty") / "empty.png").string();
  snell::write_ray_fan_png(snell::RayFan{}, path, small());
  EXPECT_EQ(ink_fraction(read_png(path)), 0.0);
}

TEST(RayFanPngViews, ATracedSceneDrawsEndToEnd) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  // A ball (analytic) beside a block (mesh) of dense flint under light of three wavelengths from a
  // point: Fresnel reflections, TIR inside the block, and dispersion enough (V_d = 25.7) that the
  // colours part after the ball.
  snell::Scene scene;
  const snell::Medium& glass = snell::material("N-SF11");
  scene.objects.push_back({"ball", glass, 0, snell::AnalyticSolid(snell::SphereShape{1.0},
                                                                  {{1, 0, 0, 0, 1, 0, 0, 0, 1},
                                                                   {-1.5, 0, 0}})});
  scene.objects.push_back({"block", glass, 0, snell::box({0.5, -1, -1}, {2.5, 1, 1})});
  snell::Source source;
  source.name = "lamp";
  snell::PointSource point;
  point.position = {0, 0, 4};
  point.axis = {0, 0, -1};
  point.half_angle_deg = 35;
  point.count = 15;
  source.shape = point;
  source.wavelengths_um = {0.45, 0.53, 0.65};
  scene.sources.push_back(source);
  const snell::Tracer tracer(scene);
  const snell::RayFan fan = snell::ray_fan_from_trace(tracer.scene(), tracer.trace());
  const fs::path dir = scratch_dir("traced");
  for (snell::View view : {snell::View::cross_section, snell::View::perspective}) {
    snell::ViewOptions options = small(view);
    options.width = 600;
    options.height = 450;
    const std::string path =
        (dir / (view == snell::View::cross_section ? "section.png" : "perspective.png")).string();
    snell::write_ray_fan_png(fan, path, options);
    const Image im = read_png(path);
    EXPECT_GT(ink_fraction(im), 0.05) << path;
    EXPECT_GT(dominated_by(im, 0), kMinHuePixels) << "red " << path;
    EXPECT_GT(dominated_by(im, 2), kMinHuePixels) << "blue " << path;
  }
}

TEST(RayFanPngFiles, OverwritesAtomicallyLeavingNoTemporaryFile) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const fs::path dir = scratch_dir("atomic");
  const fs::path path = dir / "fan.png";
  { std::ofstream(path) << "old"; }
  snell::write_ray_fan_png(snell::test::sample_fan(), path.string(), small());
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  EXPECT_EQ(files[0], path);
  EXPECT_EQ(read_png(path.string()).width, 400);
}

TEST(RayFanPngErrors, UnwritablePathThrowsWithThePath) {
  if (!snell::offscreen_rendering_available()) GTEST_SKIP() << kNoDisplay;
  const std::string path = "/nonexistent-snell-dir/fan.png";
  try {
    snell::write_ray_fan_png(snell::test::sample_fan(), path, small());
    FAIL() << "expected snell::InvalidInput";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(RayFanPngErrors, BadOptionsAndFansAreRefusedBeforeRendering) {
  // No display needed: both are checked first.
  const std::string path = (fs::temp_directory_path() / "snell_viz_never_written.png").string();
  fs::remove(path);
  snell::ViewOptions options;
  options.width = 0;
  try {
    snell::write_ray_fan_png(snell::test::sample_fan(), path, options);
    FAIL() << "expected snell::InvalidInput";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("write_ray_fan_png: ViewOptions::width"),
              std::string::npos)
        << e.what();
  }
  snell::RayFan fan = snell::test::sample_fan();
  fan.rays[2].points.resize(1);
  try {
    snell::write_ray_fan_png(fan, path);
    FAIL() << "expected snell::InvalidInput";
  } catch (const snell::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("ray 2"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
}

}  // namespace
