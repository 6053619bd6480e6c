#include <snell/core/error.hpp>
#include <snell/geometry/bumpy_sphere.hpp>
#include <snell/geometry/icosphere.hpp>
#include <snell/geometry/mesh_check.hpp>
#include <snell/geometry/mesh_io.hpp>

#include <gtest/gtest.h>

#include <array>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string sample(const std::string& name) { return std::string(SNELL_GEOMETRY_TEST_DATA) + "/" + name; }

// The tetrahedron of data/make_samples.py, as the nearest doubles of its decimal coordinates.
const snell::Vec3d kTet[4] = {{0.1, 0.2, 0.3}, {1.1, 0.2, 0.3}, {0.1, 1.2, 0.3}, {0.1, 0.2, 1.3}};

// The float nearest x, as a double. Through a volatile: GCC 12.2 at -O3 miscompiles
// {(float)v.x, (float)v.y, (float)v.z} on constant inputs here (its SLP vectoriser drops the
// rounding of x and y; -fno-tree-slp-vectorize or -O1 gives the right floats).
double nearest_float(double x) {
  volatile float f = static_cast<float>(x);
  return f;
}

snell::Vec3d as_float(const snell::Vec3d& v) {
  return {nearest_float(v.x), nearest_float(v.y), nearest_float(v.z)};
}

bool same_bits(const snell::Vec3d& a, const snell::Vec3d& b) {
  return std::memcmp(&a.x, &b.x, sizeof(double)) == 0 &&
         std::memcmp(&a.y, &b.y, sizeof(double)) == 0 &&
         std::memcmp(&a.z, &b.z, sizeof(double)) == 0;
}

