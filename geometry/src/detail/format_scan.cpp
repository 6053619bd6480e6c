// snell's own pass over PLY, OBJ, OFF and STL files (see format_scan.hpp). Decimal text is parsed
// with std::from_chars, which rounds correctly (to the nearest double, or float where the file
// declares float); binary values are copied bit for bit.
#include "format_scan.hpp"

#include <snell/core/error.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <sstream>
#include <string>
#include <system_error>

namespace snell::detail {
namespace {

[[noreturn]] void fail(const std::string& what) { throw InvalidInput(what); }

[[maybe_unused]] std::uint32_t byteswap32(std::uint32_t v) {  // std::byteswap is C++23; big-endian hosts only
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

std::string quoted(std::string_view s) {
  constexpr std::size_t kMax = 40;  // a binary blob must not flood the message
  std::string out = "'";
  for (const char c : s.substr(0, kMax)) out += (c >= 32 && c < 127) ? c : '?';
  return out + (s.size() > kMax ? "...'" : "'");
}

std::string point_text(const Vec3d& v) {
  std::ostringstream os;
  os.precision(17);
  os << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return os.str();
}

void require_finite(const Vec3d& v, std::size_t index, const char* what = "vertex") {
  if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
    fail(std::string(what) + ' ' + std::to_string(index) + " has a non-finite coordinate " +
         point_text(v));
  }
}

// Correctly rounded decimal → T (double or float). Accepts a leading '+', "nan" and "inf" (these are
// then refused as non-finite coordinates with the vertex named). Out-of-range magnitudes become ±inf
// or the correctly rounded subnormal/zero, as strtod would give them.
template <class T>
bool parse_real(std::string_view tok, T& out) {
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  if (end != tok.data() + tok.size()) return false;
  if (ec == std::errc::result_out_of_range) {
    const std::string s(tok);
    if constexpr (std::is_same_v<T, float>) {
      out = std::strtof(s.c_str(), nullptr);
    } else {
      out = std::strtod(s.c_str(), nullptr);
    }
    return true;
  }
  return ec == std::errc{};
}

bool parse_uint(std::string_view tok, std::uint64_t& out) {
  if (tok.empty()) return false;
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), out);
  return ec == std::errc{} && end == tok.data() + tok.size();
}

// Lines of text, with their 1-based numbers; "\r\n" and "\n" both end a line.
class LineReader {
 public:
  explicit LineReader(std::string_view data) : data_(data) {}
  bool next(std::string_view& line) {
    if (pos_ >= data_.size()) return false;
    const std::size_t end = std::min(data_.find('\n', pos_), data_.size());
    line = data_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }
  std::size_t offset() const { return std::min(pos_, data_.size()); }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
    if (i > start) tokens.push_back(line.substr(start, i - start));
  }
  return tokens;
}

std::string at_line(std::size_t line) { return "line " + std::to_string(line) + ": "; }

// Refuses, in a line of a text format, a control character other than the separators split()
// knows (tab, carriage return), and a byte beyond ASCII unless beyond_ascii_ok. OpenMesh's
// readers split words at every character isspace() knows (vertical tab and form feed too) and
// keep a NUL inside a word, so with such a byte this scan and OpenMesh read different words:
// OpenMesh then looped on its failed stream until memory ran out (a PLY header, fuzz finding 13)
// or failed an assertion and aborted (OBJ, finding 16). Used where the scan skips lines it does
// not recognise (PLY headers, OBJ, ASCII STL); OFF's scan parses every line it lets through, and
// its faces may carry any bytes after their indices, which OpenMesh ignores. what ends the
// message.
void require_text(std::string_view line, std::size_t line_number, bool beyond_ascii_ok, const char* what) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto byte = static_cast<unsigned char>(line[i]);
    const bool separator = byte == '\t' || byte == '\r';  // as split() reads them
    if ((byte < 0x20 && !separator) || byte == 0x7f || (byte >= 0x80 && !beyond_ascii_ok)) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "0x%02X", static_cast<unsigned>(byte));
      fail(at_line(line_number) + "byte " + hex + " at column " + std::to_string(i + 1) + ": " + what);
    }
  }
}

