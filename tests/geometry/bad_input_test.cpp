// The bad-input catalogue of issue 8 §3: for every file format snell reads, files that are
// truncated, malformed, non-finite, out of range, absurd in their counts or physically impossible,
// each refused with a snell::InvalidInput that names the file, the line or element and what is
// wrong. One row per file; the test writes it into a fresh folder, reads it with the format's
// reader and checks the parts of the message. docs/RELIABILITY.md tabulates the rows together with
// the older tests of each reader that this table does not repeat.
#include <snell/core/error.hpp>
#include <snell/core/trace.hpp>
#include <snell/geometry/lens_file.hpp>
#include <snell/geometry/mesh_io.hpp>
#include <snell/geometry/scene_file.hpp>
#include <snell/geometry/snell_lens_file.hpp>
#include <snell/geometry/zmx_file.hpp>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace std::string_literals;

enum class Reader {
  Mesh,        // read_mesh
  Scene,       // read_scene (the scene's meshes beside it)
  NeutralLens, // read_neutral_lens
  SnellLens,   // read_snell_lens_file
  Zmx,         // read_zmx_lens
};

struct Case {
  std::string id;
  std::string file;  // written into the test's folder
  std::string text;
  Reader reader;
  std::vector<std::string> parts;  // each must appear in the message
  std::string aux_file = "";       // a second file beside it (a scene's mesh)
  std::string aux_text = "";
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.id; }

// ---- the texts the cases vary ------------------------------------------------------------------

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("replaced: '" + from + "' not in the text");
  return text.replace(at, from.size(), to);
}

std::string cut(const std::string& text, const std::string& before) {
  const auto at = text.find(before);
  if (at == std::string::npos) throw std::logic_error("cut: '" + before + "' not in the text");
  return text.substr(0, at);
}

std::string ply_header(const std::string& format, std::uint64_t nv, std::uint64_t nf) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

template <class T>
std::string bytes_of(std::initializer_list<T> values) {
  std::string s;
  for (const T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof v);  // little-endian host
  return s;
}

std::string ply_binary_face(std::int32_t a, std::int32_t b, std::int32_t c) {
  return "\x03"s + bytes_of<std::int32_t>({a, b, c});
}

std::string binary_stl(std::uint32_t claimed, const std::string& records) {
  return std::string(80, ' ') + bytes_of<std::uint32_t>({claimed}) + records;
}

std::string stl_record(float x0) {
  return bytes_of<float>({0, 0, 1, x0, 0, 0, 1, 0, 0, 0, 1, 0}) + std::string(2, '\0');
}

const std::string kStlAscii =
    "solid t\n"
    "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n endloop\nendfacet\n"
    "endsolid t\n";

// A regular tetrahedron, outward; a second sharing its edge (0, 1): non-manifold there.
const std::string kTetOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const std::string kBowtieOff =
    "OFF\n6 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 0\n0 0 -1\n"
    "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n3 0 1 4\n3 0 5 1\n3 0 4 5\n3 1 5 4\n";
// Vertices 0, 1, 2 on a line: face (0, 1, 2) has zero area.
const std::string kFlatOff = "OFF\n4 4 0\n0 0 0\n1 0 0\n2 0 0\n0 1 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 2 0 3\n";

std::string scene_with_mesh(const std::string& mesh) {
  return "{\n  \"ambient\": \"air\",\n  \"objects\": [{\"name\": \"thing\", \"material\": \"N-BK7\",\n"
         "    \"shape\": {\"mesh\": \"" + mesh + "\"}}]\n}\n";
}
const std::string kScene =
    "{\n  \"ambient\": \"air\",\n  \"objects\": [{\"name\": \"ball\", \"material\": \"N-BK7\",\n"
    "    \"shape\": {\"sphere\": {\"radius\": 2}}}]\n}\n";

