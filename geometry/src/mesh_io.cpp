// read_mesh(): the file is read into memory once; snell's own pass (detail/format_scan) checks its
// structure, counts and coordinates; OpenMesh's reader then parses the same bytes (from memory, so
// both see one version of the file) into a SoupImporter, which keeps faces exactly as written.
// write_mesh(): binary PLY (double) and binary STL (float32) written by hand, to a temporary file
// in the target's folder that is renamed over the target.
#include "detail/format_scan.hpp"
#include "detail/soup_importer.hpp"

#include <snell/core/error.hpp>
#include <snell/geometry/mesh_io.hpp>

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <mutex>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

namespace snell {
namespace {

namespace fs = std::filesystem;

enum class Format { Ply, Obj, Stl, Off };

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw InvalidInput(path + ": " + what);
}

Format format_of(const std::string& path, bool for_writing) {
  const std::string ext = lower_extension(path);
  if (ext == ".ply") return Format::Ply;
  if (ext == ".stl") return Format::Stl;
  if (!for_writing && ext == ".obj") return Format::Obj;
  if (!for_writing && ext == ".off") return Format::Off;
  const std::string known = for_writing ? ".ply, .stl" : ".ply, .obj, .stl, .off";
  fail(path, (ext.empty() ? std::string("no file extension") : "unknown mesh format '" + ext + "'") +
                 " (known: " + known + ")");
}

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st)) fail(path, "cannot read: file does not exist");
  if (fs::is_directory(st)) fail(path, "cannot read: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) fail(path, "cannot read: an I/O error occurred");
  return std::move(buffer).str();
}

// While OpenMesh reads, its console streams write into a string instead of std::cerr/std::cout;
// the text is quoted in the error if the read fails. The streams are global, hence the mutex.
class CapturedOpenMeshConsole {
 public:
  CapturedOpenMeshConsole() : lock_(mutex()) {
    for (std::size_t i = 0; i < 3; ++i) {
      had_cerr_[i] = stream(i).disconnect(std::cerr);
      had_cout_[i] = stream(i).disconnect(std::cout);
      stream(i).connect(text_);
    }
  }
  ~CapturedOpenMeshConsole() {
    for (std::size_t i = 0; i < 3; ++i) {
      stream(i).flush();
      stream(i).disconnect(text_);
      if (had_cerr_[i]) stream(i).connect(std::cerr);
      if (had_cout_[i]) stream(i).connect(std::cout);
    }
  }
  CapturedOpenMeshConsole(const CapturedOpenMeshConsole&) = delete;
  CapturedOpenMeshConsole& operator=(const CapturedOpenMeshConsole&) = delete;

