// compare_tables: two tables agree entry by entry in measure and boundary (not triangulation).
#include <tbb/parallel_for.h>

#include <map>
#include <set>
#include <sstream>

#include "table/support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::validate {

namespace {
using namespace detail;

struct Features {
  long long volume = 0;                                // interval: D! x signed (or abs) volume
  std::map<int, std::vector<long long>> vector_area;   // group -> summed normal
  std::set<int> vertices;                              // iso-vertex codes used
};

// Normal n of the (D-1)-simplex q0..q_{D-1} in R^D: n . y = det(q1 - q0, ..., y).
std::vector<long long> normal_of(const std::vector<const std::vector<int>*>& q, int D) {
  std::vector<long long> n(D);
  for (int j = 0; j < D; ++j) {
    Matrix m;
    for (std::size_t i = 1; i < q.size(); ++i) {
      std::vector<long long> r;
      for (int c = 0; c < D; ++c) r.push_back((*q[i])[c] - (*q[0])[c]);
      m.push_back(r);
    }
    std::vector<long long> y(D, 0);
    y[j] = 1;
    m.push_back(y);
    n[j] = det_exact(std::move(m));
  }
  return n;
}

void add(std::vector<long long>& acc, const std::vector<long long>& n, int sign, bool abs_mode) {
  if (acc.empty()) acc.assign(n.size(), 0);
  for (std::size_t j = 0; j < n.size(); ++j) {
    const long long x = sign * n[j];
    acc[j] += abs_mode ? (x < 0 ? -x : x) : x;
  }
}

Features features(const TableGeometry& g, const TableEntry& e, bool abs_mode) {
  Features f;
  const int D = g.p->dim;
  const int k = e.simplex_dim + 1;
  for (auto c : e.vertices) f.vertices.insert(c);
  std::vector<const std::vector<int>*> pts(k);
  if (g.type == TableType::interval) {
    std::map<std::vector<IsoVertexCode>, std::pair<int, int>> faces;  // count, sign
    for (std::size_t s = 0; s < e.simplex_count(); ++s) {
      for (int i = 0; i < k; ++i) pts[i] = &g.pos[e.vertices[s * k + i]];
      const long long d = simplex_det(pts);
      f.volume += abs_mode ? (d < 0 ? -d : d) : d;
      for (auto& face : faces_of(e, s)) {
        auto& slot = faces[face.codes];
        ++slot.first;
        slot.second = face.sign;
      }
    }
    for (const auto& [codes, cs] : faces) {
      if (cs.first != 1) continue;  // interior
      std::uint64_t m = ~std::uint64_t{0};
      bool alpha = true, beta = true;
      for (auto c : codes) {
        m &= g.facet_mask[c];
        alpha = alpha && g.level[c] == 0;
        beta = beta && g.level[c] == 1;
      }
      int group = -3;  // stray
      if (m) group = __builtin_ctzll(m);
      else if (alpha) group = -1;
      else if (beta) group = -2;
      std::vector<const std::vector<int>*> q;
      for (auto c : codes) q.push_back(&g.pos[c]);
      add(f.vector_area[group], normal_of(q, D), cs.second, abs_mode);
    }
  } else {
    for (std::size_t s = 0; s < e.simplex_count(); ++s) {
      for (int i = 0; i < k; ++i) pts[i] = &g.pos[e.vertices[s * k + i]];
      add(f.vector_area[0], normal_of(pts, D), 1, abs_mode);
    }
  }
  // Groups whose vector area is zero carry no information (and a table may omit them).
  for (auto it = f.vector_area.begin(); it != f.vector_area.end();) {
    bool zero = true;
    for (auto x : it->second) zero = zero && x == 0;
    it = zero ? f.vector_area.erase(it) : std::next(it);
  }
  return f;
}

// Compares entry by entry as the tables are oriented (abs_mode: orientation-free).
TableCheckReport compare_as_oriented(const LookupTable& a, const LookupTable& b, bool abs_mode);

// Positive, negative or unoriented: an undeclared table follows tviv's convention (positive).
TableOrientation effective(TableOrientation o) {
  return o == TableOrientation::undeclared ? TableOrientation::positive : o;
}

std::string declared_as(TableOrientation o) {
  return o == TableOrientation::undeclared ? "undeclared, read as positive"
                                           : std::string("declared ") + to_string(o);
}
}  // namespace

