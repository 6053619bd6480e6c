// The shared singlet (../shared/data/lenses/singlet_nbk7_f100.json) against its reference figures
// (singlet_nbk7_f100.reference.json, from two independent lens programs that agree to 1e-12
// relative, paraxial to 1e-15): the neutral reader, the paraxial trace and real-ray spots.
#include <snell/core/error.hpp>
#include <snell/core/sequential.hpp>
#include <snell/geometry/lens_file.hpp>

#include "../support/singlet_reference.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

namespace {

using snell_test::lenses_dir;

TEST(NeutralLens, SingletParaxialFiguresMatchTheReference) {
  const snell::LensFile f = snell::read_neutral_lens(lenses_dir() + "singlet_nbk7_f100.json");
  const auto ref = snell_test::singlet_reference();
  ASSERT_EQ(f.lens.surfaces.size(), 2u);
  EXPECT_NEAR(f.wavelength_um, 0.5875618, 1e-15);
  // The glass index at the d line, the input to everything else (the reference's: 1.5168000345005883).
  // The Sellmeier sum is evaluated in double with about ten roundings: within 2 ulps (4.4e-16).
  EXPECT_NEAR(f.lens.surfaces[0].medium_after.index(f.wavelength_um), ref.at("n_N-BK7").get<double>(), 4.5e-16);
  snell_test::expect_singlet_paraxial(f);
}

TEST(NeutralLens, SingletSpotFiguresMatchTheReference) {
  const snell::LensFile f = snell::read_neutral_lens(lenses_dir() + "singlet_nbk7_f100.json");
  ASSERT_EQ(snell::hexapolar(20).size(), 1261u);
  snell_test::expect_singlet_spots(f);
}

TEST(NeutralLens, BadFilesNameTheFileAndField) {
  auto message = [](const std::string& path) -> std::string {
    try { snell::read_neutral_lens(path); } catch (const snell::InvalidInput& e) { return e.what(); }
    return "no exception";
  };
  EXPECT_NE(message("/nonexistent/lens.json").find("/nonexistent/lens.json: cannot read"), std::string::npos);
  const std::string bad = ::testing::TempDir() + "bad_lens.json";
  std::ofstream(bad) << R"({"units": "mm", "object": {"at_infinity": true}, "wavelength_nm": 587.56,
    "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": {"y_deg": [0]},
    "stop_surface": 1, "surfaces": [{"radius_mm": 50, "thickness_mm": 5, "medium_after": "UNOBTAINIUM"}]})";
  EXPECT_NE(message(bad).find("surfaces[0] (surface 1).medium_after \"UNOBTAINIUM\""), std::string::npos);
  std::ofstream(bad) << "{not json";
  EXPECT_NE(message(bad).find("not valid JSON"), std::string::npos);
  // A number too large for a double: nlohmann throws out_of_range, not parse_error (found by
  // fuzz_lens_json; it escaped as a non-InvalidInput exception).
  std::ofstream(bad) << "  6381e5456";
  EXPECT_NE(message(bad).find("not valid JSON"), std::string::npos) << message(bad);
  // A misspelt surface key is an error, not ignored.
  std::ofstream(bad) << R"({"units": "mm", "object": {"at_infinity": true}, "wavelength_nm": 587.56,
    "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": {"y_deg": [0]},
    "stop_surface": 1, "surfaces": [{"radius_mm": 50, "thickness_mm": 5, "medium_after": "AIR", "conik": -1}]})";
  EXPECT_NE(message(bad).find("surfaces[0] (surface 1): unknown field 'conik'"), std::string::npos) << message(bad);
  std::ofstream(bad) << R"({"units": "mm", "object": {"at_infinity": true}, "wavelength_nm": 587.56,
    "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": {"y_deg": [0]},
    "stop_surface": 1, "surfaces": [{"radius_mm": 50, "thickness_mm": 5, "medium_after": "AIR",
    "aspheric": [1, 2, 3, 4, 5, 6, 7, 8]}]})";
  EXPECT_NE(message(bad).find("surfaces[0] (surface 1).aspheric has 8 coefficients"), std::string::npos) << message(bad);
}