// Bad files are written into a fresh folder per test.
class MeshIo : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("snell_mesh_io_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

// The message of the InvalidInput that reading path throws (fails the test if none is thrown).
std::string read_error(const std::string& path) {
  try {
    snell::read_mesh(path);
  } catch (const snell::InvalidInput& e) {
    return e.what();
  }
  ADD_FAILURE() << "read_mesh(" << path << ") did not throw";
  return {};
}

void expect_message(const std::string& message, const std::string& path, const std::string& part) {
  EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;  // starts with the path
  EXPECT_NE(message.find(part), std::string::npos) << message;
}

// ---------------------------------------------------------------------------------------------
// The committed samples

void expect_tetrahedron(const snell::TriangleMesh& m, bool float_coordinates) {
  ASSERT_EQ(m.vertices.size(), 4u) << m;
  ASSERT_EQ(m.faces.size(), 4u) << m;
  EXPECT_TRUE(snell::check_mesh(m).bounds_solid()) << snell::check_mesh(m);
  // The formats that keep vertex order: vertex i is the sample's vertex i, exactly.
  for (int i = 0; i < 4; ++i) {
    const snell::Vec3d want = float_coordinates ? as_float(kTet[i]) : kTet[i];
    EXPECT_TRUE(same_bits(m.vertices[static_cast<std::size_t>(i)], want))
        << "vertex " << i << ": " << m.vertices[static_cast<std::size_t>(i)] << " want " << want;
  }
}

TEST(MeshIoSamples, ObjDecimalsArriveAsNearestDoubles) {
  snell::MeshFileInfo info;
  expect_tetrahedron(snell::read_mesh(sample("tetrahedron.obj"), &info), false);
  EXPECT_EQ(info.format, "obj");
  EXPECT_EQ(info.coordinates, "decimal");
}

TEST(MeshIoSamples, OffDecimalsArriveAsNearestDoubles) {
  expect_tetrahedron(snell::read_mesh(sample("tetrahedron.off")), false);
}

TEST(MeshIoSamples, PlyAsciiDoubleArrivesAsNearestDoubles) {
  expect_tetrahedron(snell::read_mesh(sample("tetrahedron_ascii.ply")), false);
}

TEST(MeshIoSamples, PlyBinaryLittleEndianDoublesAreBitExact) {
  snell::MeshFileInfo info;
  expect_tetrahedron(snell::read_mesh(sample("tetrahedron_binary_le.ply"), &info), false);
  EXPECT_TRUE(info.binary);
  EXPECT_EQ(info.coordinates, "float64");
}

TEST(MeshIoSamples, PlyBinaryBigEndianFloatsAreExact) {
  snell::MeshFileInfo info;
  expect_tetrahedron(snell::read_mesh(sample("tetrahedron_binary_be.ply"), &info), true);
  EXPECT_EQ(info.coordinates, "float32");
}

// STL stores three corners per facet; OpenMesh numbers the merged corners in order of first
// appearance, so the vertex order differs from the sample's: compare as sets.
void expect_stl_tetrahedron(const snell::TriangleMesh& m) {
  ASSERT_EQ(m.vertices.size(), 4u) << m;
  ASSERT_EQ(m.faces.size(), 4u) << m;
  EXPECT_TRUE(snell::check_mesh(m).bounds_solid()) << snell::check_mesh(m);
  for (const snell::Vec3d& want : kTet) {
    int found = 0;
    for (const snell::Vec3d& v : m.vertices) found += same_bits(v, as_float(want));
    EXPECT_EQ(found, 1) << want;
  }
}

TEST(MeshIoSamples, StlBinaryFloatsAreExact) {
  snell::MeshFileInfo info;
  expect_stl_tetrahedron(snell::read_mesh(sample("tetrahedron_binary.stl"), &info));
  EXPECT_TRUE(info.binary);
}

TEST(MeshIoSamples, StlAsciiArrivesAsNearestFloats) {
  snell::MeshFileInfo info;
  expect_stl_tetrahedron(snell::read_mesh(sample("tetrahedron_ascii.stl"), &info));
  EXPECT_FALSE(info.binary);
}

TEST(MeshIoSamples, QuadsAreFanTriangulated) {
  for (const char* name : {"cube_quads.obj", "cube_quads.off", "cube_quads_ascii.ply"}) {
    snell::MeshFileInfo info;
    const snell::TriangleMesh m = snell::read_mesh(sample(name), &info);
    EXPECT_EQ(m.vertices.size(), 8u) << name;
    EXPECT_EQ(m.faces.size(), 12u) << name;
    EXPECT_EQ(info.polygons, 6u) << name;
    EXPECT_EQ(info.triangulated, 6u) << name;
    // Fan from the first corner: quad (0, 2, 3, 1) becomes (0, 2, 3) and (0, 3, 1).
    EXPECT_EQ(m.faces[0], (snell::TriangleMesh::Face{0, 2, 3})) << name;
    EXPECT_EQ(m.faces[1], (snell::TriangleMesh::Face{0, 3, 1})) << name;
    EXPECT_TRUE(snell::check_mesh(m).bounds_solid()) << name << ": " << snell::check_mesh(m);
  }
}

TEST(MeshIoSamples, ExtensionIsCaseInsensitive) {
  const fs::path dir = fs::temp_directory_path() / ("snell_case_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path upper = dir / "TETRA.OBJ";
  fs::copy_file(sample("tetrahedron.obj"), upper, fs::copy_options::overwrite_existing);
  EXPECT_EQ(snell::read_mesh(upper.string()).faces.size(), 4u);
  fs::remove_all(dir);
}

// ---------------------------------------------------------------------------------------------
// Round trips

TEST_F(MeshIo, PlyRoundTripIsBitExact) {
  // Coordinates with all 53 significand bits in use, of mixed magnitudes and signs.
  snell::TriangleMesh m = snell::bumpy_sphere(3, 25.4, 0.5, 7);
  m.vertices[0] = {1e-300, -0.0, 1.0 / 3.0};
  m.vertices[1] = {std::nextafter(1.0, 2.0), -1e300, 5e-324};
  const std::string p = path("round.ply");
  snell::write_mesh(m, p);
  snell::MeshFileInfo info;
  const snell::TriangleMesh back = snell::read_mesh(p, &info);
  EXPECT_EQ(info.coordinates, "float64");
  ASSERT_EQ(back.vertices.size(), m.vertices.size());
  ASSERT_EQ(back.faces, m.faces);
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    EXPECT_TRUE(same_bits(back.vertices[i], m.vertices[i])) << i << ": " << back.vertices[i];
  }
}

TEST_F(MeshIo, StlRoundTripIsFloatExact) {
  const snell::TriangleMesh m = snell::bumpy_sphere(2, 3.0, 0.1, 11);
  const std::string p = path("round.stl");
  snell::write_mesh(m, p);
  EXPECT_EQ(fs::file_size(p), 84 + 50 * m.faces.size());
  const snell::TriangleMesh back = snell::read_mesh(p);
  ASSERT_EQ(back.faces.size(), m.faces.size());
  ASSERT_EQ(back.vertices.size(), m.vertices.size());  // corners merged back into shared vertices
  // Face by face, each corner is exactly the float nearest the original (STL stores float32).
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const snell::Vec3d want = as_float(m.vertices[m.faces[f][static_cast<std::size_t>(k)]]);
      EXPECT_TRUE(same_bits(back.vertices[back.faces[f][static_cast<std::size_t>(k)]], want))
          << "face " << f << " corner " << k;
    }
  }
  EXPECT_TRUE(snell::check_mesh(back).bounds_solid()) << snell::check_mesh(back);
}