const std::string kJsonLens = R"({
  "name": "singlet",
  "units": "mm",
  "wavelength_nm": 587.5618,
  "object": {"at_infinity": true},
  "aperture": {"type": "entrance_pupil_diameter", "value_mm": 10.0},
  "fields": {"y_deg": [0.0, 5.0]},
  "stop_surface": 1,
  "glasses": {"N-BK7": {"formula": "sellmeier", "B": [1.03961212, 0.231792344, 1.01046945],
                        "C_um2": [0.00600069867, 0.0200179144, 103.560653]}},
  "surfaces": [
    {"radius_mm": 102.4, "thickness_mm": 3.6, "medium_after": "N-BK7", "semi_diameter_mm": 12.7},
    {"radius_mm": -102.4, "thickness_mm": 98.8, "medium_after": "AIR", "semi_diameter_mm": 12.7}
  ]
}
)";

const std::string kSnellLens =
    "snell-lens 1\n"
    "name         singlet\n"
    "units        mm\n"
    "wavelengths  d\n"
    "aperture     epd 10\n"
    "fields       0 5\n"
    "object       infinity\n"
    "stop   102.4    3.6        N-BK7   12.7\n"
    "       -102.4   98.8       air     12.7\n"
    "image\n";

std::string zmx_text() {
  std::ifstream in(std::string(SNELL_GEOMETRY_TEST_DATA) + "/singlet_nbk7_f100.zmx", std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// ---- the catalogue ------------------------------------------------------------------------------

std::vector<Case> catalogue() {
  const std::string zmx = zmx_text();
  const std::string tet3 = "0 0 0\n1 0 0\n0 1 0\n";
  return {
      // PLY, ASCII
      {"PlyAsciiTruncatedInTheVertices", "cut.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n", Reader::Mesh,
       {"the header claims 3 vertices, which needs at least 18 bytes, but the file has only 12 bytes after its header"}},
      {"PlyAsciiInfiniteCoordinate", "inf.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n",
       Reader::Mesh, {"vertex 1 has a non-finite coordinate"}},
      {"PlyAsciiWordForANumber", "word.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 one 0\n0 1 0\n3 0 1 2\n",
       Reader::Mesh, {"line 11: 'one' is not a number (vertex 1, property y)"}},
      {"PlyAsciiNegativeIndex", "negative.ply", ply_header("ascii", 3, 1) + tet3 + "3 0 -1 2\n", Reader::Mesh,
       {"face 0 refers to vertex -1 but there are 3 vertices"}},
      {"PlyAsciiAbsurdVertexCount", "huge_v.ply", ply_header("ascii", 1000000000000ull, 1) + tet3,
       Reader::Mesh, {"the header claims 1000000000000 vertices"}},
      // PLY, binary
      {"PlyBinaryTruncatedInTheVertices", "cut_bin.ply", ply_header("binary_little_endian", 3, 1) + std::string(20, '\0'),
       Reader::Mesh, {"the header claims 3 vertices, which needs at least 36 bytes, but the file has only 20 bytes"}},
      {"PlyBinaryIndexOutOfRange", "index_bin.ply",
       ply_header("binary_little_endian", 3, 1) + bytes_of<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}) + ply_binary_face(0, 1, 7),
       Reader::Mesh, {"face 0 refers to vertex 7 but there are 3 vertices"}},
      {"PlyBinaryInfiniteCoordinate", "inf_bin.ply",
       ply_header("binary_little_endian", 3, 1) +
           bytes_of<float>({std::numeric_limits<float>::infinity(), 0, 0, 1, 0, 0, 0, 1, 0}) + ply_binary_face(0, 1, 2),
       Reader::Mesh, {"vertex 0 has a non-finite coordinate"}},
      {"PlyBinaryBigEndianAbsurdFaceCount", "huge_be.ply",
       ply_header("binary_big_endian", 3, 1000000000000ull) + std::string(36, '\0'), Reader::Mesh,
       {"the header claims 1000000000000 faces"}},
      // OBJ
      {"ObjTruncatedVertex", "cut.obj", "v 0 0 0\nv 1 0", Reader::Mesh, {"line 2", "three coordinates"}},
      {"ObjInfiniteCoordinate", "inf.obj", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n", Reader::Mesh,
       {"vertex 2 has a non-finite coordinate"}},
      {"ObjIndexZero", "zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", Reader::Mesh,
       {"line 4: face 0: OBJ index 0 (indices count from 1, or back from -1)"}},
      {"ObjRelativeIndexBeforeTheFirstVertex", "relative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -5 1 2\n",
       Reader::Mesh,
       {"line 4: face 0: relative index -5 reaches before the first vertex (3 vertices so far)"}},
      {"ObjFaceReferenceNotAnInteger", "word.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x/1\n", Reader::Mesh,
       {"line 4: face 0: vertex reference 'x/1' does not start with an integer index"}},
      {"ObjFaceOfTwoVertices", "two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", Reader::Mesh,
       {"line 4: face 0 has 2 vertices; a face needs at least 3"}},
      // STL, ASCII
      {"StlAsciiTruncatedInAFacet", "cut_ascii.stl", cut(kStlAscii, "  vertex 0 1 0"), Reader::Mesh,
       {"line 5: truncated: the file ends inside triangle 0, after 2 of its 3 corners"}},
      {"StlAsciiTruncatedBetweenFacets", "cut_between.stl", cut(kStlAscii, "endsolid"), Reader::Mesh,
       {"line 8: truncated: the file ends after 1 triangles without its 'endsolid' line"}},
      {"StlAsciiWordForANumber", "word_ascii.stl", replaced(kStlAscii, "vertex 1 0 0", "vertex 1 x 0"),
       Reader::Mesh, {"line 5", "'x'"}},
      {"StlAsciiNanCoordinate", "nan_ascii.stl", replaced(kStlAscii, "vertex 1 0 0", "vertex 1 nan 0"),
       Reader::Mesh, {"non-finite"}},
      // STL, binary
      {"StlBinaryLongerThanItsCount", "long.stl", binary_stl(1, stl_record(0) + stl_record(0) + stl_record(0)),
       Reader::Mesh, {"the header claims 1 triangles (134 bytes) but the file has 234 bytes"}},
      {"StlBinaryNanCoordinate", "nan.stl", binary_stl(1, stl_record(std::numeric_limits<float>::quiet_NaN())),
       Reader::Mesh, {"triangle 0, corner 0 has a non-finite coordinate"}},
      {"StlBinaryAbsurdCount", "huge.stl", binary_stl(4000000000u, stl_record(0)), Reader::Mesh,
       {"truncated: the header claims 4000000000 triangles"}},
      // OFF
      {"OffTruncatedInTheVertices", "cut_v.off", "OFF\n3 1 0\n0 0 0\n", Reader::Mesh,
       {"the header claims 3 vertices and 1 faces, which need at least 20 bytes, but the file has only 16 bytes"}},
      {"OffTruncatedInTheFaces", "cut_f.off", "OFF\n3 2 0\n" + tet3 + "3 0 1 2\n", Reader::Mesh,
       {"truncated: the file ends after 1 of 2 faces"}},
      {"OffMalformedCounts", "counts.off", "OFF\nthree 1 0\n" + tet3, Reader::Mesh,
       {"line 2: expected the counts 'vertices faces edges'"}},
      {"OffNanCoordinate", "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n", Reader::Mesh,
       {"vertex 1 has a non-finite coordinate"}},
      {"OffAbsurdVertexCount", "huge_v.off", "OFF\n1000000000000 1 0\n" + tet3, Reader::Mesh,
       {"the header claims 1000000000000 vertices and 1 faces", "but the file has only"}},
      {"OffAbsurdFaceCount", "huge_f.off", "OFF\n3 1000000000000 0\n" + tet3 + "3 0 1 2\n", Reader::Mesh,
       {"the header claims 3 vertices and 1000000000000 faces", "but the file has only"}},
      {"OffFaceOfOneVertex", "one.off", "OFF\n3 1 0\n" + tet3 + "1 0\n", Reader::Mesh,
       {"line 6: face 0 has 1 vertices; a face needs at least 3"}},
      // Scene JSON, and the meshes a scene uses
      {"SceneTruncated", "cut.json", cut(kScene, "\"shape\""), Reader::Scene, {":4: ", "not valid JSON"}},
      {"SceneRadiusBeyondADouble", "huge.json", replaced(kScene, "\"radius\": 2", "\"radius\": 1e999"),
       Reader::Scene, {":4: objects[0].shape.sphere: not valid JSON: ", "number overflow parsing '1e999'"}},
      {"SceneUnknownMaterial", "glass.json", replaced(kScene, "N-BK7", "N-BK8"), Reader::Scene,
       {":3: objects[0].material: unknown material 'N-BK8'"}},
      {"SceneNonManifoldMesh", "bowtie.json", scene_with_mesh("bowtie.off"), Reader::Scene,
       {":4: objects[0].shape.mesh: ", "bowtie.off: does not bound a solid", "non-manifold",
        "edge (0, 1) is shared by 4 face(s), not 2"},
       "bowtie.off", kBowtieOff},
      {"SceneOpenMesh", "open.json", scene_with_mesh("open.off"), Reader::Scene,
       {":4: objects[0].shape.mesh: ", "open.off: does not bound a solid", "open (3 boundary edges",
        "edge (1, 2) is shared by 1 face(s), not 2"},
       "open.off", replaced(replaced(kTetOff, "4 4 0", "4 3 0"), "3 1 2 3\n", "")},
      {"SceneZeroAreaTriangle", "flat.json", scene_with_mesh("flat.off"), Reader::Scene,
       {":4: objects[0].shape.mesh: ", "flat.off: does not bound a solid", "degenerate (e.g. face"},
       "flat.off", kFlatOff},
      {"SceneMeshWithANanVertex", "nan_mesh.json", scene_with_mesh("nan.off"), Reader::Scene,
       {":4: objects[0].shape.mesh: ", "nan.off: vertex 3 has a non-finite coordinate"}, "nan.off",
       replaced(kTetOff, "0 0 1\n", "0 0 nan\n")},
      // Neutral lens JSON
      {"LensJsonTruncated", "cut.json", cut(kJsonLens, "\"surfaces\""), Reader::NeutralLens, {"not valid JSON"}},
      {"LensJsonUnitsMissing", "nounits.json", replaced(kJsonLens, "\"units\": \"mm\",", ""), Reader::NeutralLens,
       {"units"}},
      {"LensJsonUnitsWrong", "inches.json", replaced(kJsonLens, "\"units\": \"mm\"", "\"units\": \"in\""),
       Reader::NeutralLens, {"units \"in\": only \"mm\" is read"}},
      {"LensJsonUnknownGlass", "glass.json", replaced(kJsonLens, "\"medium_after\": \"N-BK7\"", "\"medium_after\": \"N-BK8\""),
       Reader::NeutralLens, {"surfaces[0] (surface 1).medium_after \"N-BK8\" is not AIR or a listed glass"}},
      {"LensJsonNegativeThickness", "negative.json", replaced(kJsonLens, "\"thickness_mm\": 3.6", "\"thickness_mm\": -3.6"),
       Reader::NeutralLens, {"surfaces[0] (surface 1).thickness_mm -3.6 inside \"N-BK7\" is not positive"}},
      {"LensJsonNumberBeyondADouble", "huge.json", replaced(kJsonLens, "102.4,", "1e999,"), Reader::NeutralLens,
       {"not valid JSON"}},
      {"LensJsonSurfacesCross", "crossing.json",
       replaced(replaced(replaced(kJsonLens, "102.4,", "20,"), "-102.4,", "-20,"), "\"thickness_mm\": 3.6", "\"thickness_mm\": 1"),
       Reader::NeutralLens,
       {"surfaces[0] (surface 1): surfaces 1 and 2 cross: the edge thickness at height 12.7 mm (the semi-diameter) is -"}},
      // snell's .lens
      {"SnellLensTruncatedInASurfaceLine", "cut.lens", cut(kSnellLens, "    3.6") + "\n", Reader::SnellLens,
       {":8: ", "surface 1: 1 column(s)"}},
      {"SnellLensInfiniteThickness", "inf.lens", replaced(kSnellLens, "3.6", "inf"), Reader::SnellLens,
       {":8: ", "surface 1 thickness: 'inf' is not a finite number"}},
      {"SnellLensNegativeThickness", "negative.lens", replaced(kSnellLens, "3.6", "-3.6"), Reader::SnellLens,
       {":8: ", "surface 1: thickness -3.6 inside 'N-BK7' is not positive"}},
      {"SnellLensUnitsWrong", "cm.lens", replaced(kSnellLens, "units        mm", "units        cm"),
       Reader::SnellLens, {":3: ", "units: only 'units mm' is read"}},
      {"SnellLensSurfacesCross", "crossing.lens",
       replaced(replaced(replaced(kSnellLens, "102.4 ", "20    "), "-102.4", "-20   "), "3.6", "1  "),
       Reader::SnellLens,
       {":8: surface 1: surfaces 1 and 2 cross: the edge thickness at height 12.7 mm (the semi-diameter) is -"}},
      // Zemax .zmx
      {"ZmxTruncatedBeforeTheLastSurfaces", "cut.zmx", cut(zmx, "SURF 2"), Reader::Zmx,
       {":53: the file ends here: needs SURF 0 (object), at least one lens surface and the image surface; found 2 SURF block(s)"}},
      {"ZmxNegativeThickness", "negative.zmx", replaced(zmx, "DISZ 3.6", "DISZ -3.6"), Reader::Zmx,
       {":50: ", "DISZ -3.6 on SURF 1 inside glass 'N-BK7' is not positive"}},
      {"ZmxUnknownGlass", "glass.zmx", replaced(zmx, "GLAS N-BK7", "GLAS N-BK8"), Reader::Zmx,
       {":51: ", "GLAS: unknown glass 'N-BK8'"}},
      {"ZmxUnitsWrong", "inches.zmx", replaced(zmx, "UNIT MM", "UNIT IN"), Reader::Zmx, {":6: ", "UNIT"}},
      {"ZmxNanCurvature", "nan.zmx", replaced(zmx, "CURV 9.765625E-3", "CURV nan"), Reader::Zmx, {"nan"}},
      {"ZmxSurfacesCross", "crossing.zmx",
       replaced(replaced(replaced(zmx, "CURV 9.765625E-3", "CURV 5E-2"), "CURV -9.765625E-3", "CURV -5E-2"), "DISZ 3.6", "DISZ 1"),
       Reader::Zmx, {":50: SURF 1: surfaces 1 and 2 cross: the edge thickness at height 12.7 mm (the semi-diameter) is -"}},
  };
}