TableCheckReport compare_tables(const LookupTable& a, const LookupTable& b, bool orientation_free) {
  if (orientation_free) {
    TableCheckReport rep = compare_as_oriented(a, b, true);
    rep.detail = "orientation-free: volumes and vector areas in absolute value";
    return rep;
  }
  const std::string orientations = "A " + declared_as(a.orientation) + ", B " + declared_as(b.orientation);
  const TableOrientation ea = effective(a.orientation), eb = effective(b.orientation);
  if (ea == TableOrientation::unoriented || eb == TableOrientation::unoriented) {
    TableCheckReport rep = compare_as_oriented(a, b, true);
    rep.detail = orientations + ": a table without orientation, compared orientation-free";
    return rep;
  }
  if (ea != eb) {  // the files say they orient opposite ways: B turned to A's way
    LookupTable turned = b;
    reverse_orientation(turned);
    TableCheckReport rep = compare_as_oriented(a, turned, false);
    rep.counts["orientation_reversed"] = 1;
    rep.detail = "orientation opposite (" + orientations + "): B's simplices reversed before comparing" +
                 (rep.passed ? ", entries agree" : "");
    return rep;
  }
  TableCheckReport rep = compare_as_oriented(a, b, false);
  // Undeclared on one side and every entry agreeing once B is turned: the two follow opposite
  // conventions, which is no disagreement of the tables.
  if (!rep.passed && rep.checked > 0 &&
      (a.orientation == TableOrientation::undeclared || b.orientation == TableOrientation::undeclared)) {
    LookupTable turned = b;
    reverse_orientation(turned);
    TableCheckReport other = compare_as_oriented(a, turned, false);
    if (other.passed) {
      other.counts["orientation_reversed"] = 1;
      other.detail = "orientation opposite, found by comparing (" + orientations +
                     "): B's simplices reversed before comparing, entries agree";
      return other;
    }
  }
  return rep;
}

namespace {
TableCheckReport compare_as_oriented(const LookupTable& a, const LookupTable& b, bool orientation_free) {
  if (a.type != b.type)
    throw InputError("", "", std::string("cannot compare an ") + to_string(a.type) + " table with an " +
                                 to_string(b.type) + " table");
  if (a.polytope.dim != b.polytope.dim || a.polytope.vertices != b.polytope.vertices ||
      a.polytope.edges != b.polytope.edges)
    throw InputError("", "", "cannot compare tables of different polytopes (" + a.polytope.name + " " +
                                 std::to_string(a.polytope.dim) + "D vs " + b.polytope.name + " " +
                                 std::to_string(b.polytope.dim) + "D)");
  TableGeometry g(a.polytope, a.type);
  // Common case codes.
  std::map<std::uint64_t, std::size_t> bi;
  for (std::size_t i = 0; i < b.entries.size(); ++i) bi[b.code_of(i)] = i;
  std::vector<std::pair<std::size_t, std::size_t>> common;
  for (std::size_t i = 0; i < a.entries.size(); ++i)
    if (auto it = bi.find(a.code_of(i)); it != bi.end()) common.push_back({i, it->second});
  enum { kSame = 0, kMeasure = 1, kBoundary = 2, kVertices = 4 };
  std::vector<int> verdict(common.size(), 0);
  std::vector<std::string> what(common.size());
  tbb::parallel_for(std::size_t{0}, common.size(), [&](std::size_t i) {
    const Features fa = features(g, a.entries[common[i].first], orientation_free);
    const Features fb = features(g, b.entries[common[i].second], orientation_free);
    std::ostringstream os;
    if (fa.volume != fb.volume) {
      verdict[i] |= kMeasure;
      os << "volume " << detail::scaled_volume_text(fa.volume, a.polytope.dim) << " vs "
         << detail::scaled_volume_text(fb.volume, a.polytope.dim) << "; ";
    }
    if (fa.vector_area != fb.vector_area) {
      verdict[i] |= kBoundary;
      os << "boundary vector areas differ; ";
    }
    if (fa.vertices != fb.vertices) {
      verdict[i] |= kVertices;
      os << "iso-vertex sets differ (" << fa.vertices.size() << " vs " << fb.vertices.size() << ")";
    }
    what[i] = os.str();
  });
  TableCheckReport rep;
  rep.name = "compare";
  rep.worst_kind = "case";
  rep.counts["compared"] = common.size();
  rep.counts["only_in_a"] = a.entries.size() - common.size();
  rep.counts["only_in_b"] = b.entries.size() - common.size();
  rep.counts["measure_mismatch"] = rep.counts["boundary_mismatch"] =
      rep.counts["vertex_set_mismatch"] = 0;
  rep.checked = common.size();
  for (std::size_t i = 0; i < common.size(); ++i) {
    if (!verdict[i]) continue;
    ++rep.failures;
    if (verdict[i] & kMeasure) ++rep.counts["measure_mismatch"];
    if (verdict[i] & kBoundary) ++rep.counts["boundary_mismatch"];
    if (verdict[i] & kVertices) ++rep.counts["vertex_set_mismatch"];
    if (!rep.has_worst()) {
      rep.worst_index = static_cast<std::int64_t>(a.code_of(common[i].first));
      rep.worst = what[i];
    }
  }
  rep.passed = rep.failures == 0 && !common.empty();
  if (common.empty()) rep.worst = "no case in common";
  return rep;
}
}  // namespace

}  // namespace tviv::validate
