// Every 3-face used twice with opposite orientation, or once on a boundary (consistency.hpp).
#include <sstream>

#include "tviv/validate/consistency.hpp"

namespace tviv {

namespace {
std::string facet_text(const SimplexMesh4& m, const FacetRecord& f) {
  std::ostringstream os;
  os << "facet (";
  for (int i = 0; i < 4; ++i) {
    const VertexKey& k = m.keys[f.v[i]];
    os << (i ? ", " : "") << f.v[i] << ":";
    if (k.is_node()) os << "node " << k.a;
    else os << "edge " << k.a << "-" << k.b << (k.level ? " beta" : " alpha");
  }
  os << ") of simplex " << f.simplex;
  return os.str();
}
}  // namespace

FacetCounts& FacetCounts::operator+=(const FacetCounts& b) {
  facets += b.facets;
  interior += b.interior;
  on_alpha += b.on_alpha;
  on_beta += b.on_beta;
  on_grid += b.on_grid;
  on_time_start += b.on_time_start;
  on_time_end += b.on_time_end;
  unmatched += b.unmatched;
  overshared += b.overshared;
  same_orientation += b.same_orientation;
  return *this;
}

bool count_boundary_facet(FacetCounts& n, std::uint32_t kinds) {
  n.on_alpha += (kinds & kOnAlpha) != 0;
  n.on_beta += (kinds & kOnBeta) != 0;
  n.on_grid += (kinds & kOnGrid) != 0;
  n.on_time_start += (kinds & kOnTimeStart) != 0;
  n.on_time_end += (kinds & kOnTimeEnd) != 0;
  if (kinds) return true;
  ++n.unmatched;
  return false;
}

std::string facet_detail(const FacetCounts& n) {
  std::ostringstream d;
  d << n.facets << " facets: " << n.interior << " interior, boundary alpha " << n.on_alpha
    << ", beta " << n.on_beta << ", grid " << n.on_grid << ", t1 " << n.on_time_start << ", t2 "
    << n.on_time_end << "; cracks " << n.unmatched << ", overshared " << n.overshared
    << ", same-orientation pairs " << n.same_orientation;
  return d.str();
}

ConsistencyCheck check_facets(const SimplexMesh4& mesh, const BoundaryClassifier& classifier,
                              FacetCounts* counts_out) {
  return check_facets_deferring(mesh, classifier, {}, {}, counts_out);
}

ConsistencyCheck check_facets_deferring(const SimplexMesh4& mesh,
                                        const BoundaryClassifier& classifier,
                                        const FacetDeferral& defer,
                                        const DeferredFacetSink& deferred,
                                        FacetCounts* counts_out) {
  ConsistencyCheck c;
  c.name = "facets";
  c.worst_kind = "simplex";
  FacetCounts n;
  const auto facets = sorted_facets(mesh);
  // The worst offender: an overshared facet before a crack before an orientation mismatch, the
  // first in simplex order within each kind.
  int worst_rank = 0;
  auto offend = [&](int rank, const FacetRecord& f, const std::string& what) {
    ++c.failures;
    if (rank > worst_rank || (rank == worst_rank && static_cast<std::int64_t>(f.simplex) < c.worst_index)) {
      worst_rank = rank;
      c.worst = what + ": " + facet_text(mesh, f);
      c.worst_index = f.simplex;
      c.worst_cell = f.simplex < mesh.simplex_cell.size()
                         ? static_cast<std::int64_t>(mesh.simplex_cell[f.simplex])
                         : -1;
    }
  };
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].v == facets[i].v) ++j;
    if (defer && defer(facets[i])) {  // judged elsewhere, with its uses in other meshes
      for (std::size_t u = i; u < j; ++u) deferred(facets[u]);
      i = j;
      continue;
    }
    ++n.facets;
    const std::size_t uses = j - i;
    if (uses > 2) {
      ++n.overshared;
      offend(3, facets[i], "used by " + std::to_string(uses) + " simplices");
    } else if (uses == 2) {
      ++n.interior;
      if (facets[i].sign == facets[i + 1].sign) {
        ++n.same_orientation;
        offend(1, facets[i], "shared with the same orientation");
      }
    } else {
      std::array<VertexKey, 4> keys;
      std::array<double, 4> values;
      for (int v = 0; v < 4; ++v) {
        keys[v] = mesh.keys[facets[i].v[v]];
        values[v] = mesh.values[facets[i].v[v]];
      }
      const std::uint32_t kinds = classifier.facet_kinds(keys, values);
      if (!count_boundary_facet(n, kinds)) {
        offend(2, facets[i], "used once but on no boundary (a crack)");
      }
    }
    i = j;
  }
  c.checked = n.facets;
  c.passed = c.failures == 0;
  c.detail = facet_detail(n);
  if (counts_out) *counts_out = n;
  return c;
}

}  // namespace tviv
