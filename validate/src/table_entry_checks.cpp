// check_entries: structure, pseudo-manifold, boundary placement and non-degeneracy of entries.
#include <tbb/parallel_for.h>

#include <array>
#include <map>
#include <set>
#include <sstream>

#include "table/support.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::validate {

namespace {

using namespace detail;

enum Counter {
  kSimplices, kBoundaryFaces, kInteriorFaces, kBadCode, kNonManifold, kBadOrientation,
  kStrayBoundary, kDegenerate, kInverted, kVertical, kCounterCount
};
const char* kCounterNames[kCounterCount] = {
    "simplices", "boundary_faces", "interior_faces", "bad_code", "non_manifold",
    "bad_orientation", "stray_boundary", "degenerate", "inverted", "vertical"};
constexpr int kProblemCounters[] = {kBadCode, kNonManifold, kBadOrientation, kStrayBoundary,
                                    kDegenerate, kInverted};

struct EntryResult {
  std::array<std::uint64_t, kCounterCount> n{};
  std::uint64_t upright = 0;  // simplices oriented as the convention wants (not vertical)
  std::string first_problem;
  std::uint64_t problems() const {
    std::uint64_t s = 0;
    for (int c : kProblemCounters) s += n[c];
    return s;
  }
};

void note(EntryResult& r, Counter c, const std::string& what) {
  ++r.n[c];
  if (r.first_problem.empty()) r.first_problem = what;
}

std::string codes_str(const std::vector<IsoVertexCode>& c) {
  std::ostringstream os;
  os << "(";
  for (std::size_t i = 0; i < c.size(); ++i) os << (i ? " " : "") << int(c[i]);
  os << ")";
  return os.str();
}

EntryResult check_one(const TableGeometry& g, std::uint64_t code, const TableEntry& e) {
  EntryResult r;
  const Polytope& p = *g.p;
  const int D = p.dim;
  const int want_dim = g.type == TableType::interval ? D : D - 1;
  const int ncodes = static_cast<int>(g.pos.size());
  if (e.simplex_dim != want_dim && !(e.vertices.empty())) {
    note(r, kBadCode, "simplex dimension " + std::to_string(e.simplex_dim) + ", expected " +
                          std::to_string(want_dim));
    return r;
  }
  const int k = want_dim + 1;
  if (e.vertices.size() % k != 0) {
    note(r, kBadCode, "vertex list length not a multiple of " + std::to_string(k));
    return r;
  }
  const std::size_t ns = e.vertices.size() / k;
  r.n[kSimplices] = ns;
  const std::vector<int> digits = case_digits(p, g.type, code);
  // Codes valid; simplices distinct.
  std::set<std::vector<IsoVertexCode>> seen;
  for (std::size_t s = 0; s < ns; ++s) {
    std::vector<IsoVertexCode> c(e.vertices.begin() + s * k, e.vertices.begin() + (s + 1) * k);
    for (auto x : c)
      if (x >= ncodes) {
        note(r, kBadCode, "iso-vertex code " + std::to_string(int(x)) + " out of range");
        return r;
      }
    sort_with_parity(c);
    if (std::adjacent_find(c.begin(), c.end()) != c.end())
      note(r, kBadCode, "repeated iso-vertex in simplex " + codes_str(c));
    if (!seen.insert(c).second) note(r, kBadCode, "repeated simplex " + codes_str(c));
    // The iso-vertex must exist for these labels: on a bipolar edge (at its level) or at an
    // inside vertex.
    for (auto x : c) {
      bool ok;
      if (g.type == TableType::isosurface) {
        ok = digits[g.support[x][0]] != digits[g.support[x][1]];
      } else if (g.level[x] < 0) {
        ok = digits[g.support[x][0]] == 1;
      } else {
        const int L = g.level[x];  // crossing alpha: one digit 0, one >= 1; beta: one 2, one <= 1
        const int a = digits[g.support[x][0]], b = digits[g.support[x][1]];
        ok = L == 0 ? ((a == 0) != (b == 0)) : ((a == 2) != (b == 2));
      }
      if (!ok) note(r, kBadCode, "iso-vertex " + std::to_string(int(x)) + " not on the surface of these labels");
    }
  }
  if (r.n[kBadCode]) return r;
  // Pseudo-manifold.
  std::map<std::vector<IsoVertexCode>, std::vector<int>> faces;
  for (std::size_t s = 0; s < ns; ++s)
    for (auto& f : faces_of(e, s)) faces[f.codes].push_back(f.sign);
  for (const auto& [f, signs] : faces) {
    if (signs.size() == 1) {
      ++r.n[kBoundaryFaces];
      std::uint64_t m = ~std::uint64_t{0};
      bool all_alpha = g.type == TableType::interval, all_beta = all_alpha;
      for (auto x : f) {
        m &= g.facet_mask[x];
        if (g.type == TableType::interval) {
          all_alpha = all_alpha && g.level[x] == 0;
          all_beta = all_beta && g.level[x] == 1;
        }
      }
      if (m == 0 && !all_alpha && !all_beta)
        note(r, kStrayBoundary, "boundary face " + codes_str(f) +
                                    " neither on a polytope facet nor on an isosurface");
    } else if (signs.size() == 2) {
      ++r.n[kInteriorFaces];
      if (signs[0] == signs[1])
        note(r, kBadOrientation, "face " + codes_str(f) + " shared with equal induced orientation");
    } else {
      note(r, kNonManifold, "face " + codes_str(f) + " shared by " + std::to_string(signs.size()) +
                                " simplices");
    }
  }
  // Geometry at midpoint positions.
  std::vector<const std::vector<int>*> pts(k);
  for (std::size_t s = 0; s < ns; ++s) {
    for (int i = 0; i < k; ++i) pts[i] = &g.pos[e.vertices[s * k + i]];
    std::vector<IsoVertexCode> c(e.vertices.begin() + s * k, e.vertices.begin() + (s + 1) * k);
    if (g.type == TableType::interval) {
      const long long d = simplex_det(pts);
      if (d > 0) ++r.upright;
      if (d < 0) {
        note(r, kInverted, "simplex " + codes_str(c) + " has negative determinant " + std::to_string(d));
      } else if (d == 0) {
        Matrix m;
        for (int i = 1; i < k; ++i) {
          std::vector<long long> row;
          for (int j = 0; j <= D; ++j)
            row.push_back(g.lifted[c[i]][j] - g.lifted[c[0]][j]);
          m.push_back(row);
        }
        if (rank_exact(m) == D) ++r.n[kVertical];
        else note(r, kDegenerate, "simplex " + codes_str(c) + " degenerate even lifted to P x [0,1]");
      }
    } else {
      Matrix m;
      for (int i = 1; i < k; ++i) {
        std::vector<long long> row;
        for (int j = 0; j < D; ++j) row.push_back((*pts[i])[j] - (*pts[0])[j]);
        m.push_back(row);
      }
      if (rank_exact(m) < D - 1) {
        note(r, kDegenerate, "simplex " + codes_str(c) + " degenerate at midpoints");
        continue;
      }
      if (D == 1) continue;  // points: no orientation
      // Orientation: positive vertices on the non-negative side, at least one strictly.
      bool strictly = false, wrong = false;
      for (int v = 0; v < p.vertex_count(); ++v) {
        if (!digits[v]) continue;
        Matrix mm = m;
        std::vector<long long> row;
        for (int j = 0; j < D; ++j) row.push_back(p.vertices[v][j] - (*pts[0])[j]);
        mm.push_back(row);
        const long long d = det_exact(mm);
        if (d > 0) strictly = true;
        if (d < 0) wrong = true;
      }
      if (wrong || !strictly)
        note(r, kInverted, "isosurface simplex " + codes_str(c) + " does not face the + side");
      else
        ++r.upright;
    }
  }
  return r;
}

}  // namespace