  std::string first_line() {
    for (std::size_t i = 0; i < 3; ++i) stream(i).flush();
    std::string s = text_.str();
    s = s.substr(0, s.find('\n'));
    const auto start = s.find_first_not_of(" \t");
    return start == std::string::npos ? std::string() : s.substr(start);
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static OpenMesh::mostream& stream(std::size_t i) {
    return i == 0 ? omerr() : i == 1 ? omlog() : omout();
  }
  std::lock_guard<std::mutex> lock_;
  std::ostringstream text_;
  bool had_cerr_[3] = {false, false, false};
  bool had_cout_[3] = {false, false, false};
};

// OFF allows '#' comments and blank lines anywhere, the counts on the header's own line
// ("OFF 8 6 0") and a colour after a face's indices. OpenMesh 9's OFF reader handles none of them
// safely: it reads no vertex at all after a comment; it takes the counts from the line after the
// keyword, so counts beside it are lost and the next line's numbers become the counts (a vertex
// line "-1 0 0" read as 2^32 - 1 vertices made it loop for ever: fuzz finding 10); and words after
// a face's indices can become the next face's vertex count ("3 0 1 0 -1 0 …": a count of 2^32 - 1,
// a vector grown to 1.5 GiB: fuzz finding 12). It is therefore given the file as scan_off has
// checked it: no comments or blank lines, the keyword alone on the first line, the counts on the
// next, the vertex lines as they are and each face line cut after its indices (snell keeps no
// face colour).
std::string off_for_openmesh(const std::string& data) {
  std::string out;
  out.reserve(data.size() + 1);
  auto words = [](std::string_view line) {
    std::vector<std::string_view> w;
    std::size_t i = 0;
    while ((i = line.find_first_not_of(" \t\r", i)) != std::string_view::npos) {
      const std::size_t j = std::min(line.find_first_of(" \t\r", i), line.size());
      w.push_back(line.substr(i, j - i));
      i = j;
    }
    return w;
  };
  std::uint64_t data_line = 0, vertices = 0, faces = 0;
  auto emit = [&](const std::vector<std::string_view>& w, std::size_t n) {
    for (std::size_t k = 0; k < n; ++k) {
      if (k > 0) out += ' ';
      out.append(w[k]);
    }
    out += '\n';
  };
  // Data line 0 is the counts, then the vertices, then the faces (scan_off has checked the counts
  // and that every face line starts with a count and that many indices).
  auto emit_data = [&](const std::vector<std::string_view>& w) {
    if (data_line == 0) {
      vertices = std::strtoull(std::string(w[0]).c_str(), nullptr, 10);
      faces = w.size() > 1 ? std::strtoull(std::string(w[1]).c_str(), nullptr, 10) : 0;
      emit(w, w.size());
    } else if (data_line > vertices && data_line <= vertices + faces) {
      const std::uint64_t corners = std::strtoull(std::string(w[0]).c_str(), nullptr, 10);
      emit(w, static_cast<std::size_t>(std::min<std::uint64_t>(w.size(), corners + 1)));
    } else {
      emit(w, w.size());
    }
    ++data_line;
  };
  bool header = true;
  std::size_t pos = 0;
  while (pos < data.size()) {
    const std::size_t end = std::min(data.find('\n', pos), data.size());
    std::string_view line(data.data() + pos, end - pos);
    std::vector<std::string_view> w = words(line.substr(0, line.find('#')));
    pos = end + 1;
    if (w.empty()) continue;
    if (header) {  // the keyword alone, then what follows it as the first data line
      emit(w, 1);
      header = false;
      w.erase(w.begin());
      if (w.empty()) continue;
    }
    emit_data(w);
  }
  return out;
}

std::string point_text(const Vec3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return os.str();
}

// OpenMesh's float reading of a coordinate agrees with snell's when it is the float nearest to it
// or a neighbour of that float: for decimal text OpenMesh rounds the text straight to float, snell
// to double first, and the two roundings can differ by one float ulp in rare halfway cases.
bool agrees(double openmesh, double snell) {
  const auto f = static_cast<float>(snell);
  if (!std::isfinite(f)) return true;  // beyond float's range: OpenMesh cannot hold it, trust snell
  const auto o = static_cast<float>(openmesh);
  return o == f || o == std::nextafter(f, std::numeric_limits<float>::infinity()) ||
         o == std::nextafter(f, -std::numeric_limits<float>::infinity());
}

// ---------------------------------------------------------------------------------------------
// Writing

void validate_for_writing(const TriangleMesh& mesh, const std::string& path, bool as_float) {
  if (const std::string problem = mesh_array_problem(mesh); !problem.empty())
    fail(path, "cannot write: " + problem);
  for (std::size_t i = 0; as_float && i < mesh.vertices.size(); ++i) {
    const Vec3d& v = mesh.vertices[i];
    if (!std::isfinite(static_cast<float>(v.x)) || !std::isfinite(static_cast<float>(v.y)) ||
        !std::isfinite(static_cast<float>(v.z))) {
      fail(path, "cannot write: vertex " + std::to_string(i) + " " + point_text(v) +
                     " is beyond float32's range, which STL stores");
    }
  }
  if (mesh.faces.size() > std::numeric_limits<std::uint32_t>::max()) {
    fail(path, "cannot write: more than 2^32 - 1 faces");
  }
}

template <class T>
void append_le(std::string& out, T value) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

std::string ply_bytes(const TriangleMesh& mesh) {
  std::string out =
      "ply\nformat binary_little_endian 1.0\ncomment written by snell: double coordinates\n"
      "element vertex " + std::to_string(mesh.vertices.size()) +
      "\nproperty double x\nproperty double y\nproperty double z\n"
      "element face " + std::to_string(mesh.faces.size()) +
      "\nproperty list uchar uint vertex_indices\nend_header\n";
  out.reserve(out.size() + 24 * mesh.vertices.size() + 13 * mesh.faces.size());
  for (const Vec3d& v : mesh.vertices) {
    append_le(out, v.x);
    append_le(out, v.y);
    append_le(out, v.z);
  }
  for (const auto& f : mesh.faces) {
    append_le(out, std::uint8_t{3});
    for (const std::uint32_t i : f) append_le(out, i);
  }
  return out;
}

std::string stl_bytes(const TriangleMesh& mesh) {
  // The 80-byte header must not start with "solid", or readers take the file for ASCII.
  std::string out = "binary STL written by snell (float32 coordinates)";
  out.resize(80, ' ');
  append_le(out, static_cast<std::uint32_t>(mesh.faces.size()));
  out.reserve(84 + 50 * mesh.faces.size());
  for (const auto& [a, b, c] : mesh.faces) {
    const Vec3d& p = mesh.vertices[a];
    const Vec3d& q = mesh.vertices[b];
    const Vec3d& r = mesh.vertices[c];
    // The facet normal is informative only (snell, like most readers, uses the corner order);
    // computed in double from the unrounded corners, zero for a degenerate facet.
    Vec3d n = cross(q - p, r - p);
    const double len = std::sqrt(dot(n, n));
    n = len > 0 && std::isfinite(len) ? n * (1.0 / len) : Vec3d{0, 0, 0};
    for (const Vec3d& v : {n, p, q, r}) {
      append_le(out, static_cast<float>(v.x));
      append_le(out, static_cast<float>(v.y));
      append_le(out, static_cast<float>(v.z));
    }
    append_le(out, std::uint16_t{0});
  }
  return out;
}

// Writes bytes to a fresh temporary file beside path, flushes it to disk and renames it over path
// (atomic on POSIX): readers see the old file or the new one, never a partial one.
void write_atomically(const std::string& path, const std::string& bytes) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  std::string tmp;
  int fd = -1;
  for (int attempt = 0; attempt < 100 && fd < 0; ++attempt) {
    // Built by appending: GCC 12 warns falsely (-Wrestrict, bug 105651) on "." + std::string.
    std::string name(1, '.');
    name += target.filename().string();
    name += ".tmp-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
    tmp = (dir / name).string();
    fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd < 0 && errno != EEXIST) break;
  }
  if (fd < 0) {
    fail(path, "cannot write: cannot create a temporary file in '" + dir.string() +
                   "': " + std::strerror(errno));
  }
  const auto give_up = [&](const std::string& what) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail(path, "cannot write: " + what + ": " + std::strerror(err));
  };
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      give_up("write failed");
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) give_up("fsync failed");
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot write: close failed: ") + std::strerror(err));
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail(path, std::string("cannot write: ") + std::strerror(err));
  }
}

}  // namespace