TEST_F(MeshIo, FailedWriteLeavesTheOldFile) {
  const std::string p = path("keep.ply");
  snell::write_mesh(snell::icosphere(1), p);
  const auto size_before = fs::file_size(p);
  snell::TriangleMesh bad = snell::icosphere(2);
  bad.vertices[3].x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(snell::write_mesh(bad, p), snell::InvalidInput);
  bad = snell::icosphere(2);
  bad.faces[0][0] = 9999;
  EXPECT_THROW(snell::write_mesh(bad, p), snell::InvalidInput);
  EXPECT_EQ(fs::file_size(p), size_before);
  EXPECT_EQ(snell::read_mesh(p).faces.size(), 80u);
  // No temporary file left behind.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);
}

TEST_F(MeshIo, WriteRefusesWhatItCannotStore) {
  const snell::TriangleMesh m = snell::icosphere(0);
  EXPECT_THROW(snell::write_mesh(m, path("m.obj")), snell::InvalidInput);  // written: PLY, STL
  snell::TriangleMesh big = m;
  big.vertices[0].x = 1e300;  // fine in PLY (double), beyond float32 in STL
  EXPECT_NO_THROW(snell::write_mesh(big, path("big.ply")));
  EXPECT_THROW(snell::write_mesh(big, path("big.stl")), snell::InvalidInput);
  EXPECT_FALSE(fs::exists(path("big.stl")));
  EXPECT_THROW(snell::write_mesh(m, path("no/such/folder/m.ply")), snell::InvalidInput);
}

// ---------------------------------------------------------------------------------------------
// Bad input: InvalidInput, naming the file and what is wrong

TEST_F(MeshIo, MissingFile) {
  const std::string p = path("absent.ply");
  expect_message(read_error(p), p, "cannot read: file does not exist");
}

TEST_F(MeshIo, UnknownExtension) {
  const std::string p = write("mesh.xyz", "whatever");
  expect_message(read_error(p), p, "unknown mesh format '.xyz'");
  const std::string q = write("mesh", "whatever");
  expect_message(read_error(q), q, "no file extension");
}

std::string binary_stl(std::uint32_t claimed, std::size_t actual_triangles) {
  std::string s(80, ' ');
  s.append(reinterpret_cast<const char*>(&claimed), 4);  // the test machine is little-endian
  s.append(50 * actual_triangles, '\0');
  return s;
}