TableCheckReport check_entries(const LookupTable& declared) {
  const detail::PositiveView view(declared);
  const LookupTable& table = view.table();
  detail::TableGeometry g(table.polytope, table.type);
  std::vector<EntryResult> results(table.entries.size());
  tbb::parallel_for(std::size_t{0}, table.entries.size(), [&](std::size_t i) {
    results[i] = check_one(g, table.code_of(i), table.entries[i]);
  });
  TableCheckReport rep;
  rep.name = "entries";
  rep.worst_kind = "case";
  rep.checked = table.entries.size();
  for (int c = 0; c < kCounterCount; ++c) rep.counts[kCounterNames[c]] = 0;
  std::uint64_t worst_problems = 0, upright = 0;
  for (std::size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    upright += r.upright;
    for (int c = 0; c < kCounterCount; ++c) rep.counts[kCounterNames[c]] += r.n[c];
    const std::uint64_t pr = r.problems();
    if (pr) {
      ++rep.failures;
      if (pr > worst_problems) {
        worst_problems = pr;
        rep.worst_index = static_cast<std::int64_t>(table.code_of(i));
        rep.worst = r.first_problem + " (" + std::to_string(pr) + " problems)";
      }
    }
  }
  rep.passed = rep.failures == 0;
  rep.detail = view.note;
  // Inverted simplices as the only problem, and none the right way up: a table oriented the
  // other way throughout, which is a convention, not damage. Said so (it still fails: the table
  // does not orient as it declares).
  std::uint64_t other_problems = 0;
  for (int c : kProblemCounters)
    if (c != kInverted) other_problems += rep.counts[kCounterNames[c]];
  if (!rep.passed && upright == 0 && other_problems == 0 && rep.counts["inverted"] > 0)
    rep.detail = std::string("every simplex is reversed: the table is consistently oriented the ") +
                 "other way (negative), not broken; its file declares " +
                 (declared.orientation == TableOrientation::undeclared
                      ? "no orientation (declare isoPolyOrientation NegativeOrient to check it as such)"
                      : std::string(to_string(declared.orientation)));
  return rep;
}

}  // namespace tviv::validate
