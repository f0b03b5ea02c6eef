// check_interpolated_quality: inverted simplices once iso-vertices move to interpolated crossings.
#include <tbb/parallel_for.h>

#include <cmath>
#include <random>
#include <sstream>

#include "table/support.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::validate {

namespace {
// Determinant in double with partial pivoting. This is a measurement of interpolated geometry
// (random real positions), not a decision the tables depend on; values are O(1) and a
// determinant of |d| < 1e-12 (far below any sampled simplex's volume scale, ~1e-3 and up) is
// counted as flat.
double det_double(std::vector<std::vector<double>> m) {
  const int n = static_cast<int>(m.size());
  double d = 1;
  for (int k = 0; k < n; ++k) {
    int p = k;
    for (int i = k + 1; i < n; ++i)
      if (std::abs(m[i][k]) > std::abs(m[p][k])) p = i;
    if (m[p][k] == 0) return 0;
    if (p != k) {
      std::swap(m[p], m[k]);
      d = -d;
    }
    d *= m[k][k];
    for (int i = k + 1; i < n; ++i) {
      const double f = m[i][k] / m[k][k];
      for (int j = k; j < n; ++j) m[i][j] -= f * m[k][j];
    }
  }
  return d;
}
constexpr double kFlat = 1e-12;
}  // namespace

TableCheckReport check_interpolated_quality(const LookupTable& declared, int samples,
                                            std::uint64_t seed, double max_fraction) {
  const detail::PositiveView view(declared);
  const LookupTable& table = view.table();
  TableCheckReport rep;
  rep.name = "quality";
  rep.detail = view.note;
  rep.worst_kind = "case";
  rep.counts["simplices"] = 0;
  rep.counts["inverted"] = 0;
  if (table.type != TableType::interval) {
    rep.counts["not_applicable"] = 1;
    return rep;
  }
  const Polytope& p = table.polytope;
  const int D = p.dim, k = D + 1, E = p.edge_count();
  struct R {
    std::uint64_t simplices = 0, inverted = 0;
  };
  std::vector<R> res(table.entries.size());
  tbb::parallel_for(std::size_t{0}, table.entries.size(), [&](std::size_t i) {
    const TableEntry& e = table.entries[i];
    if (e.simplex_dim != D || e.simplex_count() == 0) return;
    const std::uint64_t code = table.code_of(i);
    const auto digits = case_digits(p, table.type, code);
    // Deterministic per entry, whatever the thread count.
    std::mt19937_64 rng(seed * 0x9e3779b97f4a7c15ull + code);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> f(p.vertex_count());
    std::vector<std::vector<double>> pos(2 * E + p.vertex_count(), std::vector<double>(D));
    for (int s = 0; s < samples; ++s) {
      // alpha = 0, beta = 1: digit 0 in (-1, 0), 1 in [0, 1), 2 in [1, 2).
      for (int v = 0; v < p.vertex_count(); ++v) {
        double x = u(rng);
        if (digits[v] == 0 && x == 0.0) x = 0.5;  // keep digit 0 strictly below alpha
        f[v] = digits[v] == 0 ? -x : (digits[v] - 1) + x;
      }
      for (int c = 0; c < 2 * E; ++c) {
        const int a = p.edges[c / 2][0], b = p.edges[c / 2][1];
        const double L = c % 2;
        const double t = f[b] != f[a] ? (L - f[a]) / (f[b] - f[a]) : 0.5;
        for (int j = 0; j < D; ++j) pos[c][j] = p.vertices[a][j] + t * (p.vertices[b][j] - p.vertices[a][j]);
      }
      for (int v = 0; v < p.vertex_count(); ++v)
        for (int j = 0; j < D; ++j) pos[2 * E + v][j] = p.vertices[v][j];
      for (std::size_t q = 0; q < e.simplex_count(); ++q) {
        std::vector<std::vector<double>> m(D, std::vector<double>(D));
        const auto& p0 = pos[e.vertices[q * k]];
        for (int r = 1; r < k; ++r)
          for (int j = 0; j < D; ++j) m[r - 1][j] = pos[e.vertices[q * k + r]][j] - p0[j];
        ++res[i].simplices;
        if (det_double(std::move(m)) <= kFlat) ++res[i].inverted;
      }
    }
  });
  std::uint64_t worst = 0;
  for (std::size_t i = 0; i < res.size(); ++i) {
    rep.counts["simplices"] += res[i].simplices;
    rep.counts["inverted"] += res[i].inverted;
    if (res[i].simplices) ++rep.checked;
    if (res[i].inverted > worst) {
      worst = res[i].inverted;
      rep.worst_index = static_cast<std::int64_t>(table.code_of(i));
      rep.worst = std::to_string(res[i].inverted) + " of " + std::to_string(res[i].simplices) +
                  " sampled simplices inverted or flat";
    }
    if (res[i].inverted) ++rep.counts["entries_with_inverted"];
  }
  rep.fraction = rep.counts["simplices"]
                     ? static_cast<double>(rep.counts["inverted"]) / rep.counts["simplices"]
                     : 0.0;
  rep.passed = rep.fraction <= max_fraction;
  // The verdict is on the fraction, so an entry with an inverted sample fails only when the
  // fraction does: a PASS never comes with a count of failed entries ("PASS, 6559 checked, 843
  // failed" read as a contradiction). The entries are counted either way.
  rep.failures = rep.passed ? 0 : rep.counts["entries_with_inverted"];
  std::ostringstream bound;
  bound << "passes while the inverted fraction is at most " << max_fraction
        << (max_fraction >= 1 ? " (report only)" : "");
  rep.detail = rep.detail.empty() ? bound.str() : rep.detail + "; " + bound.str();
  return rep;
}

}  // namespace tviv::validate