class BadInput : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("snell_bad_input_test_" + std::to_string(::getpid()) + "_" + GetParam().id);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

void read_with(Reader reader, const std::string& path) {
  switch (reader) {
    case Reader::Mesh: (void)snell::read_mesh(path); return;
    case Reader::Scene: (void)snell::read_scene(path); return;
    case Reader::NeutralLens: (void)snell::read_neutral_lens(path); return;
    case Reader::SnellLens: (void)snell::read_snell_lens_file(path); return;
    case Reader::Zmx: (void)snell::read_zmx_lens(path); return;
  }
}

TEST_P(BadInput, IsRefusedNamingTheFileTheElementAndTheFault) {
  const Case& c = GetParam();
  const std::string path = (dir_ / c.file).string();
  std::ofstream(path, std::ios::binary) << c.text;
  if (!c.aux_file.empty()) std::ofstream(dir_ / c.aux_file, std::ios::binary) << c.aux_text;
  const auto start = std::chrono::steady_clock::now();
  std::string message;
  try {
    read_with(c.reader, path);
    FAIL() << c.file << " was accepted";
  } catch (const snell::InvalidInput& e) {
    message = e.what();
  }
  // Refused fast: the absurd counts are compared with the file's size before anything is allocated.
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
  RecordProperty("message", message);  // --gtest_output=json lists them (RELIABILITY.md's table)
  EXPECT_EQ(message.rfind(path + ":", 0), 0u) << message;
  for (const std::string& part : c.parts) EXPECT_NE(message.find(part), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<Case>& row) { return row.param.id; });