// A byte count computed in long double from a header's claim, as a whole number. Below 2^64 it is
// exact (long double holds every integer there, so products and sums of the counts that stay below
// it are not rounded); from 2^64 on, where a cast to an integer type would be undefined (fuzz
// finding 11), it is said as "2^64" — still a true lower bound, as the messages need.
std::string byte_count_text(long double bytes) {
  constexpr long double two_to_64 = 18446744073709551616.0L;
  if (bytes >= two_to_64) return "2^64 (18446744073709551616)";
  return std::to_string(static_cast<unsigned long long>(bytes));
}

Vec3d three_coordinates(const std::vector<std::string_view>& tok, std::size_t first,
                        std::size_t line, const std::string& what) {
  if (tok.size() < first + 3) fail(at_line(line) + what + " needs three coordinates");
  double c[3];
  for (int k = 0; k < 3; ++k) {
    if (!parse_real(tok[first + static_cast<std::size_t>(k)], c[k])) {
      fail(at_line(line) + quoted(tok[first + static_cast<std::size_t>(k)]) +
           " is not a number (" + what + ")");
    }
  }
  return {c[0], c[1], c[2]};
}

// ---------------------------------------------------------------------------------------------
// PLY

enum class PlyType { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool ply_type(std::string_view name, PlyType& t) {
  static constexpr std::pair<std::string_view, PlyType> kNames[] = {
      {"char", PlyType::Int8},     {"int8", PlyType::Int8},       {"uchar", PlyType::UInt8},
      {"uint8", PlyType::UInt8},   {"short", PlyType::Int16},     {"int16", PlyType::Int16},
      {"ushort", PlyType::UInt16}, {"uint16", PlyType::UInt16},   {"int", PlyType::Int32},
      {"int32", PlyType::Int32},   {"uint", PlyType::UInt32},     {"uint32", PlyType::UInt32},
      {"float", PlyType::Float32}, {"float32", PlyType::Float32}, {"double", PlyType::Float64},
      {"float64", PlyType::Float64}};
  for (const auto& [n, type] : kNames) {
    if (n == name) {
      t = type;
      return true;
    }
  }
  return false;
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::Int8:
    case PlyType::UInt8: return 1;
    case PlyType::Int16:
    case PlyType::UInt16: return 2;
    case PlyType::Int32:
    case PlyType::UInt32:
    case PlyType::Float32: return 4;
    case PlyType::Float64: return 8;
  }
  return 8;
}

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::Float32;  ///< the item type, for a list
  bool list = false;
  PlyType count_type = PlyType::UInt8;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { Ascii, BinaryLittle, BinaryBig };

// A binary value of type t at p, as a double (exact for every PLY type).
double ply_binary_value(const char* p, PlyType t, bool swap) {
  unsigned char b[8];
  const std::size_t n = ply_size(t);
  std::memcpy(b, p, n);
  if (swap) std::reverse(b, b + n);
  switch (t) {
    case PlyType::Int8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::UInt8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
    case PlyType::Int16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::UInt16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
    case PlyType::Int32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::UInt32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
    case PlyType::Float32: { float v; std::memcpy(&v, b, 4); return static_cast<double>(v); }
    case PlyType::Float64: { double v; std::memcpy(&v, b, 8); return v; }
  }
  return 0;
}

bool ply_ascii_value(std::string_view tok, PlyType t, double& out) {
  if (t == PlyType::Float32) {
    float f = 0;
    if (!parse_real(tok, f)) return false;
    out = static_cast<double>(f);
    return true;
  }
  if (t == PlyType::Float64) return parse_real(tok, out);
  long long v = 0;
  if (!tok.empty() && tok.front() == '+') tok.remove_prefix(1);
  const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
  if (ec != std::errc{} || end != tok.data() + tok.size()) return false;
  out = static_cast<double>(v);
  return true;
}

