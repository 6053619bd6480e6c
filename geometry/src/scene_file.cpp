// Scene files: JSON (docs/SCENES.md) into a snell::Scene, every error naming file, line and field.
//
// Two passes. First nlohmann's SAX parser reads the text into an ordered_json document while a
// counting iterator records, for every value, the line it stands on, keyed by its field path
// ("objects[2].shape.radius"); duplicate keys are refused there. Then a reader walks the document:
// each object's keys are asked for by name, and a key nobody asked for is an error, so a misspelt
// field is never silently ignored.
#include <snell/core/error.hpp>
#include <snell/geometry/bumpy_sphere.hpp>
#include <snell/geometry/box.hpp>
#include <snell/geometry/cylinder.hpp>
#include <snell/geometry/icosphere.hpp>
#include <snell/geometry/mesh_check.hpp>
#include <snell/geometry/mesh_io.hpp>
#include <snell/geometry/prism.hpp>
#include <snell/geometry/scene_file.hpp>
#include <snell/geometry/tumbler.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

namespace snell {
namespace {

using Json = nlohmann::ordered_json;

// ---- pass 1: text to document, with lines --------------------------------------------------------

/// Where the lexer is. nlohmann's lexer reads one character at a time through the iterator and
/// reads at most one character past a number (then "ungets" it internally, not from us); that
/// extra character is a delimiter or whitespace. So when a SAX event fires, the last
/// non-whitespace character read is the token's last character (or '{' / '[' for a container
/// start), and its line is the token's line (JSON tokens never span lines).
struct LineCounter {
  int line = 1;               // line of the next character
  int last_char_line = 1;     // line of the last character read
  int last_token_line = 1;    // line of the last non-whitespace character read
};

/// A forward iterator over the text that counts lines as nlohmann reads through it.
class CountingIterator {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  CountingIterator() = default;
  CountingIterator(const char* p, LineCounter* counter) : p_(p), counter_(counter) {}
  // nlohmann dereferences each character exactly once, just before advancing past it.
  reference operator*() const {
    const char c = *p_;
    counter_->last_char_line = counter_->line;
    if (c != ' ' && c != '\t' && c != '\n' && c != '\r') counter_->last_token_line = counter_->line;
    if (c == '\n') ++counter_->line;
    return *p_;
  }
  CountingIterator& operator++() {
    ++p_;
    return *this;
  }
  CountingIterator operator++(int) {
    CountingIterator old = *this;
    ++p_;
    return old;
  }
  bool operator==(const CountingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const CountingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_ = nullptr;
  LineCounter* counter_ = nullptr;
};

/// An error already located (file, line, field): passed on unchanged by the catch blocks that
/// locate snell's other exceptions.
class LocatedError : public InvalidInput {
 public:
  using InvalidInput::InvalidInput;
};

/// What pass 1 produces.
struct Document {
  std::string file;                  // as named in messages
  std::string base_dir;              // for relative mesh paths
  Json root;
  std::map<std::string, int> lines;  // field path -> line of its value

  int line_of(const std::string& path) const {
    const auto it = lines.find(path);
    return it == lines.end() ? 1 : it->second;
  }
  [[noreturn]] void fail(const std::string& path, int line, const std::string& what) const {
    throw LocatedError(file + ":" + std::to_string(line) + ": " +
                       (path.empty() ? std::string("(top level)") : path) + ": " + what);
  }
};

/// Builds the document and the line map from SAX events.
class LineRecordingSax {
 public:
  LineRecordingSax(Document& doc, const LineCounter& counter) : doc_(doc), counter_(counter) {}