// Units may be left out of a .lens and a .zmx file (LENS_FILES.md: millimetres, Zemax's default
// too); the neutral JSON requires them (LensJsonUnitsMissing above).
TEST(BadInputAccepted, UnitsLeftOutOfALensOrZmxFileAreMillimetres) {
  const fs::path dir = fs::temp_directory_path() / ("snell_bad_input_test_" + std::to_string(::getpid()) + "_units");
  fs::create_directories(dir);
  std::ofstream(dir / "nounits.lens") << replaced(kSnellLens, "units        mm\n", "");
  std::ofstream(dir / "nounits.zmx") << replaced(zmx_text(), "UNIT MM X W X CM MR CPMM\n", "");
  const snell::LensFile a = snell::read_snell_lens_file((dir / "nounits.lens").string());
  const snell::LensFile b = snell::read_zmx_lens((dir / "nounits.zmx").string());
  EXPECT_EQ(a.lens.surfaces.at(0).thickness, 3.6);
  EXPECT_EQ(b.lens.surfaces.at(0).thickness, 3.6);
  fs::remove_all(dir);
}

// Orientation is not required of a scene's mesh: the tracer decides inside and outside by
// containment (scene_file.cpp, read_mesh_file), so a closed manifold mesh with one face turned
// the wrong way is read, and traced, as the solid it bounds.
TEST(BadInputAccepted, InconsistentlyOrientedMeshIsReadAsTheSolidItBounds) {
  const fs::path dir = fs::temp_directory_path() / ("snell_bad_input_test_" + std::to_string(::getpid()) + "_flip");
  fs::create_directories(dir);
  std::ofstream(dir / "flipped.off") << replaced(kTetOff, "3 1 2 3\n", "3 1 3 2\n");
  std::ofstream(dir / "flipped.json") << scene_with_mesh("flipped.off");
  const snell::Scene scene = snell::read_scene((dir / "flipped.json").string());
  EXPECT_NO_THROW(snell::Tracer{scene});
  fs::remove_all(dir);
}

// The Tracer refuses a mesh edge shared by more than two faces as it does an open one, naming the
// object and the edge (tests/core/trace_test.cpp has the open case).
TEST(BadInputTracer, NonManifoldMeshIsRefusedNamingTheObjectAndEdge) {
  const fs::path dir = fs::temp_directory_path() / ("snell_bad_input_test_" + std::to_string(::getpid()) + "_bowtie");
  fs::create_directories(dir);
  std::ofstream(dir / "bowtie.off") << kBowtieOff;
  snell::Scene scene;
  scene.objects.push_back({"bowtie", snell::Medium::constant(1.5, "glass"), 0, snell::read_mesh((dir / "bowtie.off").string())});
  fs::remove_all(dir);
  try {
    snell::Tracer tracer(scene);
    FAIL() << "a non-manifold mesh was accepted";
  } catch (const snell::InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'bowtie'"), std::string::npos) << m;
    EXPECT_NE(m.find("not closed: edge (0, 1) is shared by 4 face(s), not 2"), std::string::npos) << m;
  }
}

}  // namespace
