// snell's BVH as one more engine of intersect_bench (contract: intersect_baselines.hpp).
#include "intersect_baselines.hpp"

#include <snell/core/bvh.hpp>

#include <memory>
#include <optional>
#include <vector>

namespace snell::bench {
namespace {

class SnellEngine final : public Engine {
 public:
  std::string name() const override { return "snell"; }
  void build(const TriangleMesh& mesh) override { bvh_.emplace(mesh); }
  std::optional<Hit> first_hit(const Vec3d& o, const Vec3d& d) const override {
    const auto h = bvh_->first_hit({o, d});
    if (!h) return std::nullopt;
    return Hit{h->face, h->t};
  }
  std::size_t count_first_hits(std::span<const Ray> rays) const override {
    std::vector<snell::Ray> queries;
    queries.reserve(rays.size());
    for (const Ray& r : rays) queries.push_back({r.o, r.d});
    std::vector<std::optional<snell::Hit>> hits(rays.size());
    bvh_->first_hits(queries, hits);
    std::size_t n = 0;
    for (const auto& h : hits) n += h.has_value();
    return n;
  }
  int count_crossings(const Vec3d& o, const Vec3d& d) const override {
    return static_cast<int>(bvh_->all_crossings({o, d}).size());  // each face at most once
  }
  std::size_t bytes() const override { return bvh_->memory_bytes(); }
  std::string bytes_note() const override {
    return "measured: nodes + leaf face copies + the mesh's vertex and face arrays (capacities)";
  }

 private:
  std::optional<snell::Bvh> bvh_;
};

}  // namespace

std::unique_ptr<Engine> make_snell_engine() { return std::make_unique<SnellEngine>(); }

}  // namespace snell::bench