  bool null() { return put(Json(nullptr)); }
  bool boolean(bool v) { return put(Json(v)); }
  bool number_integer(Json::number_integer_t v) { return put(Json(v)); }
  bool number_unsigned(Json::number_unsigned_t v) { return put(Json(v)); }
  bool number_float(Json::number_float_t v, const std::string&) { return put(Json(v)); }
  bool string(std::string& v) { return put(Json(std::move(v))); }
  bool binary(Json::binary_t&) { return refuse("binary values are not JSON text"); }
  bool start_object(std::size_t) { return open(Json::object()); }
  bool start_array(std::size_t) { return open(Json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  bool key(std::string& k) {
    Frame& top = stack_.back();
    if (top.value->contains(k)) {
      error_path_ = child_path(top, k);
      error_line_ = counter_.last_token_line;
      error_ = "duplicate key '" + k + "'";
      return false;
    }
    top.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..." —
    // keep what follows the position; the line is ours.
    std::string what = e.what();
    const std::size_t at = what.find("parse error");
    if (at != std::string::npos) {
      const std::size_t colon = what.find(": ", at);
      if (colon != std::string::npos) what = what.substr(colon + 2);
    }
    error_ = "not valid JSON: " + what;
    error_line_ = counter_.last_char_line;
    error_path_ = stack_.empty() ? std::string() : stack_.back().path;
    return false;
  }

  /// After sax_parse returned false.
  [[noreturn]] void rethrow() const {
    doc_.fail(error_path_, error_line_, error_.empty() ? "not valid JSON" : error_);
  }

 private:
  struct Frame {
    Json* value;
    std::string path;
    std::string key;  // objects: the key whose value comes next
  };

  static std::string child_path(const Frame& f, const std::string& key) {
    return f.path.empty() ? key : f.path + "." + key;
  }

  bool refuse(const std::string& what) {
    error_ = what;
    error_line_ = counter_.last_token_line;
    error_path_ = stack_.empty() ? std::string() : stack_.back().path;
    return false;
  }

  // Places v as the next value; returns where it went (for containers) via slot_.
  bool place(Json v, std::string& path) {
    if (stack_.empty()) {
      doc_.root = std::move(v);
      slot_ = &doc_.root;
      path.clear();
    } else {
      Frame& top = stack_.back();
      if (top.value->is_array()) {
        path = top.path + "[" + std::to_string(top.value->size()) + "]";
        top.value->push_back(std::move(v));
        slot_ = &top.value->back();
      } else {
        path = child_path(top, top.key);
        slot_ = &((*top.value)[top.key] = std::move(v));
      }
    }
    doc_.lines[path] = counter_.last_token_line;
    return true;
  }
  bool put(Json v) {
    std::string path;
    return place(std::move(v), path);
  }
  bool open(Json v) {
    std::string path;
    place(std::move(v), path);
    stack_.push_back({slot_, path, {}});
    return true;
  }
  bool close() {
    stack_.pop_back();
    return true;
  }

  Document& doc_;
  const LineCounter& counter_;
  std::vector<Frame> stack_;
  Json* slot_ = nullptr;
  std::string error_, error_path_;
  int error_line_ = 1;
};

Document parse_document(std::string_view text, const std::string& name,
                        const std::string& base_dir) {
  Document doc{name, base_dir, {}, {}};
  LineCounter counter;
  LineRecordingSax sax(doc, counter);
  const CountingIterator first(text.data(), &counter), last(text.data() + text.size(), &counter);
  if (!Json::sax_parse(first, last, &sax)) sax.rethrow();
  return doc;
}

// ---- pass 2: document to scene ---------------------------------------------------------------

std::string show(double x) {
  std::ostringstream os;
  os.precision(17);
  os << x;
  return os.str();
}

/// A value in the document with its field path; failing names file, line and path.
class Node {
 public:
  Node(const Document& doc, const Json& j, std::string path)
      : doc_(&doc), j_(&j), path_(std::move(path)) {}

  const Json& json() const { return *j_; }
  const std::string& path() const { return path_; }
  int line() const { return doc_->line_of(path_); }
  const Document& doc() const { return *doc_; }
  [[noreturn]] void fail(const std::string& what) const { doc_->fail(path_, line(), what); }
  std::string got() const { return "got " + j_->dump(); }

  Node element(std::size_t i) const {
    return Node(*doc_, (*j_)[i], path_ + "[" + std::to_string(i) + "]");
  }
  std::size_t size() const { return j_->size(); }

  double number() const {
    if (!j_->is_number()) fail("must be a number, " + got());
    return j_->get<double>();
  }
  double finite() const {
    const double x = number();
    if (!std::isfinite(x)) fail("must be a finite number, " + got());
    return x;
  }
  double positive() const {
    if (!j_->is_number() || !(j_->get<double>() > 0) || !std::isfinite(j_->get<double>()))
      fail("must be a positive number, " + got());
    return j_->get<double>();
  }
  long long integer(long long lo, long long hi) const {
    if (!j_->is_number_integer() && !j_->is_number_unsigned())
      fail("must be an integer, " + got());
    if (j_->is_number_unsigned() && j_->get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], " + got());
    const long long v = j_->get<long long>();
    if (v < lo || v > hi)
      fail("must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], " + got());
    return v;
  }
  std::string string() const {
    if (!j_->is_string()) fail("must be a string, " + got());
    return j_->get<std::string>();
  }
  Vec3d vec3() const {
    if (!j_->is_array() || j_->size() != 3) fail("must be an array of 3 numbers [x, y, z], " + got());
    for (std::size_t i = 0; i < 3; ++i)
      if (!(*j_)[i].is_number() || !std::isfinite((*j_)[i].get<double>()))
        fail("must be an array of 3 finite numbers [x, y, z], " + got());
    return {(*j_)[0].get<double>(), (*j_)[1].get<double>(), (*j_)[2].get<double>()};
  }
  Vec3d nonzero_vec3() const {
    const Vec3d v = vec3();
    if (v.x == 0 && v.y == 0 && v.z == 0) fail("must be a non-zero vector, " + got());
    return v;
  }
  std::vector<double> numbers() const {
    if (!j_->is_array() || j_->empty()) fail("must be a non-empty array of numbers, " + got());
    std::vector<double> out;
    for (std::size_t i = 0; i < j_->size(); ++i) out.push_back(element(i).finite());
    return out;
  }

 private:
  const Document* doc_;
  const Json* j_;
  std::string path_;
};

/// The fields of a JSON object, asked for by name; finish() refuses the keys nobody asked for.
class Fields {
 public:
  explicit Fields(Node node) : node_(std::move(node)) {
    if (!node_.json().is_object()) node_.fail("must be an object {...}, " + node_.got());
  }
  const Node& node() const { return node_; }

  std::optional<Node> optional(const std::string& key) {
    known_.push_back(key);
    const auto it = node_.json().find(key);
    if (it == node_.json().end()) return std::nullopt;
    used_.insert(key);
    return Node(node_.doc(), *it, child(key));
  }
  Node required(const std::string& key) {
    if (auto n = optional(key)) return *n;
    node_.fail("missing field '" + key + "'");
  }
  /// The one key of `choices` the object holds (exactly one).
  std::string one_of(const std::vector<std::string>& choices) {
    std::string found;
    for (const std::string& c : choices)
      if (node_.json().contains(c)) {
        if (!found.empty())
          node_.fail("holds both '" + found + "' and '" + c + "'; give one of " + list(choices));
        found = c;
      }
    if (found.empty()) {
      // A misspelt kind reads better as "unknown field" than as "missing".
      for (const auto& [k, v] : node_.json().items())
        if (!is_known(k, choices) && !is_known(k, known_))
          Node(node_.doc(), v, child(k)).fail("unknown field; expected one of " + list(choices));
      node_.fail("needs one of " + list(choices));
    }
    return found;
  }
  void finish() const {
    for (const auto& [k, v] : node_.json().items())
      if (!used_.count(k))
        Node(node_.doc(), v, child(k)).fail("unknown field; known here: " + list(known_));
  }

 private:
  std::string child(const std::string& key) const {
    return node_.path().empty() ? key : node_.path() + "." + key;
  }
  static bool is_known(const std::string& k, const std::vector<std::string>& keys) {
    for (const auto& x : keys)
      if (x == k) return true;
    return false;
  }
  static std::string list(const std::vector<std::string>& keys) {
    std::string s;
    for (const auto& k : keys) s += (s.empty() ? "" : ", ") + k;
    return s.empty() ? "(none)" : s;
  }

  Node node_;
  std::vector<std::string> known_;
  std::set<std::string> used_;
};

double optional_number(Fields& f, const std::string& key, double fallback) {
  const auto n = f.optional(key);
  return n ? n->finite() : fallback;
}
double optional_positive(Fields& f, const std::string& key, double fallback) {
  const auto n = f.optional(key);
  return n ? n->positive() : fallback;
}
int optional_int(Fields& f, const std::string& key, int fallback, int lo, int hi) {
  const auto n = f.optional(key);
  return n ? static_cast<int>(n->integer(lo, hi)) : fallback;
}
Vec3d optional_vec3(Fields& f, const std::string& key, const Vec3d& fallback, bool nonzero) {
  const auto n = f.optional(key);
  if (!n) return fallback;
  return nonzero ? n->nonzero_vec3() : n->vec3();
}

/// The message of a snell exception without its "function: " prefix when that is just noise.
std::string strip_prefix(const std::string& what, const std::string& prefix) {
  return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
}

// ---- materials ----

WavelengthRange range_um(Fields& f) {
  const Node n = f.required("range_um");
  const std::vector<double> r = n.numbers();
  if (r.size() != 2 || !(r[0] > 0) || !(r[0] < r[1]))
    n.fail("must be [min, max] in µm with 0 < min < max, " + n.got());
  return {r[0], r[1]};
}

/// A material definition: a catalogue name or an object (index, sellmeier, cauchy, schott, air).
/// `named` holds the scene's "materials"; `fallback_name` names an unnamed definition.
Medium read_material(const Node& n, const std::map<std::string, Medium>* named,
                     const std::string& fallback_name) {
  if (n.json().is_string()) {
    const std::string name = n.string();
    if (named) {
      const auto it = named->find(name);
      if (it != named->end()) return it->second;
    }
    try {
      return material(name);
    } catch (const InvalidInput& e) {
      std::string what = strip_prefix(e.what(), "snell::material: ");
      if (named && !named->empty()) {
        std::string mine;
        for (const auto& [k, v] : *named) mine += (mine.empty() ? "" : ", ") + k;
        what += "; the scene's own materials: " + mine;
      }
      n.fail(what);
    }
  }
  if (!n.json().is_object())
    n.fail("must be a material name (a string) or a definition {\"index\": ...}, " + n.got());
  Fields f(n);
  const std::string kind = f.one_of({"index", "sellmeier", "cauchy", "schott", "air"});
  std::string name = fallback_name;
  if (const auto nn = f.optional("name")) name = nn->string();
  const std::string source = "scene file " + n.doc().file;
  std::optional<Medium> m;
  const Node spec = f.required(kind);
  try {
    if (kind == "index") {
      m = Medium::constant(spec.positive(), name);
    } else if (kind == "sellmeier") {
      Fields s(spec);
      const std::vector<double> B = s.required("B").numbers();
      const Node cn = s.required("C_um2");
      const std::vector<double> C = cn.numbers();
      if (C.size() != B.size()) cn.fail("must have as many terms as B (" + std::to_string(B.size()) + ")");
      s.finish();
      m = Medium::sellmeier(name, B, C, range_um(f), source);
    } else if (kind == "cauchy") {
      Fields s(spec);
      const std::vector<double> A = s.required("A").numbers();
      s.finish();
      m = Medium::cauchy(name, A, range_um(f), source);
    } else if (kind == "schott") {
      Fields s(spec);
      const std::vector<double> A = s.required("A").numbers();
      const Node pn = s.required("powers");
      std::vector<int> powers;
      if (!pn.json().is_array() || pn.size() != A.size())
        pn.fail("must be an array of " + std::to_string(A.size()) + " integers (one per A), " + pn.got());
      for (std::size_t i = 0; i < pn.size(); ++i)
        powers.push_back(static_cast<int>(pn.element(i).integer(-64, 64)));
      s.finish();
      m = Medium::schott_polynomial(name, A, powers, range_um(f), source);
    } else {  // air
      Fields s(spec);
      const double t = optional_number(s, "temperature_c", 15.0);
      const double p = optional_number(s, "pressure_pa", 101325.0);
      const double co2 = optional_number(s, "co2_ppm", 450.0);
      s.finish();
      m = Medium::air(t, p, co2);
    }
  } catch (const LocatedError&) {
    throw;
  } catch (const InvalidInput& e) {
    // A Medium factory refused the numbers (a pole in range, a negative index, ...).
    spec.fail(e.what());
  }
  f.finish();
  return *m;
}

// ---- transforms ----

std::array<double, 9> multiply(const std::array<double, 9>& a, const std::array<double, 9>& b) {
  std::array<double, 9> c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
  return c;
}

struct Placement {
  RigidTransform transform;
  bool rotated = false;  // false: rotation is the identity, only a translation is applied
};

Placement read_rotation(const Node& n, Placement p) {
  Fields f(n);
  const Vec3d axis = f.required("axis").nonzero_vec3();
  const double angle = f.required("angle_deg").finite();
  f.finish();
  RigidTransform r;
  try {
    r = RigidTransform::axis_angle(axis, angle);
  } catch (const InvalidInput& e) {
    n.fail(strip_prefix(e.what(), "RigidTransform::axis_angle: "));
  }
  // Applied after the rotations listed before it.
  p.transform.rotation = p.rotated ? multiply(r.rotation, p.transform.rotation) : r.rotation;
  p.rotated = true;
  return p;
}

Placement read_transform(const std::optional<Node>& n) {
  Placement p;
  if (!n) return p;
  Fields f(*n);
  if (const auto r = f.optional("rotate")) {
    if (r->json().is_array()) {
      if (r->size() == 0) r->fail("must hold at least one rotation {\"axis\", \"angle_deg\"}");
      for (std::size_t i = 0; i < r->size(); ++i) p = read_rotation(r->element(i), p);
    } else {
      p = read_rotation(*r, p);
    }
  }
  if (const auto t = f.optional("translate")) p.transform.translation = t->vec3();
  f.finish();
  try {
    p.transform.validate("transform");
  } catch (const InvalidInput& e) {
    n->fail(strip_prefix(e.what(), "transform: "));
  }
  return p;
}

/// Vertices into world coordinates. Translation only: v + t, one rounding per coordinate that
/// depends on that coordinate alone, so vertices that agreed bit for bit still do (shared faces
/// stay exact, tumbler.hpp). A general rotation rounds each coordinate from all three; one about
/// z alone keeps the sharing (x', y' depend on (x, y) only, z' on z only: the zeros of the
/// matrix are exact), which straw.json relies on and scene_file_test checks.
void place_mesh(TriangleMesh& m, const Placement& p) {
  const Vec3d& t = p.transform.translation;
  for (Vec3d& v : m.vertices)
    v = p.rotated ? p.transform.to_world_point(v) : Vec3d{v.x + t.x, v.y + t.y, v.z + t.z};
}

// ---- shapes ----

LensSurface read_lens_surface(const Node& n) {
  Fields f(n);
  LensSurface s;
  const auto c = f.optional("curvature");
  const auto r = f.optional("radius");
  if (c && r) n.fail("holds both 'curvature' and 'radius'; give one (or neither: flat)");
  if (c) s.curvature = c->finite();
  if (r) {
    const double R = r->finite();
    if (R == 0) r->fail("must be non-zero (a flat surface: curvature 0, or leave both out), got 0");
    s.curvature = 1 / R;
  }
  s.conic = optional_number(f, "conic", 0.0);
  f.finish();
  return s;
}

ShapeParameters read_analytic(const std::string& kind, const Node& n) {
  Fields f(n);
  ShapeParameters shape;
  if (kind == "sphere") {
    shape = SphereShape{f.required("radius").positive()};
  } else if (kind == "box") {
    BoxShape b{f.required("lo").vec3(), f.required("hi").vec3()};
    if (!(b.lo.x < b.hi.x && b.lo.y < b.hi.y && b.lo.z < b.hi.z))
      n.fail("lo must be below hi on every axis");
    shape = b;
  } else if (kind == "cylinder") {
    CylinderShape c{f.required("radius").positive(), f.required("z0").finite(), 0};
    const Node z1 = f.required("z1");
    c.z1 = z1.finite();
    if (!(c.z0 < c.z1)) z1.fail("must be above z0 = " + show(c.z0) + ", " + z1.got());
    shape = c;
  } else if (kind == "slab") {
    SlabShape s{f.required("z0").finite(), 0};
    const Node z1 = f.required("z1");
    s.z1 = z1.finite();
    if (!(s.z0 < s.z1)) z1.fail("must be above z0 = " + show(s.z0) + ", " + z1.got());
    shape = s;
  } else {  // lens
    LensShape l;
    l.front = read_lens_surface(f.required("front"));
    l.back = read_lens_surface(f.required("back"));
    l.thickness = f.required("thickness").positive();
    l.semi_diameter = f.required("semi_diameter").positive();
    shape = l;
  }
  f.finish();
  return shape;
}

TriangleMesh read_mesh_file(const Node& n) {
  const std::string given = n.string();
  if (given.empty()) n.fail("must be a mesh file path, got \"\"");
  std::filesystem::path path(given);
  if (path.is_relative()) path = std::filesystem::path(n.doc().base_dir) / path;
  TriangleMesh m;
  try {
    m = read_mesh(path.string());
  } catch (const InvalidInput& e) {
    n.fail(e.what());  // mesh_io's message starts with the path it tried
  }
  const MeshReport r = check_mesh(m);
  // Orientation is not required: the tracer decides inside and outside by containment
  // (scene.hpp), so a closed, manifold, clean mesh bounds a solid whichever way its faces turn.
  if (!(r.faces > 0 && r.closed && r.manifold && r.degenerate_faces == 0 && !r.self_intersecting)) {
    std::ostringstream os;
    os << path.string() << ": does not bound a solid (closed, manifold, no degenerate or "
       << "intersecting faces): " << r;
    // The first edge (by vertex index) that is not shared by exactly two faces, named as the
    // Tracer names it.
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
    for (const auto& f : m.faces)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = f[k], b = f[(k + 1) % 3];
        if (a != b) ++uses[{std::min(a, b), std::max(a, b)}];
      }
    for (const auto& [edge, count] : uses)
      if (count != 2) {
        os << "; edge (" << edge.first << ", " << edge.second << ") is shared by " << count
           << " face(s), not 2";
        break;
      }
    n.fail(os.str());
  }
  return m;
}

TriangleMesh read_generated_mesh(const std::string& kind, const Node& n) {
  Fields f(n);
  TriangleMesh m;
  if (kind == "icosphere") {
    const int k = optional_int(f, "subdivisions", 3, 0, 7);
    m = icosphere(k, f.required("radius").positive());
  } else if (kind == "box") {
    const Vec3d lo = f.required("lo").vec3(), hi = f.required("hi").vec3();
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) n.fail("lo must be below hi on every axis");
    m = box(lo, hi);
  } else if (kind == "cylinder") {
    const double r = f.required("radius").positive(), z0 = f.required("z0").finite();
    const Node z1n = f.required("z1");
    const double z1 = z1n.finite();
    if (!(z0 < z1)) z1n.fail("must be above z0 = " + show(z0) + ", " + z1n.got());
    m = cylinder(r, z0, z1, optional_int(f, "segments", 64, 3, 1 << 16));
  } else if (kind == "bumpy_sphere") {
    const int k = optional_int(f, "subdivisions", 3, 0, 7);
    const double r = f.required("radius").positive();
    const Node an = f.required("amplitude");
    const double a = an.finite();
    if (a < 0 || a > max_bumpy_amplitude_ratio * r)
      an.fail("must be in [0, " + show(max_bumpy_amplitude_ratio) + " · radius], " + an.got());
    const auto seed = f.optional("seed");
    m = bumpy_sphere(k, r, a, seed ? static_cast<unsigned>(seed->integer(0, 0xffffffffLL)) : 1u);
  } else if (kind == "prism") {
    double apex = 60;  // equilateral
    if (const auto an = f.optional("apex_angle_deg")) {
      apex = an->finite();
      if (!(apex > 0 && apex < 180)) an->fail("must be in (0, 180), " + an->got());
    }
    m = prism(apex, f.required("side").positive(), f.required("height").positive());
  } else {  // tumbler
    const double R = f.required("outer_radius").positive();
    const Node rn = f.required("inner_radius");
    const double r = rn.positive();
    if (!(r < R)) rn.fail("must be below outer_radius = " + show(R) + ", " + rn.got());
    const Node hn = f.required("height");
    const double H = hn.positive();
    const Node bn = f.required("base");
    const double b = bn.positive();
    if (!(b < H)) bn.fail("must be below height = " + show(H) + ", " + bn.got());
    m = tumbler(R, r, H, b, optional_int(f, "segments", 64, 3, 1 << 16));
  }
  f.finish();
  return m;
}

std::variant<TriangleMesh, AnalyticSolid> read_shape(const Node& n, const Placement& p) {
  Fields f(n);
  const std::string kind = f.one_of({"sphere", "box", "cylinder", "slab", "lens", "mesh"});
  const Node spec = f.required(kind);
  f.finish();
  if (kind != "mesh") {
    const ShapeParameters shape = read_analytic(kind, spec);
    try {
      return AnalyticSolid(shape, p.transform);
    } catch (const InvalidInput& e) {
      // The parameters were checked above, so what is left is the lens's own geometry or the
      // transform (validated already; this is the fallback).
      spec.fail(e.what());
    }
  }
  TriangleMesh m;
  if (spec.json().is_string()) {
    m = read_mesh_file(spec);
  } else {
    Fields g(spec);
    const std::string gen =
        g.one_of({"file", "icosphere", "box", "cylinder", "bumpy_sphere", "prism", "tumbler"});
    const Node params = g.required(gen);
    g.finish();
    try {
      m = gen == "file" ? read_mesh_file(params) : read_generated_mesh(gen, params);
    } catch (const LocatedError&) {
      throw;
    } catch (const InvalidInput& e) {
      params.fail(e.what());
    }
  }
  place_mesh(m, p);
  return m;
}

// ---- sources ----

struct NamedLine {
  const char* name;
  double um;
};
// Fraunhofer and mercury lines (wavelengths in air, as glass catalogues use them).
constexpr NamedLine named_lines[] = {
    {"d", lambda_d_um}, {"F", lambda_F_um}, {"C", lambda_C_um}, {"e", 0.5460740},
    {"g", 0.4358343},   {"F'", 0.4799914},  {"C'", 0.6438469},
};
// "white": 7 wavelengths evenly over the visible, 0.40 to 0.70 µm.
constexpr double white_um[] = {0.40, 0.45, 0.50, 0.55, 0.60, 0.65, 0.70};

std::string line_names() {
  std::string s;
  for (const NamedLine& l : named_lines) s += (s.empty() ? "\"" : ", \"") + std::string(l.name) + "\"";
  return s;
}

double read_wavelength(const Node& n) {
  if (n.json().is_string()) {
    const std::string s = n.string();
    for (const NamedLine& l : named_lines)
      if (s == l.name) return l.um;
    n.fail("unknown spectral line \"" + s + "\"; known: " + line_names());
  }
  return n.positive();
}

std::vector<double> read_wavelengths(const Node& n) {
  std::vector<double> out;
  if (n.json().is_string() && n.json().get<std::string>() == "white")
    return {std::begin(white_um), std::end(white_um)};
  if (n.json().is_array()) {
    if (n.size() == 0) n.fail("must hold at least one wavelength");
    for (std::size_t i = 0; i < n.size(); ++i) out.push_back(read_wavelength(n.element(i)));
    return out;
  }
  return {read_wavelength(n)};
}

Source read_source(const Node& n, std::size_t index) {
  Fields f(n);
  Source s;
  s.name = "source " + std::to_string(index);
  if (const auto nn = f.optional("name")) s.name = nn->string();
  const std::string kind = f.one_of({"point", "collimated"});
  const Node spec = f.required(kind);
  Fields g(spec);
  if (kind == "point") {
    PointSource p;
    p.position = g.required("position").vec3();
    p.axis = optional_vec3(g, "axis", p.axis, true);
    const auto fd = g.optional("fan_direction");
    if (fd) p.fan_direction = fd->nonzero_vec3();
    if (const auto h = g.optional("half_angle_deg")) {
      p.half_angle_deg = h->finite();
      if (!(p.half_angle_deg >= 0 && p.half_angle_deg < 90)) h->fail("must be in [0, 90), " + h->got());
    }
    p.count = optional_int(g, "count", p.count, 1, 100000);
    if (const auto pat = g.optional("pattern")) {
      const std::string v = pat->string();
      if (v == "fan") p.pattern = PointSource::Pattern::fan;
      else if (v == "cone") p.pattern = PointSource::Pattern::cone;
      else pat->fail("must be \"fan\" or \"cone\", " + pat->got());
    }
    if (p.pattern == PointSource::Pattern::fan) {
      const Vec3d a = normalized(p.axis), d = normalized(p.fan_direction);
      const Vec3d perp = d - dot(d, a) * a;
      if (norm(perp) < 1e-9) {
        if (fd) fd->fail("must not be parallel to axis");
        spec.fail("axis is parallel to the default fan_direction [1, 0, 0]; give fan_direction");
      }
    }
    s.shape = p;
  } else {
    CollimatedBeam b;
    b.center = g.required("center").vec3();
    b.direction = optional_vec3(g, "direction", b.direction, true);
    const auto ac = g.optional("across");
    if (ac) b.across = ac->nonzero_vec3();
    b.width = optional_positive(g, "width", b.width);
    b.count = optional_int(g, "count", b.count, 1, 10000);
    if (const auto pat = g.optional("pattern")) {
      const std::string v = pat->string();
      if (v == "fan") b.pattern = CollimatedBeam::Pattern::fan;
      else if (v == "grid") b.pattern = CollimatedBeam::Pattern::grid;
      else pat->fail("must be \"fan\" or \"grid\", " + pat->got());
    }
    const Vec3d a = normalized(b.direction), d = normalized(b.across);
    if (norm(d - dot(d, a) * a) < 1e-9) {
      if (ac) ac->fail("must not be parallel to direction");
      spec.fail("direction is parallel to the default across [1, 0, 0]; give across");
    }
    s.shape = b;
  }
  g.finish();
  if (const auto w = f.optional("wavelengths_um")) s.wavelengths_um = read_wavelengths(*w);
  f.finish();
  try {
    (void)emit(s);  // whatever core refuses beyond the checks above
  } catch (const InvalidInput& e) {
    spec.fail(e.what());
  }
  return s;
}

// ---- cameras ----

Camera read_camera(const Node& n, std::size_t index) {
  Fields f(n);
  Camera c;
  c.name = "camera " + std::to_string(index);
  if (const auto nn = f.optional("name")) {
    c.name = nn->string();
    if (c.name.empty()) nn->fail("must not be empty");
  }
  c.position = f.required("position").vec3();
  const Node look = f.required("look_at");
  c.look_at = look.vec3();
  if (c.look_at == c.position) look.fail("must differ from position, " + look.got());
  const Vec3d view = normalized(c.look_at - c.position);
  if (const auto u = f.optional("up")) {
    c.up = u->nonzero_vec3();
    if (norm(cross(view, normalized(c.up))) < 1e-9)
      u->fail("must not be parallel to the view direction (look_at - position), " + u->got());
  } else if (norm(cross(view, normalized(c.up))) < 1e-9) {
    look.fail("the view direction is parallel to the default up [0, 0, 1]; give up");
  }
  if (const auto fov = f.optional("fov_deg")) {
    c.fov_deg = fov->finite();
    if (!(c.fov_deg > 0 && c.fov_deg < 180)) fov->fail("must be in (0, 180), " + fov->got());
  }
  if (const auto size = f.optional("size")) {
    if (!size->json().is_array() || size->size() != 2)
      size->fail("must be [width, height] in pixels, " + size->got());
    c.width = static_cast<int>(size->element(0).integer(1, 8192));
    c.height = static_cast<int>(size->element(1).integer(1, 8192));
  }
  f.finish();
  return c;
}

Scene read_document(const Document& doc) {
  const Node root(doc, doc.root, "");
  Fields top(root);
  Scene scene;
  if (const auto d = top.optional("description")) (void)d->string();
  if (const auto u = top.optional("units"))
    if (u->string() != "mm") u->fail("only \"mm\" is supported, " + u->got());

  std::map<std::string, Medium> named;
  if (const auto mats = top.optional("materials")) {
    if (!mats->json().is_object()) mats->fail("must be an object {name: definition}, " + mats->got());
    Fields mf(*mats);
    std::vector<std::string> keys;
    for (const auto& [k, v] : mats->json().items()) keys.push_back(k);
    for (const std::string& k : keys) {
      // Definitions may name the catalogue only, not each other (no order or cycles to explain).
      named.emplace(k, read_material(*mf.optional(k), nullptr, k));
    }
    mf.finish();
  }
  if (const auto a = top.optional("ambient")) scene.ambient = read_material(*a, &named, "ambient");

  struct Used {
    Medium medium;
    std::string who;
  };
  std::vector<Used> media{{scene.ambient, "ambient"}};
  if (const auto objs = top.optional("objects")) {
    if (!objs->json().is_array()) objs->fail("must be an array of objects, " + objs->got());
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < objs->size(); ++i) {
      const Node on = objs->element(i);
      Fields f(on);
      SceneObject o;
      o.name = "object " + std::to_string(i);
      if (const auto nn = f.optional("name")) {
        o.name = nn->string();
        if (o.name.empty()) nn->fail("must not be empty");
        const auto [it, fresh] = names.emplace(o.name, i);
        if (!fresh)
          nn->fail("\"" + o.name + "\" already names objects[" + std::to_string(it->second) + "]");
      }
      o.medium = read_material(f.required("material"), &named, o.name);
      if (const auto pr = f.optional("priority")) o.priority = static_cast<int>(pr->integer(-1000000, 1000000));
      const Placement p = read_transform(f.optional("transform"));
      o.shape = read_shape(f.required("shape"), p);
      f.finish();
      media.push_back({o.medium, "object '" + o.name + "'"});
      scene.objects.push_back(std::move(o));
    }
  }
  if (const auto srcs = top.optional("sources")) {
    if (!srcs->json().is_array()) srcs->fail("must be an array of sources, " + srcs->got());
    for (std::size_t i = 0; i < srcs->size(); ++i) {
      const Node sn = srcs->element(i);
      Source s = read_source(sn, i);
      // Every wavelength must be one every medium of the scene is defined at, or the tracer
      // would refuse the rays one by one.
      for (std::size_t w = 0; w < s.wavelengths_um.size(); ++w)
        for (const Used& u : media)
          if (!u.medium.valid_range().contains(s.wavelengths_um[w])) {
            const auto wit = sn.json().find("wavelengths_um");
            const Node wn = wit == sn.json().end() ? sn  // the default, the d line
                            : wit->is_array() ? Node(doc, *wit, sn.path() + ".wavelengths_um").element(w)
                                              : Node(doc, *wit, sn.path() + ".wavelengths_um");
            std::ostringstream os;
            os << show(s.wavelengths_um[w]) << " µm is outside the valid range "
               << u.medium.valid_range() << " µm of medium '" << u.medium.name() << "' ("
               << u.who << ")";
            wn.fail(os.str());
          }
      scene.sources.push_back(std::move(s));
    }
  }
  if (const auto cams = top.optional("cameras")) {
    if (!cams->json().is_array()) cams->fail("must be an array of cameras, " + cams->got());
    std::map<std::string, std::size_t> names;
    for (std::size_t i = 0; i < cams->size(); ++i) {
      const Node cn = cams->element(i);
      Camera c = read_camera(cn, i);
      const auto [it, fresh] = names.emplace(c.name, i);
      if (!fresh)
        (cn.json().contains("name") ? Node(doc, cn.json().at("name"), cn.path() + ".name") : cn)
            .fail("\"" + c.name + "\" already names cameras[" + std::to_string(it->second) + "]");
      scene.cameras.push_back(std::move(c));
    }
  }
  top.finish();
  return scene;
}

}  // namespace

Scene parse_scene(std::string_view json_text, const std::string& name,
                  const std::string& base_dir) {
  return read_document(parse_document(json_text, name, base_dir));
}

Scene read_scene(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot read: file does not exist or is not readable");
  std::ostringstream text;
  text << in.rdbuf();
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parse_scene(text.str(), path, parent.empty() ? std::string(".") : parent.string());
}

}  // namespace snell