std::string plural(const std::string& element) {
  if (element == "vertex") return "vertices";
  return element + "s";
}

// Whitespace-separated tokens with line numbers (PLY ASCII data may wrap records freely).
class TokenReader {
 public:
  TokenReader(std::string_view data, std::size_t first_line) : data_(data), line_(first_line) {}
  bool next(std::string_view& tok) {
    while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) {
      if (data_[pos_] == '\n') ++line_;
      ++pos_;
    }
    if (pos_ >= data_.size()) return false;
    const std::size_t start = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    tok = data_.substr(start, pos_ - start);
    return true;
  }
  std::size_t line() const { return line_; }

 private:
  std::string_view data_;
  std::size_t pos_ = 0;
  std::size_t line_;
};

}  // namespace

ScanResult scan_ply(std::string_view data) {
  // --- header: at most 1 MiB of text ending in "end_header"
  constexpr std::size_t kMaxHeader = 1 << 20;
  LineReader lines(data.substr(0, std::min(data.size(), kMaxHeader)));
  std::string_view line;
  if (!lines.next(line) || line != "ply") fail("not a PLY file: it does not start with 'ply'");
  PlyFormat format = PlyFormat::Ascii;
  bool have_format = false, have_end = false;
  std::vector<PlyElement> elements;
  while (lines.next(line)) {
    const auto tok = split(line);
    // A header is ASCII text (a comment may be UTF-8: tools write their names there).
    const bool free_text = !tok.empty() && (tok[0] == "comment" || tok[0] == "obj_info");
    require_text(line, lines.number(), free_text, "a PLY header holds ASCII text only");
    if (tok.empty() || free_text) continue;
    if (tok[0] == "end_header") {
      have_end = true;
      break;
    }
    if (tok[0] == "format") {
      if (tok.size() < 2) fail(at_line(lines.number()) + "the format line names no format");
      if (tok[1] == "ascii") format = PlyFormat::Ascii;
      else if (tok[1] == "binary_little_endian") format = PlyFormat::BinaryLittle;
      else if (tok[1] == "binary_big_endian") format = PlyFormat::BinaryBig;
      else fail(at_line(lines.number()) + "unknown PLY format " + quoted(tok[1]));
      // OpenMesh reads the version as a number and, when it is not one, loops forever on the
      // failed stream (found by fuzz_mesh_ply): 1.0 is the only PLY version there is.
      if (tok.size() != 3 || tok[2] != "1.0") {
        fail(at_line(lines.number()) + "expected PLY version 1.0 after the format, got " +
             (tok.size() < 3 ? std::string("nothing") : quoted(tok[2])));
      }
      have_format = true;
    } else if (tok[0] == "element") {
      PlyElement e;
      if (tok.size() != 3 || !parse_uint(tok[2], e.count)) {
        fail(at_line(lines.number()) + "malformed element line " + quoted(line));
      }
      e.name = std::string(tok[1]);
      // The vertices and the faces are one element each: a second one made the scan take the
      // coordinates' positions from one and the records from the other, past the end of its
      // properties (found by fuzz_mesh_ply, ASan).
      if (e.name == "vertex" || e.name == "face") {
        for (const PlyElement& earlier : elements) {
          if (earlier.name == e.name) {
            fail(at_line(lines.number()) + "a second '" + e.name + "' element (a header declares one)");
          }
        }
      }
      elements.push_back(std::move(e));
    } else if (tok[0] == "property") {
      if (elements.empty()) fail(at_line(lines.number()) + "a property before any element");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list" && ply_type(tok[2], p.count_type) &&
          ply_type(tok[3], p.type)) {
        p.list = true;
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3 && ply_type(tok[1], p.type)) {
        p.name = std::string(tok[2]);
      } else {
        fail(at_line(lines.number()) + "malformed property line " + quoted(line));
      }
      elements.back().properties.push_back(std::move(p));
    } else {
      fail(at_line(lines.number()) + "unexpected header line " + quoted(line));
    }
  }
  if (!have_end) fail("the header has no 'end_header' line within its first 1 MiB");
  if (!have_format) fail("the header has no 'format' line");
  // Records of no properties take no bytes, so the byte need below cannot bound their count, and
  // walking 10^17 of them ran for ever (found by fuzz_mesh_ply). Nothing is ever stored in them.
  for (const PlyElement& e : elements) {
    if (e.count > 0 && e.properties.empty()) {
      fail("the header's element " + quoted(e.name) + " claims " + std::to_string(e.count) +
           " records but has no properties");
    }
  }
  const std::size_t body_offset = lines.offset();
  const std::string_view body = data.substr(body_offset);

  // --- which element and properties hold the vertices and faces
  const PlyElement* vertex = nullptr;
  std::array<int, 3> xyz = {-1, -1, -1};
  bool have_faces = false;
  for (const PlyElement& e : elements) {
    if (e.name == "vertex") {
      vertex = &e;
      for (std::size_t i = 0; i < e.properties.size(); ++i) {
        const PlyProperty& p = e.properties[i];
        for (int k = 0; k < 3; ++k) {
          if (!p.list && p.name == std::string(1, static_cast<char>('x' + k))) {
            xyz[static_cast<std::size_t>(k)] = static_cast<int>(i);
          }
        }
      }
    } else if (e.name == "face") {
      for (const PlyProperty& p : e.properties) {
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) have_faces = true;
      }
      if (!have_faces && e.count > 0) fail("the face element has no vertex_indices list");
    }
  }
  if (vertex == nullptr) fail("the header declares no vertex element");
  if (std::find(xyz.begin(), xyz.end(), -1) != xyz.end()) {
    fail("the vertex element lacks one of the properties x, y, z");
  }
  if (vertex->count > std::numeric_limits<std::uint32_t>::max()) {
    fail("the header claims " + std::to_string(vertex->count) +
         " vertices, more than a TriangleMesh can index (2^32 - 1)");
  }

  // --- every count against the bytes that are there, before anything is allocated. A binary record
  // needs at least the sum of its scalar sizes (a list at least its count); an ASCII record at
  // least one character and one separator per property.
  const bool binary = format != PlyFormat::Ascii;
  long double needed = 0;
  for (const PlyElement& e : elements) {
    std::size_t record = 0;
    for (const PlyProperty& p : e.properties) {
      record += binary ? ply_size(p.list ? p.count_type : p.type) : 2;
    }
    const long double element_needs = static_cast<long double>(e.count) * record;
    if (element_needs > static_cast<long double>(body.size())) {
      fail("the header claims " + std::to_string(e.count) + ' ' + plural(e.name) +
           ", which needs at least " + byte_count_text(element_needs) +
           " bytes, but the file has only " + std::to_string(body.size()) +
           " bytes after its header");
    }
    needed += element_needs;
  }
  if (needed > static_cast<long double>(body.size())) {
    fail("truncated: the header's elements need at least " +
         byte_count_text(needed) + " bytes, but the file has only " +
         std::to_string(body.size()) + " bytes after its header");
  }

  ScanResult r;
  r.binary = binary;
  {
    bool all_same = true;
    const PlyType t0 = vertex->properties[static_cast<std::size_t>(xyz[0])].type;
    for (const int i : xyz) all_same = all_same && vertex->properties[static_cast<std::size_t>(i)].type == t0;
    r.coordinates = !all_same                      ? "mixed"
                    : t0 == PlyType::Float32       ? "float32"
                    : t0 == PlyType::Float64       ? "float64"
                                                   : "int";
  }
  r.vertices.resize(static_cast<std::size_t>(vertex->count));

  // --- walk every record of every element, in the file's order
  auto truncated = [](const PlyElement& e, std::uint64_t i) {
    fail("truncated: the data ends inside " + e.name + ' ' + std::to_string(i) + " of " +
         std::to_string(e.count));
  };
  if (binary) {
    const bool swap = (format == PlyFormat::BinaryBig) != (std::endian::native == std::endian::big);
    std::size_t pos = 0;
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        double c[3] = {0, 0, 0};
        for (std::size_t j = 0; j < e.properties.size(); ++j) {
          const PlyProperty& p = e.properties[j];
          if (p.list) {
            const std::size_t cs = ply_size(p.count_type);
            if (body.size() - pos < cs) truncated(e, i);
            const double n = ply_binary_value(body.data() + pos, p.count_type, swap);
            pos += cs;
            if (!(n >= 0) || n != std::floor(n)) {
              fail(e.name + ' ' + std::to_string(i) + ": a list has a negative length");
            }
            const long double bytes = static_cast<long double>(n) * ply_size(p.type);
            if (bytes > static_cast<long double>(body.size() - pos)) truncated(e, i);
            pos += static_cast<std::size_t>(bytes);
          } else {
            const std::size_t s = ply_size(p.type);
            if (body.size() - pos < s) truncated(e, i);
            if (is_vertex) {
              for (int k = 0; k < 3; ++k) {
                if (xyz[static_cast<std::size_t>(k)] == static_cast<int>(j)) {
                  c[k] = ply_binary_value(body.data() + pos, p.type, swap);
                }
              }
            }
            pos += s;
          }
        }
        if (is_vertex) {
          r.vertices[static_cast<std::size_t>(i)] = {c[0], c[1], c[2]};
          require_finite(r.vertices[static_cast<std::size_t>(i)], static_cast<std::size_t>(i));
        }
      }
    }
  } else {
    const std::size_t header_lines = lines.number();
    TokenReader tokens(body, header_lines + 1);
    std::string_view tok;
    for (const PlyElement& e : elements) {
      const bool is_vertex = &e == vertex;
      for (std::uint64_t i = 0; i < e.count; ++i) {
        double c[3] = {0, 0, 0};
        for (std::size_t j = 0; j < e.properties.size(); ++j) {
          const PlyProperty& p = e.properties[j];
          if (!tokens.next(tok)) truncated(e, i);
          if (p.list) {
            std::uint64_t n = 0;
            if (!parse_uint(tok, n)) {
              fail(at_line(tokens.line()) + quoted(tok) + " is not a list length (" + e.name +
                   ' ' + std::to_string(i) + ')');
            }
            for (std::uint64_t k = 0; k < n; ++k) {
              if (!tokens.next(tok)) truncated(e, i);
            }
          } else {
            double value = 0;
            if (!ply_ascii_value(tok, p.type, value)) {
              fail(at_line(tokens.line()) + quoted(tok) + " is not a number (" + e.name + ' ' +
                   std::to_string(i) + ", property " + p.name + ')');
            }
            if (is_vertex) {
              for (int k = 0; k < 3; ++k) {
                if (xyz[static_cast<std::size_t>(k)] == static_cast<int>(j)) c[k] = value;
              }
            }
          }
        }
        if (is_vertex) {
          r.vertices[static_cast<std::size_t>(i)] = {c[0], c[1], c[2]};
          require_finite(r.vertices[static_cast<std::size_t>(i)], static_cast<std::size_t>(i));
        }
      }
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// OBJ: every "v x y z [w | r g b]" line, in order.

ScanResult scan_obj(std::string_view data) {
  ScanResult r;
  r.coordinates = "decimal";
  LineReader lines(data);
  std::string_view line;
  std::size_t faces = 0;
  while (lines.next(line)) {
    require_text(line, lines.number(), true, "an OBJ file is text, with no control characters but tab");
    const auto tok = split(line);
    // OpenMesh's OBJ reader drops a face of fewer than 3 vertices without a word: refused here.
    // Its references are "v", "v/vt", "v//vn" or "v/vt/vn"; v counts from 1, or back from -1 (the
    // last vertex so far). 0 and a relative index before the first vertex are refused here, where
    // the index as written is known (OpenMesh's reader resolves it first).
    if (!tok.empty() && tok[0] == "f") {
      std::size_t corners = 0;
      for (std::size_t k = 1; k < tok.size() && tok[k].front() != '#'; ++k, ++corners) {
        const std::string_view ref = tok[k].substr(0, tok[k].find('/'));
        long long v = 0;
        const auto [end, ec] = std::from_chars(ref.data(), ref.data() + ref.size(), v);
        const std::string where = at_line(lines.number()) + "face " + std::to_string(faces) + ": ";
        if (ref.empty() || ec != std::errc{} || end != ref.data() + ref.size()) {
          fail(where + "vertex reference " + quoted(tok[k]) + " does not start with an integer index");
        }
        if (v == 0) fail(where + "OBJ index 0 (indices count from 1, or back from -1)");
        if (v < 0 && static_cast<unsigned long long>(-(v + 1)) >= r.vertices.size()) {
          fail(where + "relative index " + std::to_string(v) + " reaches before the first vertex (" +
               std::to_string(r.vertices.size()) + " vertices so far)");
        }
      }
      if (corners < 3) {
        fail(at_line(lines.number()) + "face " + std::to_string(faces) + " has " +
             std::to_string(corners) + " vertices; a face needs at least 3");
      }
      ++faces;
      continue;
    }
    if (tok.empty() || tok[0] != "v") continue;
    const std::size_t index = r.vertices.size();
    r.vertices.push_back(three_coordinates(tok, 1, lines.number(), "vertex " + std::to_string(index)));
    require_finite(r.vertices.back(), index);
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// OFF: "[ST][C][N]OFF", then "nV nF nE", then nV vertex lines (x y z first), then nF faces.

ScanResult scan_off(std::string_view data) {
  ScanResult r;
  r.coordinates = "decimal";
  LineReader lines(data);
  std::string_view line;
  // Lines that carry data: '#' starts a comment, blank lines are skipped.
  auto next_data_line = [&](std::vector<std::string_view>& tok) {
    while (lines.next(line)) {
      const std::size_t hash = line.find('#');
      tok = split(hash == std::string_view::npos ? line : line.substr(0, hash));
      if (!tok.empty()) return true;
    }
    return false;
  };
  std::vector<std::string_view> tok;
  if (!next_data_line(tok)) fail("empty file: no OFF header");
  const std::string_view head = tok[0];
  const bool known = head.size() >= 3 && head.substr(head.size() - 3) == "OFF" &&
                     std::all_of(head.begin(), head.end() - 3, [](char c) {
                       return c == 'S' || c == 'T' || c == 'C' || c == 'N';
                     });
  if (!known) {
    fail(at_line(lines.number()) + "not an OFF header: " + quoted(head) +
         " (expected OFF, COFF, NOFF, STOFF, ...; 4OFF and nOFF are not supported)");
  }
  if (std::find(tok.begin(), tok.end(), "BINARY") != tok.end()) {
    fail(at_line(lines.number()) + "binary OFF is not supported");
  }
  std::vector<std::string_view> counts(tok.begin() + 1, tok.end());
  if (counts.empty() && !next_data_line(counts)) fail("truncated: no vertex and face counts");
  // Exactly three: OpenMesh reads three numbers with >>, so a missing edge count would take the
  // first coordinate's place and an extra number would shift every vertex.
  std::uint64_t nv = 0, nf = 0, ne = 0;
  if (counts.size() != 3 || !parse_uint(counts[0], nv) || !parse_uint(counts[1], nf) || !parse_uint(counts[2], ne)) {
    fail(at_line(lines.number()) + "expected the counts 'vertices faces edges' (three non-negative integers)");
  }
  // A vertex line is at least "0 0 0\n" (6 bytes), a face line at least "0\n" (2 bytes).
  const long double needed = 6.0L * nv + 2.0L * nf;
  if (needed > static_cast<long double>(data.size())) {
    fail("the header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces, which need at least " + byte_count_text(needed) +
         " bytes, but the file has only " + std::to_string(data.size()) + " bytes");
  }
  if (nv > std::numeric_limits<std::uint32_t>::max()) {
    fail("the header claims " + std::to_string(nv) + " vertices, more than a TriangleMesh can index");
  }
  r.vertices.reserve(static_cast<std::size_t>(nv));
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!next_data_line(tok)) {
      fail("truncated: the file ends after " + std::to_string(i) + " of " + std::to_string(nv) +
           " vertices");
    }
    r.vertices.push_back(three_coordinates(tok, 0, lines.number(), "vertex " + std::to_string(i)));
    require_finite(r.vertices.back(), static_cast<std::size_t>(i));
  }
  for (std::uint64_t i = 0; i < nf; ++i) {
    if (!next_data_line(tok)) {
      fail("truncated: the file ends after " + std::to_string(i) + " of " + std::to_string(nf) +
           " faces");
    }
    // OpenMesh reads a face's vertex count as unsigned ("-1" becomes 4294967295) and then reads
    // that many indices, for ever once the stream has failed (found by fuzz_mesh_off): the count
    // must be a non-negative integer with that many indices after it on its line.
    std::uint64_t corners = 0;
    if (tok.empty() || !parse_uint(tok[0], corners) || corners >= tok.size()) {
      fail(at_line(lines.number()) + "face " + std::to_string(i) +
           ": expected a vertex count and that many vertex indices");
    }
    // OpenMesh's OFF reader also grows a vector without bound on a face with fewer than 3 corners
    // or an index past the vertex count (found by fuzz_mesh_off): both are refused here, before
    // OpenMesh sees the file.
    if (corners < 3) {
      fail(at_line(lines.number()) + "face " + std::to_string(i) + " has " +
           std::to_string(corners) + " vertices; a face needs at least 3");
    }
    for (std::uint64_t k = 1; k <= corners; ++k) {
      std::uint64_t index = 0;
      if (!parse_uint(tok[k], index)) {
        fail(at_line(lines.number()) + "face " + std::to_string(i) + ": vertex index " +
             quoted(tok[k]) + " is not a non-negative integer");
      }
      if (index >= nv) {
        fail(at_line(lines.number()) + "face " + std::to_string(i) + " refers to vertex " +
             std::to_string(index) + " but there are " + std::to_string(nv) + " vertices");
      }
    }
  }
  // Data after the declared faces means the counts are wrong (OpenMesh would ignore it).
  if (next_data_line(tok)) {
    fail(at_line(lines.number()) + "data after the " + std::to_string(nv) + " vertices and " +
         std::to_string(nf) + " faces the header declares");
  }
  return r;
}

// ---------------------------------------------------------------------------------------------
// STL. Binary: an 80-byte header, a uint32 triangle count n, then n records of 50 bytes (normal,
// three corners as float32, a uint16). ASCII: "solid ... facet normal ... vertex x y z ...".
// The decision is OpenMesh's own (binary exactly when the size is 84 + 50 n), extended so that a
// damaged binary file is not mistaken for ASCII: a file is ASCII only if it starts with "solid" and
// its first 512 bytes are text.

ScanResult scan_stl(std::string_view data) {
  ScanResult r;
  r.exact = false;  // OpenMesh's float coordinates are the file's (binary) or STL's precision
  r.coordinates = "float32";
  std::uint64_t n = 0;
  if (data.size() >= 84) {
    std::uint32_t count = 0;
    std::memcpy(&count, data.data() + 80, 4);
    if constexpr (std::endian::native == std::endian::big) count = byteswap32(count);
    n = count;
  }
  const bool size_matches = data.size() >= 84 && 84 + 50 * n == data.size();
  std::string_view lead = data.substr(0, 512);
  while (!lead.empty() && std::isspace(static_cast<unsigned char>(lead.front()))) lead.remove_prefix(1);
  const bool text = std::all_of(lead.begin(), lead.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u == '\n' || u == '\r' || u == '\t' || (u >= 32 && u < 127);
  });
  const bool ascii = !size_matches && lead.substr(0, 5) == "solid" && text;

  if (!ascii) {
    r.binary = true;
    if (data.size() < 84) {
      fail("truncated: " + std::to_string(data.size()) +
           " bytes, but a binary STL needs at least 84 (header and triangle count)");
    }
    if (!size_matches) {
      const std::uint64_t expected = 84 + 50 * n;
      fail((expected > data.size() ? std::string("truncated: ") : std::string()) +
           "the header claims " + std::to_string(n) + " triangles (" + std::to_string(expected) +
           " bytes) but the file has " + std::to_string(data.size()) + " bytes");
    }
    for (std::uint64_t t = 0; t < n; ++t) {
      for (int c = 0; c < 3; ++c) {
        float v[3];
        std::memcpy(v, data.data() + 84 + 50 * t + 12 + 12 * static_cast<std::uint64_t>(c), 12);
        if constexpr (std::endian::native == std::endian::big) {
          for (float& f : v) f = std::bit_cast<float>(byteswap32(std::bit_cast<std::uint32_t>(f)));
        }
        const Vec3d p{v[0], v[1], v[2]};
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
          fail("triangle " + std::to_string(t) + ", corner " + std::to_string(c) +
               " has a non-finite coordinate " + point_text(p));
        }
      }
    }
    return r;
  }

  // ASCII: check each "vertex" line (OpenMesh keeps a stale value when a number does not parse).
  LineReader lines(data);
  std::string_view line;
  std::size_t corners = 0;
  std::size_t last_line = 0;     // the last line that holds anything, and its first word
  std::string last_word;
  while (lines.next(line)) {
    require_text(line, lines.number(), true, "an ASCII STL file is text, with no control characters but tab");
    const auto tok = split(line);
    if (!tok.empty()) {
      last_line = lines.number();
      last_word.assign(tok[0]);
      for (char& ch : last_word) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    }
    if (tok.empty() || (tok[0] != "vertex" && tok[0] != "VERTEX")) continue;
    const std::string what = "triangle " + std::to_string(corners / 3) + ", corner " +
                             std::to_string(corners % 3);
    if (tok.size() < 4) fail(at_line(lines.number()) + what + " needs three coordinates");
    float c[3];
    for (int k = 0; k < 3; ++k) {
      if (!parse_real(tok[1 + static_cast<std::size_t>(k)], c[k])) {
        fail(at_line(lines.number()) + quoted(tok[1 + static_cast<std::size_t>(k)]) +
             " is not a number (" + what + ")");
      }
    }
    const Vec3d p{c[0], c[1], c[2]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
      fail(at_line(lines.number()) + what + " has a non-finite coordinate " + point_text(p));
    }
    ++corners;
  }
  // A cut file: inside a facet, or between facets (then OpenMesh would read the triangles before
  // the cut without a word), so an ASCII STL must end with its "endsolid" line.
  if (corners % 3 != 0) {
    fail(at_line(last_line) + "truncated: the file ends inside triangle " + std::to_string(corners / 3) +
         ", after " + std::to_string(corners % 3) + " of its 3 corners");
  }
  if (last_word != "endsolid") {
    fail(at_line(last_line) + "truncated: the file ends after " + std::to_string(corners / 3) +
         " triangles without its 'endsolid' line");
  }
  return r;
}

}  // namespace snell::detail