TEST(NeutralLens, AsphericCoefficientsAreRead) {
  // snell's extension of the neutral form: "aspheric": [A4, A6, ...] per surface.
  const std::string path = ::testing::TempDir() + "asphere_lens.json";
  std::ofstream(path) << R"({"units": "mm", "object": {"at_infinity": true}, "wavelength_nm": 587.5618,
    "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": {"y_deg": [0]},
    "stop_surface": 1, "surfaces": [
      {"radius_mm": 50, "conic": -0.5, "thickness_mm": 5, "medium_after": "AIR", "aspheric": [-1.5e-6, 2.5e-10]},
      {"radius_mm": null, "thickness_mm": 90, "medium_after": "AIR"}]})";
  const snell::LensFile f = snell::read_neutral_lens(path);
  EXPECT_EQ(f.lens.surfaces[0].aspheric, (std::vector<double>{-1.5e-6, 2.5e-10}));
  EXPECT_TRUE(f.lens.surfaces[1].aspheric.empty());
}

TEST(NeutralLens, AFiniteObjectAndObjectHeightsAreRead) {
  // snell's extensions: "object": {"distance_mm": D} and "fields": {"y_mm": [...]}; an object at
  // infinity with heights, both object forms, or both field forms are errors naming the field.
  const auto text = [](const std::string& object, const std::string& fields) {
    return R"({"units": "mm", "object": )" + object + R"(, "wavelength_nm": 587.5618,
      "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": )" + fields + R"(,
      "stop_surface": 1, "surfaces": [{"radius_mm": 50, "thickness_mm": 5, "medium_after": "AIR"},
      {"radius_mm": null, "thickness_mm": 90, "medium_after": "AIR"}]})";
  };
  const std::string path = ::testing::TempDir() + "finite_lens.json";
  std::ofstream(path) << text(R"({"distance_mm": 400})", R"({"type": "object_height_mm", "y_mm": [0, 12.5]})");
  const snell::LensFile f = snell::read_neutral_lens(path);
  EXPECT_EQ(f.lens.object_distance, 400);
  EXPECT_EQ(f.fields, (std::vector<snell::Field>{snell::Field::object_height(0), snell::Field::object_height(12.5)}));
  const auto message = [&](const std::string& object, const std::string& fields) -> std::string {
    std::ofstream(path) << text(object, fields);
    try { snell::read_neutral_lens(path); } catch (const snell::InvalidInput& e) { return e.what(); }
    return "no exception";
  };
  EXPECT_NE(message(R"({"at_infinity": true})", R"({"y_mm": [1]})").find(path + ": fields.y_mm: an object at infinity"), std::string::npos);
  EXPECT_NE(message(R"({"at_infinity": true, "distance_mm": 4})", R"({"y_deg": [1]})").find(path + ": object: give either"), std::string::npos);
  EXPECT_NE(message(R"({"distance_mm": 4})", R"({"y_deg": [1], "y_mm": [1]})").find(path + ": fields: give either"), std::string::npos);
  EXPECT_NE(message(R"({"distance_mm": 4})", R"({"type": "angle_deg", "y_mm": [1]})").find(path + ": fields.type \"angle_deg\" does not match"), std::string::npos);
}

// Field weights (snell's extension): "fields": {…, "weights": [w1, …]}, one per field, each ≥ 0;
// without it every field weighs 1. Bad weights name the file and the field.
TEST(NeutralLens, FieldWeightsAreRead) {
  const auto text = [](const std::string& fields) {
    return R"({"units": "mm", "object": {"at_infinity": true}, "wavelength_nm": 587.5618,
      "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10}, "fields": )" + fields + R"(,
      "stop_surface": 1, "surfaces": [{"radius_mm": 50, "thickness_mm": 5, "medium_after": "AIR"},
      {"radius_mm": null, "thickness_mm": 90, "medium_after": "AIR"}]})";
  };
  const std::string path = ::testing::TempDir() + "weights_lens.json";
  std::ofstream(path) << text(R"({"y_deg": [0, 3, 5]})");
  EXPECT_EQ(snell::read_neutral_lens(path).field_weights, (std::vector<double>{1, 1, 1}));
  std::ofstream(path) << text(R"({"y_deg": [0, 3, 5], "weights": [1, 0.5, 0.25]})");
  EXPECT_EQ(snell::read_neutral_lens(path).field_weights, (std::vector<double>{1, 0.5, 0.25}));
  const auto message = [&](const std::string& fields) -> std::string {
    std::ofstream(path) << text(fields);
    try { snell::read_neutral_lens(path); } catch (const snell::InvalidInput& e) { return e.what(); }
    return "no exception";
  };
  EXPECT_NE(message(R"({"y_deg": [0, 3], "weights": [1, -0.5]})").find(path + ": fields.weights[1] = -0.5 is not a finite number >= 0"), std::string::npos)
      << message(R"({"y_deg": [0, 3], "weights": [1, -0.5]})");
  EXPECT_NE(message(R"({"y_deg": [0, 3], "weights": [1]})").find(path + ": fields.weights: 1 weights for 2 fields"), std::string::npos);
  EXPECT_NE(message(R"({"y_deg": [0, 3], "weights": [1, "a"]})").find(path + ": fields.weights holds a non-number"), std::string::npos);
}

}  // namespace

