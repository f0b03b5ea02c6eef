// check_volumes: the entry's total signed volume against two independent hull volumes, computed
// with CGAL's dD Delaunay triangulation (not the placing triangulation the table is built with).
#include <CGAL/Delaunay_triangulation.h>
#include <CGAL/Epick_d.h>
#include <tbb/parallel_for.h>

#include "table/support.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::validate {

long long hull_volume_times_factorial(int dim, const std::vector<std::vector<int>>& points) {
  using K = CGAL::Epick_d<CGAL::Dynamic_dimension_tag>;
  using DT = CGAL::Delaunay_triangulation<K>;
  if (static_cast<int>(points.size()) <= dim) return 0;
  DT dt(dim);
  std::vector<K::Point_d> pts;
  for (const auto& p : points) pts.emplace_back(dim, p.begin(), p.end());
  dt.insert(pts.begin(), pts.end());
  if (dt.current_dimension() < dim) return 0;
  long long total = 0;
  for (auto c = dt.finite_full_cells_begin(); c != dt.finite_full_cells_end(); ++c) {
    detail::Matrix m(dim, std::vector<long long>(dim));
    const auto& p0 = c->vertex(0)->point();
    for (int i = 1; i <= dim; ++i) {
      const auto& pi = c->vertex(i)->point();
      // Coordinates are small integers stored exactly in double.
      for (int j = 0; j < dim; ++j) m[i - 1][j] = static_cast<long long>(pi[j] - p0[j]);
    }
    const long long d = detail::det_exact(std::move(m));
    total += d < 0 ? -d : d;
  }
  return total;
}

namespace {
// Points of R_L: vertices with digit >= level + 1 and midpoints of edges crossing level L.
std::vector<std::vector<int>> region_points(const Polytope& p, const std::vector<int>& digits,
                                            int level) {
  std::vector<std::vector<int>> pts;
  auto above = [&](int v) { return digits[v] > level; };
  for (int v = 0; v < p.vertex_count(); ++v)
    if (above(v)) pts.push_back(p.vertices[v]);
  for (const auto& e : p.edges)
    if (above(e[0]) != above(e[1])) {
      std::vector<int> m(p.dim);
      for (int j = 0; j < p.dim; ++j) m[j] = p.vertices[e[0]][j] + (p.vertices[e[1]][j] - p.vertices[e[0]][j]) / 2;
      pts.push_back(std::move(m));
    }
  return pts;
}
}  // namespace

TableCheckReport check_volumes(const LookupTable& declared) {
  const detail::PositiveView view(declared);
  const LookupTable& table = view.table();
  TableCheckReport rep;
  rep.name = "volume";
  rep.detail = view.note;
  rep.worst_kind = "case";
  rep.counts["volume_mismatch"] = 0;
  if (table.type != TableType::interval) {
    rep.counts["not_applicable"] = 1;
    return rep;
  }
  const Polytope& p = table.polytope;
  detail::TableGeometry g(p, table.type);
  const int D = p.dim, k = D + 1;
  struct R {
    long long table = 0, independent = 0;
  };
  std::vector<R> res(table.entries.size());
  tbb::parallel_for(std::size_t{0}, table.entries.size(), [&](std::size_t i) {
    const TableEntry& e = table.entries[i];
    const auto digits = case_digits(p, table.type, table.code_of(i));
    long long sum = 0;
    std::vector<const std::vector<int>*> pts(k);
    if (e.simplex_dim == D)
      for (std::size_t s = 0; s < e.simplex_count(); ++s) {
        bool ok = true;
        for (int j = 0; j < k; ++j) {
          const auto c = e.vertices[s * k + j];
          if (c >= g.pos.size()) ok = false;
          else pts[j] = &g.pos[c];
        }
        if (ok) sum += detail::simplex_det(pts);
      }
    res[i].table = sum;
    res[i].independent = hull_volume_times_factorial(D, region_points(p, digits, 0)) -
                         hull_volume_times_factorial(D, region_points(p, digits, 1));
  });
  rep.checked = res.size();
  long long worst = 0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    const long long diff = res[i].table - res[i].independent;
    if (diff != 0) {
      ++rep.failures;
      ++rep.counts["volume_mismatch"];
      const long long a = diff < 0 ? -diff : diff;
      if (a > worst) {
        worst = a;
        rep.worst_index = static_cast<std::int64_t>(table.code_of(i));
        rep.worst = "volume " + detail::scaled_volume_text(res[i].table, D) + " from the entry, " +
                    detail::scaled_volume_text(res[i].independent, D) + " from the hulls";
      }
    }
  }
  rep.passed = rep.failures == 0;
  return rep;
}

}  // namespace tviv::validate
