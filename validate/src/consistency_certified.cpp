// The facet certificate on a whole volume (consistency.hpp): the volume's step pairs handed to
// the certificate one by one, as StreamingConsistency hands it the extraction's pieces.
#include <algorithm>
#include <stdexcept>

#include "facet_certificate.hpp"
#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {

// Why the certificate cannot read this volume ("" if it can): each pair must be one run of
// simplices, the runs in step order, so that a pair's simplex i is the volume's first + i.
std::string not_pair_ordered(const SimplexMesh4& m, const VolumeContext& ctx, std::uint64_t cells) {
  if (m.keys.size() != m.points.size() || m.values.size() != m.points.size())
    return "the volume carries no vertex keys or values";
  if (m.simplex_cell.size() != m.simplices.size()) return "the volume carries no simplex cells";
  std::uint64_t step = ctx.first_step;
  for (const std::uint64_t c : m.simplex_cell) {
    const std::uint64_t s = c / cells;
    if (s < step || s + 1 > ctx.last_step) return "its simplices are not listed pair by pair in step order";
    step = s;
  }
  return "";
}

}  // namespace

ConsistencyCheck check_facets_certified(const SimplexMesh4& mesh, const VolumeContext& ctx,
                                        const BoundaryClassifier& classifier,
                                        const IntervalTable& table, const TimeSeries& series,
                                        FacetCounts* counts) {
  const std::uint64_t cells = static_cast<std::uint64_t>(cell_count(*ctx.grid));
  const std::uint64_t nodes = static_cast<std::uint64_t>(node_count(*ctx.grid));
  if (const std::string why = not_pair_ordered(mesh, ctx, cells); !why.empty()) {
    ConsistencyCheck c = check_facets(mesh, classifier, counts);
    c.detail += " (per-facet form: " + why + ")";
    return c;
  }
  auto on_step = [&](const VertexKey& key, std::uint64_t s) {
    const std::uint64_t lo = s * nodes, hi = lo + nodes;
    return key.a >= lo && key.a < hi && key.b >= lo && key.b < hi;
  };
  detail::FacetCertificate certificate(ctx, classifier, table);
  constexpr std::uint32_t kNone = ~std::uint32_t{0};
  std::vector<std::uint32_t> local_of(mesh.points.size(), kNone);  // reset after each pair
  std::vector<std::uint32_t> carried;  // the previous pair's points on this pair's first step
  std::vector<double> v0 = series.values(ctx.first_step), v1;
  std::size_t begin = 0;
  for (std::size_t k = ctx.first_step; k < ctx.last_step; ++k) {
    std::size_t end = begin;
    while (end < mesh.simplices.size() && mesh.simplex_cell[end] / cells == k) ++end;
    // The pair's points: the ones its simplices use and the carried ones, in global order
    // (local order = global order, carried points first as in a streamed pair).
    std::vector<std::uint32_t> ids = carried;
    for (std::size_t s = begin; s < end; ++s) ids.insert(ids.end(), mesh.simplices[s].begin(), mesh.simplices[s].end());
    std::sort(ids.begin(), ids.end());
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    SimplexMesh4 local;
    local.points.reserve(ids.size());
    for (std::size_t i = 0; i < ids.size(); ++i) {
      local_of[ids[i]] = static_cast<std::uint32_t>(i);
      local.points.push_back(mesh.points[ids[i]]);
      local.keys.push_back(mesh.keys[ids[i]]);
      local.values.push_back(mesh.values[ids[i]]);
    }
    local.simplices.reserve(end - begin);
    for (std::size_t s = begin; s < end; ++s) {
      std::array<std::uint32_t, 5> l;
      for (int q = 0; q < 5; ++q) l[q] = local_of[mesh.simplices[s][q]];
      local.simplices.push_back(l);
    }
    local.simplex_cell.assign(mesh.simplex_cell.begin() + static_cast<std::ptrdiff_t>(begin),
                              mesh.simplex_cell.begin() + static_cast<std::ptrdiff_t>(end));
    v1 = series.values(k + 1);
    certificate.add(k, local, begin, v0, v1);
    carried.clear();
    for (const std::uint32_t g : ids) {
      local_of[g] = kNone;
      if (on_step(mesh.keys[g], k + 1)) carried.push_back(g);
    }
    v0 = std::move(v1);
    begin = end;
  }
  FacetCounts n;
  ConsistencyCheck c = certificate.finish(n);
  if (counts) *counts = n;
  return c;
}

}  // namespace tviv
