// Möller–Trumbore and watertight ray–triangle tests in a small BVH; triangle_methods.hpp cites
// the papers and says what is and is not exact here.
#include "triangle_methods.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <type_traits>
#include <vector>

namespace snell::bench {
namespace {

template <class R>
struct V3 {
  R x, y, z;
  R operator[](int i) const { return i == 0 ? x : i == 1 ? y : z; }
};
template <class R> V3<R> sub(const V3<R>& a, const V3<R>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class R> V3<R> cross(const V3<R>& a, const V3<R>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <class R> R dot(const V3<R>& a, const V3<R>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class R> V3<R> to(const Vec3d& v) { return {R(v.x), R(v.y), R(v.z)}; }

// ---- Möller & Trumbore 1997, non-culling branch ----
template <class R>
struct MtRay {
  V3<R> o, d;
};
template <class R>
MtRay<R> mt_setup(const Vec3d& o, const Vec3d& d) { return {to<R>(o), to<R>(d)}; }

template <class R>
bool mt_test(const MtRay<R>& r, const V3<R>& v0, const V3<R>& v1, const V3<R>& v2, R& t) {
  constexpr R kEpsilon = R(0.000001);  // the paper's EPSILON
  const V3<R> e1 = sub(v1, v0), e2 = sub(v2, v0);
  const V3<R> p = cross(r.d, e2);
  const R det = dot(e1, p);
  if (det > -kEpsilon && det < kEpsilon) return false;
  const R inv = R(1) / det;
  const V3<R> s = sub(r.o, v0);
  const R u = dot(s, p) * inv;
  if (u < R(0) || u > R(1)) return false;
  const V3<R> q = cross(s, e1);
  const R v = dot(r.d, q) * inv;
  if (v < R(0) || u + v > R(1)) return false;
  t = dot(e2, q) * inv;
  return t > R(0);
}

// ---- Woop, Benthin & Wald 2013 ----
template <class R>
struct WtRay {
  V3<R> o;
  int kx, ky, kz;
  R sx, sy, sz;
};
template <class R>
WtRay<R> wt_setup(const Vec3d& od, const Vec3d& dd) {
  const V3<R> o = to<R>(od), d = to<R>(dd);
  WtRay<R> r{o, 0, 0, 0, 0, 0, 0};
  const R ax = std::fabs(d.x), ay = std::fabs(d.y), az = std::fabs(d.z);
  r.kz = ax > ay ? (ax > az ? 0 : 2) : (ay > az ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  if (d[r.kz] < R(0)) std::swap(r.kx, r.ky);  // keep the winding
  r.sx = d[r.kx] / d[r.kz];
  r.sy = d[r.ky] / d[r.kz];
  r.sz = R(1) / d[r.kz];
  return r;
}

template <class R>
bool wt_test(const WtRay<R>& r, const V3<R>& v0, const V3<R>& v1, const V3<R>& v2, R& t) {
  const V3<R> A = sub(v0, r.o), B = sub(v1, r.o), C = sub(v2, r.o);
  const R Ax = A[r.kx] - r.sx * A[r.kz], Ay = A[r.ky] - r.sy * A[r.kz];
  const R Bx = B[r.kx] - r.sx * B[r.kz], By = B[r.ky] - r.sy * B[r.kz];
  const R Cx = C[r.kx] - r.sx * C[r.kz], Cy = C[r.ky] - r.sy * C[r.kz];
  R U = Cx * By - Cy * Bx, V = Ax * Cy - Ay * Cx, W = Bx * Ay - By * Ax;
  if constexpr (std::is_same_v<R, float>) {
    if (U == 0.0f || V == 0.0f || W == 0.0f) {  // the paper's fallback to double
      U = float(double(Cx) * double(By) - double(Cy) * double(Bx));
      V = float(double(Ax) * double(Cy) - double(Ay) * double(Cx));
      W = float(double(Bx) * double(Ay) - double(By) * double(Ax));
    }
  }
  if ((U < R(0) || V < R(0) || W < R(0)) && (U > R(0) || V > R(0) || W > R(0))) return false;
  const R det = U + V + W;
  if (det == R(0)) return false;
  const R Az = r.sz * A[r.kz], Bz = r.sz * B[r.kz], Cz = r.sz * C[r.kz];
  const R T = U * Az + V * Bz + W * Cz;
  if (det < R(0) ? T >= R(0) : T <= R(0)) return false;  // t in (0, inf)
  t = T / det;
  return true;
}

// ---- a small BVH over the triangles as the method's type holds them ----

constexpr double kGamma3 = 3 * 0x1p-53 / (1 - 3 * 0x1p-53);

template <class R, class RayT, RayT (*Setup)(const Vec3d&, const Vec3d&),
          bool (*Test)(const RayT&, const V3<R>&, const V3<R>&, const V3<R>&, R&)>
class TriangleEngine final : public Engine {
 public:
  explicit TriangleEngine(std::string name) : name_(std::move(name)) {}
  std::string name() const override { return name_; }

  void build(const TriangleMesh& mesh) override {
    const std::size_t n = mesh.faces.size();
    std::vector<std::array<V3<R>, 3>> tri(n);
    std::vector<std::array<double, 3>> centre(n);
    for (std::size_t f = 0; f < n; ++f) {
      for (int k = 0; k < 3; ++k) tri[f][k] = to<R>(mesh.vertices[mesh.faces[f][k]]);
      for (int i = 0; i < 3; ++i)
        centre[f][i] = (double(tri[f][0][i]) + double(tri[f][1][i]) + double(tri[f][2][i])) / 3;
    }
    std::vector<std::uint32_t> order(n);
    std::iota(order.begin(), order.end(), 0u);
    nodes_.clear();
    nodes_.reserve(2 * n / kLeaf + 2);
    nodes_.emplace_back();
    build_node(tri, centre, order, 0, 0, n);
    tris_.resize(n);
    faces_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      tris_[i] = tri[order[i]];
      faces_[i] = order[i];
    }
  }

  std::optional<Hit> first_hit(const Vec3d& o, const Vec3d& d) const override {
    const RayT r = Setup(o, d);
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t face = 0;
    bool found = false;
    traverse(o, d, best, [&](std::uint32_t i, double& bound) {
      R t;
      if (Test(r, tris_[i][0], tris_[i][1], tris_[i][2], t) && double(t) < bound) {
        bound = double(t);
        face = faces_[i];
        found = true;
      }
    });
    if (!found) return std::nullopt;
    return Hit{face, best};
  }

  int count_crossings(const Vec3d& o, const Vec3d& d) const override {
    const RayT r = Setup(o, d);
    double bound = std::numeric_limits<double>::infinity();
    int count = 0;
    traverse(o, d, bound, [&](std::uint32_t i, double&) {
      R t;
      count += Test(r, tris_[i][0], tris_[i][1], tris_[i][2], t);  // each face is visited once
    });
    return count;
  }

  std::size_t bytes() const override {
    return nodes_.size() * sizeof(Node) + tris_.size() * (sizeof(tris_[0]) + sizeof(faces_[0]));
  }
  std::string bytes_note() const override { return "nodes + triangle copies + face order"; }

 private:
  static constexpr std::size_t kLeaf = 4;
  struct Node {
    double lo[3], hi[3];
    std::uint32_t first, count;  // leaf: triangles [first, first + count); interior: count 0,
                                 // children first and first + 1
    std::uint32_t axis;          // interior: the split axis (the left child holds the lower half)
  };

  // Writes the subtree over order[b, e) into nodes_[at]; an interior node's children are the
  // two adjacent nodes allocated for them.
  void build_node(const std::vector<std::array<V3<R>, 3>>& tri,
                  const std::vector<std::array<double, 3>>& centre,
                  std::vector<std::uint32_t>& order, std::uint32_t at, std::size_t b, std::size_t e) {
    Node box{};
    double clo[3], chi[3];
    for (int i = 0; i < 3; ++i) {
      box.lo[i] = clo[i] = std::numeric_limits<double>::infinity();
      box.hi[i] = chi[i] = -std::numeric_limits<double>::infinity();
    }
    for (std::size_t k = b; k < e; ++k)
      for (int i = 0; i < 3; ++i) {
        for (int v = 0; v < 3; ++v) {
          box.lo[i] = std::min(box.lo[i], double(tri[order[k]][v][i]));
          box.hi[i] = std::max(box.hi[i], double(tri[order[k]][v][i]));
        }
        clo[i] = std::min(clo[i], centre[order[k]][i]);
        chi[i] = std::max(chi[i], centre[order[k]][i]);
      }
    if (e - b <= kLeaf) {
      box.first = static_cast<std::uint32_t>(b);
      box.count = static_cast<std::uint32_t>(e - b);
      nodes_[at] = box;
      return;
    }
    int axis = 0;
    for (int i = 1; i < 3; ++i)
      if (chi[i] - clo[i] > chi[axis] - clo[axis]) axis = i;
    const std::size_t mid = (b + e) / 2;
    std::nth_element(order.begin() + b, order.begin() + mid, order.begin() + e,
                     [&](std::uint32_t x, std::uint32_t y) { return centre[x][axis] < centre[y][axis]; });
    const auto left = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    nodes_.emplace_back();
    box.first = left;
    box.count = 0;
    box.axis = static_cast<std::uint32_t>(axis);
    nodes_[at] = box;
    build_node(tri, centre, order, left, b, mid);
    build_node(tri, centre, order, left + 1, mid, e);
  }

  template <class Visit>
  void traverse(const Vec3d& od, const Vec3d& dd, double& bound, Visit&& visit) const {
    // The ray as the method holds it, exactly, in double.
    const V3<R> oR = to<R>(od), dR = to<R>(dd);
    const double o[3] = {double(oR.x), double(oR.y), double(oR.z)};
    const double inv[3] = {1.0 / double(dR.x), 1.0 / double(dR.y), 1.0 / double(dR.z)};
    std::uint32_t stack[64];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = nodes_[stack[--top]];
      double t0 = 0, t1 = bound;
      bool hit = true;
      for (int i = 0; i < 3 && hit; ++i) {
        double a = (n.lo[i] - o[i]) * inv[i], b = (n.hi[i] - o[i]) * inv[i];
        if (a > b) std::swap(a, b);
        if (std::isnan(a) || std::isnan(b)) continue;  // o on the slab's plane, d_i = 0: inside
        b *= 1 + 2 * kGamma3;
        t0 = std::max(t0, a);
        t1 = std::min(t1, b);
        hit = t0 <= t1;
      }
      if (!hit) continue;
      if (n.count > 0) {
        for (std::uint32_t k = n.first; k < n.first + n.count; ++k) visit(k, bound);
      } else {
        // Nearer child first (popped first), so that the bound shrinks early in first_hit.
        const bool forward = inv[n.axis] >= 0;
        stack[top++] = forward ? n.first + 1 : n.first;
        stack[top++] = forward ? n.first : n.first + 1;
      }
    }
  }

  std::string name_;
  std::vector<Node> nodes_;
  std::vector<std::array<V3<R>, 3>> tris_;
  std::vector<std::uint32_t> faces_;
};

}  // namespace

std::unique_ptr<Engine> make_moller_trumbore_engine(bool float32) {
  if (float32)
    return std::make_unique<TriangleEngine<float, MtRay<float>, mt_setup<float>, mt_test<float>>>(
        "Möller–Trumbore float");
  return std::make_unique<TriangleEngine<double, MtRay<double>, mt_setup<double>, mt_test<double>>>(
      "Möller–Trumbore double");
}

std::unique_ptr<Engine> make_watertight_engine(bool float32) {
  if (float32)
    return std::make_unique<TriangleEngine<float, WtRay<float>, wt_setup<float>, wt_test<float>>>(
        "watertight float");
  return std::make_unique<TriangleEngine<double, WtRay<double>, wt_setup<double>, wt_test<double>>>(
      "watertight double");
}

}  // namespace snell::bench