namespace {

// Two singlets in vacuum (n = 1 after surfaces 2 and 4), the second behind an air gap.
snell::LensFile two_singlets() {
  snell::LensFile f;
  f.name = "two";
  f.wavelength_um = 0.5875618;
  f.entrance_pupil_diameter = 10;
  const snell::Medium glass = snell::Medium::constant(1.5, "glass");
  f.lens.surfaces = {{0.01, 0, 4, glass, 12, {}},
                     {-0.01, -1, 10, snell::Medium{}, 11, {}},
                     {0, 0, 2, glass, 8, {}},
                     {0.02, 0, 50, snell::Medium{}, 8, {}}};
  return f;
}

}  // namespace

TEST(LensSolids, EachSingletBecomesALensShapeAtItsVertex) {
  const std::vector<snell::SceneObject> solids = snell::lens_solids(two_singlets());
  ASSERT_EQ(solids.size(), 2u);
  EXPECT_EQ(solids[0].name, "element 1");
  EXPECT_EQ(solids[1].name, "element 2");
  EXPECT_EQ(solids[0].medium.index(0.5875618), 1.5);
  const auto& a = std::get<snell::AnalyticSolid>(solids[0].shape);
  const auto& b = std::get<snell::AnalyticSolid>(solids[1].shape);
  const auto& la = std::get<snell::LensShape>(a.shape());
  EXPECT_EQ(la.front.curvature, 0.01);
  EXPECT_EQ(la.back.curvature, -0.01);
  EXPECT_EQ(la.back.conic, -1);
  EXPECT_EQ(la.thickness, 4);
  EXPECT_EQ(la.semi_diameter, 12);  // the larger of the two surfaces'
  EXPECT_EQ(a.placement().translation.z, 0);
  EXPECT_EQ(b.placement().translation.z, 14);  // 4 + 10
  EXPECT_EQ(std::get<snell::LensShape>(b.shape()).back.curvature, 0.02);
}

TEST(LensSolids, RefusesWhatALensShapeCannotBe) {
  auto message = [](const snell::LensFile& f) {
    try {
      (void)snell::lens_solids(f);
    } catch (const snell::InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  snell::LensFile cemented = two_singlets();
  cemented.lens.surfaces[1].medium_after = snell::Medium::constant(1.7, "flint");
  EXPECT_EQ(message(cemented), "two: surface 1: only singlets in air become solids (no cemented groups)");
  snell::LensFile last = two_singlets();
  last.lens.surfaces[2].medium_after = snell::Medium{};
  last.lens.surfaces[3].medium_after = snell::Medium::constant(1.5, "glass");
  EXPECT_EQ(message(last), "two: surface 4: a glass after the last surface does not make a solid");
  snell::LensFile asphere = two_singlets();
  asphere.lens.surfaces[3].aspheric = {1e-6};
  EXPECT_EQ(message(asphere), "two: surface 4: aspheric terms do not make a LensShape solid");
  // Surfaces that cross before the edge (issue 8 §3): R = ±20 mm, 1 mm thick, out to 12 mm, where
  // each sag is 4 mm: the edge is 1 − 4 − 4 = −7 mm thick. Both surfaces and the height named.
  snell::LensFile crossing = two_singlets();
  crossing.lens.surfaces[0].curvature = 0.05;
  crossing.lens.surfaces[1].curvature = -0.05;
  crossing.lens.surfaces[1].conic = 0;
  crossing.lens.surfaces[0].thickness = 1;
  EXPECT_EQ(message(crossing),
            "two: surface 1: surfaces 1 and 2 cross: the edge thickness at height 12 mm (the "
            "semi-diameter) is -7 mm");
  // A negative axial thickness is refused by the solid, under the singlet's surface.
  snell::LensFile negative = two_singlets();
  negative.lens.surfaces[2].thickness = -2;
  EXPECT_NE(message(negative).find("two: surface 3: element 2: AnalyticSolid: lens thickness"), std::string::npos)
      << message(negative);
}