TEST_F(MeshIo, TruncatedBinaryStl) {
  const std::string p = write("cut.stl", binary_stl(12, 11));
  expect_message(read_error(p), p,
                 "truncated: the header claims 12 triangles (684 bytes) but the file has 634 bytes");
  const std::string q = write("tiny.stl", std::string(40, '\0'));
  expect_message(read_error(q), q, "truncated: 40 bytes");
  // A real file, cut in the middle of its last facet.
  std::ifstream in(sample("tetrahedron_binary.stl"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string r = write("cut2.stl", bytes.substr(0, bytes.size() - 20));
  expect_message(read_error(r), r, "truncated");
}

TEST_F(MeshIo, BinaryStlWithAnAbsurdCountIsRefusedBeforeReading) {
  const std::string p = write("huge.stl", binary_stl(0xFFFFFFFFu, 1));
  expect_message(read_error(p), p, "the header claims 4294967295 triangles");
}

std::string ply_header(const std::string& format, std::uint64_t nv, std::uint64_t nf) {
  return "ply\nformat " + format + " 1.0\nelement vertex " + std::to_string(nv) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
         std::to_string(nf) + "\nproperty list uchar int vertex_indices\nend_header\n";
}

TEST_F(MeshIo, PlyWithAbsurdFaceCountIsRefusedBeforeAllocation) {
  for (const std::string format : {"ascii", "binary_little_endian"}) {
    // Three vertices present (as text, or as 36 bytes of float zeros), the faces not.
    const std::string vertices = format == "ascii" ? "0 0 0\n1 0 0\n0 1 0\n" : std::string(36, '\0');
    const std::string p = write("huge_" + format + ".ply", ply_header(format, 3, 1000000000000ull) + vertices);
    expect_message(read_error(p), p, "the header claims 1000000000000 faces");
  }
  const std::string q = write("huge_vertices.ply", ply_header("ascii", 1ull << 40, 1));
  expect_message(read_error(q), q, "the header claims 1099511627776 vertices");
}

TEST_F(MeshIo, TruncatedPly) {
  const std::string p = write("cut.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n");
  expect_message(read_error(p), p, "truncated: the data ends inside face 0 of 1");
  std::ifstream in(sample("tetrahedron_binary_le.ply"), std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string q = write("cut_binary.ply", bytes.substr(0, bytes.size() - 5));
  expect_message(read_error(q), q, "truncated");
}

TEST_F(MeshIo, FaceIndexOutOfRange) {
  const std::string ply = write("bad.ply", ply_header("ascii", 3, 2) +
                                               "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 99\n");
  expect_message(read_error(ply), ply, "face 1 refers to vertex 99 but there are 3 vertices");
  const std::string off = write("bad.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expect_message(read_error(off), off, "face 0 refers to vertex 7 but there are 3 vertices");
  const std::string obj = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  expect_message(read_error(obj), obj,
                 "face 1 refers to vertex 8 (OBJ index 9) but there are 3 vertices");
}

// Found by fuzz_mesh_off: OpenMesh read "-1" as a vertex count of 4294967295 and hung.
TEST_F(MeshIo, OffFaceWithANegativeOrTooLargeVertexCount) {
  const std::string neg = write("negative_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n");
  expect_message(read_error(neg), neg, "line 6: face 0: expected a vertex count and that many vertex indices");
  const std::string big = write("big_count.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4000000000 0 1 2\n");
  expect_message(read_error(big), big, "line 6: face 0: expected a vertex count and that many vertex indices");
}

// Found by fuzz_mesh_off (docs/RELIABILITY.md, finding 4): OpenMesh's OFF reader grew a vector
// up to the allocation limit on faces with no vertices or indices past the vertex count. The
// fuzzer's reproducer, as it was, and the two faults alone: snell's scan refuses them first.
TEST_F(MeshIo, OffFaceWithTooFewVerticesOrAnIndexPastTheVertexCount) {
  // Base64 T0ZGCjIgOCAwCjEgMCAwCi0xIDAgMAowIDEgMAow... of docs/RELIABILITY.md, decoded.
  using namespace std::string_literals;
  const std::string reproducer =
      "OFF\n2 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n3 0 2 4\n3 2 1 4\n3 1 3 4\n"
      "3 3 0 4\n\n2 2 5\xfc" "(\0\0 1\n3 3 5 0\n 1 5 3\n3 3 5 0\n"s;
  ASSERT_EQ(reproducer.size(), 117u);
  const std::string fuzz = write("fuzz_oom.off", reproducer);
  expect_message(read_error(fuzz), fuzz, "line 5: face 0 has 0 vertices; a face needs at least 3");
  const std::string zero = write("zero.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n0\n");
  expect_message(read_error(zero), zero, "line 6: face 0 has 0 vertices; a face needs at least 3");
  const std::string two = write("two.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n");
  expect_message(read_error(two), two, "line 6: face 0 has 2 vertices; a face needs at least 3");
  const std::string past = write("past.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1 3\n");
  expect_message(read_error(past), past, "line 7: face 1 refers to vertex 3 but there are 3 vertices");
  const std::string word = write("word.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 one 2\n");
  expect_message(read_error(word), word, "line 6: face 0: vertex index 'one' is not a non-negative integer");
}

// Found by fuzz_mesh_off (finding 10): counts on the header's own line ("OFF 0 0") were lost by
// OpenMesh, which took the next line ("-1 0 0") as the counts and read 2^32 - 1 vertices for ever.
// Counts beside the keyword are valid OFF and now read; the reproducer is refused by snell's scan
// (two counts, then data after what they declare), before OpenMesh sees it.
TEST_F(MeshIo, OffCountsOnTheHeaderLine) {
  const std::string tetra = write("same_line.off",
                                  "OFF 4 4 6\n0.1 0.2 0.3\n1.1 0.2 0.3\n0.1 1.2 0.3\n0.1 0.2 1.3\n"
                                  "3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  expect_tetrahedron(snell::read_mesh(tetra), false);
  using namespace std::string_literals;
  const std::string reproducer =
      "OFF 0 0\n-1 0 0\n0 1 0\n0 -1 0\n8 0 1\n0 0 -2\n3 0 2 4\n))))))O\xa6NSt6loc00"
      "\xff\xff\xff\xff\xfd\xff\xff\xff\xff\xff\xff\xff\xff.stl\xff\xff\xff\xff\xff\xff\xff"
      "0\n\t\0 1 9*  15 3\n3 3 5 0\n"s;
  ASSERT_EQ(reproducer.size(), 114u);
  const std::string fuzz = write("fuzz_hang.off", reproducer);
  expect_message(read_error(fuzz), fuzz,
                 "line 1: expected the counts 'vertices faces edges' (three non-negative integers)");
  const std::string two = write("two_counts.off", "OFF\n3 1\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_message(read_error(two), two, "line 2: expected the counts 'vertices faces edges'");
  const std::string extra = write("extra.off", "OFF 0 0 0\n-1 0 0\n");
  expect_message(read_error(extra), extra, "line 2: data after the 0 vertices and 0 faces the header declares");
}

// Found by fuzz_mesh_off (finding 12): words after a face's indices ("3 0 1 0 -1 0 …") became
// OpenMesh's next vertex count (2^32 - 1), and its reader grew a vector to 1.5 GiB. Face lines are
// now cut after their indices before OpenMesh reads them; the face (0, 1, 0) is then degenerate,
// which read_mesh reads and check_mesh reports. A face colour after the indices is still allowed.
TEST_F(MeshIo, OffWordsAfterAFacesIndices) {
  using namespace std::string_literals;
  const std::string reproducer =
      "OFF\n# tetrahedron\n4 4 6\n0.1 0.2 0.3\n1.1 0.2 0.3\n0.1 1.2 0.3\n0.1 0.2 1.3\n3 0 2 1\n"
      "3 0 1 0 -1 0\t\0z\0O3\n3 0 3 2\n3 1 2 3\n"s;
  ASSERT_EQ(reproducer.size(), 115u);
  const snell::TriangleMesh m = snell::read_mesh(write("fuzz_oom2.off", reproducer));
  ASSERT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 1, 0}));
  const std::string coloured = write("coloured.off",
                                     "OFF\n4 4 6\n0.1 0.2 0.3\n1.1 0.2 0.3\n0.1 1.2 0.3\n0.1 0.2 1.3\n"
                                     "3 0 2 1 255 0 0\n3 0 1 3 0.5 0.5 0.5 1\n3 0 3 2\n3 1 2 3 -1 7\n");
  expect_tetrahedron(snell::read_mesh(coloured), false);
}

// Found by fuzz_mesh_off (finding 11): a vertex count whose byte need, 6 × 6666666666666666663,
// exceeds 2^64 was cast to an integer for the message (undefined behaviour, caught by UBSan).
TEST_F(MeshIo, OffCountWhoseByteNeedExceeds2To64) {
  const std::string off = write("huge_need.off", "OFF\n6666666666666666663 8 04\n3\n1 0 0\n-1 0 0\n0 1 0\n");
  expect_message(read_error(off), off,
                 "the header claims 6666666666666666663 vertices and 8 faces, which need at least "
                 "2^64 (18446744073709551616) bytes, but the file has only 50 bytes");
}

// Found by fuzz_mesh_ply: OpenMesh read a version that is not a number and hung.
TEST_F(MeshIo, PlyVersionOtherThanOneZero) {
  const std::string ply = write("bad_version.ply",
                                "ply\nformat ascii )1.0\nelement vertex 3\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_message(read_error(ply), ply, "line 2: expected PLY version 1.0 after the format, got ')1.0'");
}

// Found by fuzz_mesh_ply: an element name holding a NUL and vertical tabs made OpenMesh read a
// word as the element's count and loop until memory ran out. A header is ASCII text.
TEST_F(MeshIo, PlyHeaderWithControlCharactersOrNonAsciiBytes) {
  const std::string header_rest = "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  const char with_nul[] = "ply\nformat ascii 1.0\nelement vertex 3\nelement f\0\v\v 5\n";
  const std::string nul = write("nul.ply", std::string(with_nul, sizeof with_nul - 1) +
                                               "property list uchar int vertex_indices\n" + header_rest);
  expect_message(read_error(nul), nul, "line 4: byte 0x00 at column 10: a PLY header holds ASCII text only");
  const std::string high = write("high.ply", "ply\nformat ascii 1.0\nelement vert\xc3\xa9x 3\n" + header_rest);
  expect_message(read_error(high), high, "line 3: byte 0xC3 at column 13: a PLY header holds ASCII text only");
  // A comment may be UTF-8 (tools write their names there), but not a control character.
  const std::string comment = write("comment.ply", "ply\nformat ascii 1.0\ncomment made in Zürich\nelement vertex 3\n" + header_rest);
  EXPECT_EQ(snell::read_mesh(comment).vertices.size(), 3u);
  const std::string bell = write("bell.ply", "ply\nformat ascii 1.0\ncomment \a\nelement vertex 3\n" + header_rest);
  expect_message(read_error(bell), bell, "line 3: byte 0x07 at column 9: a PLY header holds ASCII text only");
}

// Found by fuzz_mesh_obj (fuzz finding 16): OpenMesh's OBJ reader takes a vertical tab for a
// separator, which the scan did not, so it read "f" as a face line the scan had not checked, and
// failed an assertion (abort). A control character other than tab is refused on every line of
// the text formats whose scan skips lines it does not know (OBJ, ASCII STL, PLY headers); UTF-8
// stays allowed (names and comments).
TEST_F(MeshIo, TextFormatsWithControlCharacters) {
  const char finding[] = "]-1\nf\v\0\0\0f\v/-/1  4 3\n";  // the fuzzer's input, as found
  const std::string obj = write("finding16.obj", std::string(finding, sizeof finding - 1));
  expect_message(read_error(obj), obj, "line 2: byte 0x0B at column 2: an OBJ file is text, with no control characters but tab");
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const std::string nul = write("nul.obj", tri + std::string("f 1 2\0 3\n", 9));
  expect_message(read_error(nul), nul, "line 4: byte 0x00 at column 6:");
  const std::string utf8 = write("utf8.obj", "# made in Zürich\no Glaslinse\u00e9\n" + tri + "f 1 2 3\n");
  EXPECT_EQ(snell::read_mesh(utf8).faces.size(), 1u);
  // OFF's scan parses every line it passes on: there a vertical tab inside a vertex line is a
  // coordinate that is not a number (and bytes after a face's indices are ignored, as OpenMesh
  // ignores them: MeshIo.OffWordsAfterAFacesIndices).
  const std::string off = write("vt.off", "OFF\n3 1 0\n0 0 0\n1 0\v0\n0 1 0\n3 0 1 2\n");
  const std::string off_error = read_error(off);
  EXPECT_NE(off_error.find("line 4: vertex 1"), std::string::npos) << off_error;
  // In the first 512 bytes a control character makes an STL binary (OpenMesh's rule, extended):
  // a long name puts this one beyond them.
  const std::string stl = write("ff.stl",
                                "solid " + std::string(520, 't') + "\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n"
                                "vertex 1 0 0\nvertex 0 1\f0\nendloop\nendfacet\nendsolid t\n");
  expect_message(read_error(stl), stl, "line 6: byte 0x0C at column 11: an ASCII STL file is text, with no control characters but tab");
}

// Found by fuzz_mesh_ply: an element with a huge count and no properties needs no bytes, so the
// byte check let it through, and walking its records ran for ever.
TEST_F(MeshIo, PlyElementWithRecordsButNoProperties) {
  const std::string ply = write("no_properties.ply",
                                "ply\nformat ascii 1.0\nelement verteQ 87777777777777770\nelement vertex 3\n"
                                "property float x\nproperty float y\nproperty float z\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n");
  expect_message(read_error(ply), ply,
                 "the header's element 'verteQ' claims 87777777777777770 records but has no properties");
}

// Found by fuzz_mesh_ply (ASan): with two vertex elements the scan read one's coordinate
// positions in the other's properties.
TEST_F(MeshIo, PlyWithTwoVertexOrFaceElements) {
  const std::string props = "property double x\nproperty double y\nproperty double z\n";
  const std::string vertices = write("two_vertex.ply", "ply\nformat ascii 1.0\nelement vertex 0\nelement vertex 3\n" +
                                                           props + "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_message(read_error(vertices), vertices, "line 4: a second 'vertex' element (a header declares one)");
  const std::string faces = write("two_face.ply", "ply\nformat ascii 1.0\nelement vertex 3\n" + props +
                                                      "element face 0\nproperty list uchar int vertex_indices\n"
                                                      "element face 0\nproperty list uchar int vertex_indices\n"
                                                      "end_header\n0 0 0\n1 0 0\n0 1 0\n");
  expect_message(read_error(faces), faces, "line 9: a second 'face' element (a header declares one)");
}

TEST_F(MeshIo, NonFiniteCoordinate) {
  const std::string obj = write("nan.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv nan 0 1\nf 1 2 3\n");
  expect_message(read_error(obj), obj, "vertex 3 has a non-finite coordinate");
  const std::string off = write("inf.off", "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n");
  expect_message(read_error(off), off, "vertex 1 has a non-finite coordinate");
  const std::string ply = write("nan.ply", ply_header("ascii", 3, 1) + "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
  expect_message(read_error(ply), ply, "vertex 1 has a non-finite coordinate");
  // Binary: a NaN stored in the file's bytes.
  std::string bin = ply_header("binary_little_endian", 3, 1);
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, std::numeric_limits<float>::quiet_NaN()};
  bin.append(reinterpret_cast<const char*>(v), sizeof v);
  const unsigned char face[13] = {3, 0, 0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0};
  bin.append(reinterpret_cast<const char*>(face), sizeof face);
  const std::string binary_ply = write("nan_binary.ply", bin);
  expect_message(read_error(binary_ply), binary_ply, "vertex 2 has a non-finite coordinate");
  std::string stl = binary_stl(1, 0);
  const float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, std::numeric_limits<float>::infinity(), 0};
  stl.append(reinterpret_cast<const char*>(tri), sizeof tri);
  stl.append(2, '\0');
  const std::string binary_stl_path = write("inf.stl", stl);
  expect_message(read_error(binary_stl_path), binary_stl_path,
                 "triangle 0, corner 2 has a non-finite coordinate");
}

TEST_F(MeshIo, MalformedText) {
  const std::string obj = write("words.obj", "v 0 0 0\nv 1 zero 0\n");
  expect_message(read_error(obj), obj, "line 2: 'zero' is not a number");
  const std::string off = write("header.off", "FOO\n3 1 0\n");
  expect_message(read_error(off), off, "not an OFF header");
  const std::string ply = write("header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_message(read_error(ply), ply, "no 'end_header'");
  const std::string not_ply = write("not.ply", "solid x\n");
  expect_message(read_error(not_ply), not_ply, "not a PLY file");
}

TEST_F(MeshIo, OpenMeshPrintsNothing) {
  // A failing read must not write to the console: OpenMesh's streams are captured.
  const std::string p = write("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  EXPECT_THROW(snell::read_mesh(p), snell::InvalidInput);
  EXPECT_THROW(snell::read_mesh(sample("tetrahedron.obj") + ".missing.obj"), snell::InvalidInput);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(MeshFileInfo, Prints) {
  snell::MeshFileInfo info;
  snell::read_mesh(sample("cube_quads.off"), &info);
  std::ostringstream os;
  os << info;
  EXPECT_EQ(os.str(), "MeshFileInfo{off, text, decimal, 6 polygons, 6 triangulated}");
}

}  // namespace