TriangleMesh read_mesh(const std::string& path, MeshFileInfo* info) {
  const Format format = format_of(path, false);
  std::string data = read_whole_file(path);

  detail::ScanResult scan;
  try {
    switch (format) {
      case Format::Ply: scan = detail::scan_ply(data); break;
      case Format::Obj: scan = detail::scan_obj(data); break;
      case Format::Off: scan = detail::scan_off(data); break;
      case Format::Stl: scan = detail::scan_stl(data); break;
    }
  } catch (const InvalidInput& e) {
    fail(path, e.what());
  }

  static constexpr const char* kExt[] = {"ply", "obj", "stl", "off"};
  const std::string ext = kExt[static_cast<int>(format)];
  detail::SoupImporter soup;
  {
    OpenMesh::IO::Options options;
    if (format == Format::Stl && scan.binary) options += OpenMesh::IO::Options::Binary;
    CapturedOpenMeshConsole console;
    if (format == Format::Off) data = off_for_openmesh(data);
    std::istringstream in(std::move(data), std::ios::binary);
    bool ok = false;
    try {
      ok = OpenMesh::IO::IOManager().read(in, ext, soup, options);
    } catch (const std::exception& e) {
      fail(path, std::string("cannot read: OpenMesh's reader threw: ") + e.what());
    }
    if (!ok) {
      const std::string said = console.first_line();
      fail(path, "cannot read: OpenMesh's " + ext + " reader failed" +
                     (said.empty() ? std::string() : " (it said: " + said + ")"));
    }
  }

  TriangleMesh mesh;
  const std::size_t nv = soup.points.size();
  if (scan.exact) {
    if (scan.vertices.size() != nv) {
      fail(path, "OpenMesh read " + std::to_string(nv) + " vertices where snell reads " +
                     std::to_string(scan.vertices.size()) +
                     " (OpenMesh reads coordinates as float32: is one beyond its range?)");
    }
    for (std::size_t i = 0; i < nv; ++i) {
      const OpenMesh::Vec3d& o = soup.points[i];
      const Vec3d& s = scan.vertices[i];
      if (!agrees(o[0], s.x) || !agrees(o[1], s.y) || !agrees(o[2], s.z)) {
        fail(path, "vertex " + std::to_string(i) + ": OpenMesh read " +
                       point_text({o[0], o[1], o[2]}) + " where snell reads " + point_text(s));
      }
    }
    mesh.vertices = std::move(scan.vertices);
  } else {
    mesh.vertices.reserve(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const Vec3d v{soup.points[i][0], soup.points[i][1], soup.points[i][2]};
      if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
        fail(path, "vertex " + std::to_string(i) + " has a non-finite coordinate " + point_text(v));
      }
      mesh.vertices.push_back(v);
    }
  }

  std::size_t triangulated = 0;
  mesh.faces.reserve(soup.faces.size());
  for (std::size_t f = 0; f < soup.faces.size(); ++f) {
    const std::vector<int>& corners = soup.faces[f];
    if (corners.size() < 3) {
      fail(path, "face " + std::to_string(f) + " has " + std::to_string(corners.size()) +
                     " corners; a face needs at least 3");
    }
    for (const int v : corners) {
      if (v < 0 || static_cast<std::size_t>(v) >= nv) {
        fail(path, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) +
                       (format == Format::Obj ? " (OBJ index " + std::to_string(v + 1) + ")" : "") +
                       " but there are " + std::to_string(nv) + " vertices");
      }
    }
    if (corners.size() > 3) ++triangulated;
    const auto at = [&](std::size_t k) { return static_cast<std::uint32_t>(corners[k]); };
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) mesh.faces.push_back({at(0), at(k), at(k + 1)});
  }

  if (info != nullptr) {
    info->format = ext;
    info->binary = scan.binary;
    info->coordinates = scan.coordinates;
    info->polygons = soup.faces.size();
    info->triangulated = triangulated;
  }
  return mesh;
}

void write_mesh(const TriangleMesh& mesh, const std::string& path) {
  const Format format = format_of(path, true);
  validate_for_writing(mesh, path, format == Format::Stl);
  write_atomically(path, format == Format::Ply ? ply_bytes(mesh) : stl_bytes(mesh));
}

std::ostream& operator<<(std::ostream& os, const MeshFileInfo& info) {
  return os << "MeshFileInfo{" << info.format << ", " << (info.binary ? "binary" : "text") << ", "
            << info.coordinates << ", " << info.polygons << " polygons, " << info.triangulated
            << " triangulated}";
}

}  // namespace snell
