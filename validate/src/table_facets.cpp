// check_facet_consistency: entries that meet across a facet triangulate it identically.
#include <tbb/parallel_for.h>

#include <map>
#include <mutex>
#include <random>
#include <sstream>

#include "table/support.hpp"
#include "tviv/core/error.hpp"
#include "tviv/validate/table_checks.hpp"

namespace tviv::validate {

namespace {

using namespace detail;

struct Pairing {
  int fa, fb;           // cell A's facet meets cell B's facet
  std::vector<int> map;  // polytope vertex of A (in fa) -> vertex of B (in fb); -1 elsewhere
  // The gluing map psi (A's frame -> B's frame: fa onto fb by `map`, A's interior to the other
  // side of fb) reverses orientation: then A's simplices are flipped when placed in B's frame,
  // and A's faces must equal B's instead of being opposite.
  bool reverses = false;
};

// sign det(rows), exactly.
int sign_det(Matrix m) {
  const long long d = det_exact(std::move(m));
  return d > 0 ? 1 : d < 0 ? -1 : 0;
}

// Whether the gluing map of (fa, fb, map) reverses orientation: compare the orientation of
// (D facet vertices spanning fa, a vertex of A off fa) with that of their images and a point on
// the far side of fb (the far side of a vertex of B off fb).
bool gluing_reverses(const Polytope& p, int fa, int fb, const std::vector<int>& map) {
  const int D = p.dim;
  std::vector<int> basis;  // D affinely independent vertices of fa
  for (int v : p.facets[fa]) {
    std::vector<int> trial = basis;
    trial.push_back(v);
    Matrix m;
    for (std::size_t i = 1; i < trial.size(); ++i) {
      std::vector<long long> r;
      for (int j = 0; j < D; ++j) r.push_back(p.vertices[trial[i]][j] - p.vertices[trial[0]][j]);
      m.push_back(r);
    }
    if (rank_exact(m) == static_cast<int>(trial.size()) - 1) basis = trial;
    if (static_cast<int>(basis.size()) == D) break;
  }
  auto off = [&](int f) {
    for (int v = 0; v < p.vertex_count(); ++v)
      if (std::find(p.facets[f].begin(), p.facets[f].end(), v) == p.facets[f].end()) return v;
    return -1;
  };
  auto orient = [&](const std::vector<int>& verts, int apex) {
    Matrix m;
    for (std::size_t i = 1; i < verts.size(); ++i) {
      std::vector<long long> r;
      for (int j = 0; j < D; ++j) r.push_back(p.vertices[verts[i]][j] - p.vertices[verts[0]][j]);
      m.push_back(r);
    }
    std::vector<long long> r;
    for (int j = 0; j < D; ++j) r.push_back(p.vertices[apex][j] - p.vertices[verts[0]][j]);
    m.push_back(r);
    return sign_det(std::move(m));
  };
  std::vector<int> image;
  for (int v : basis) image.push_back(map[v]);
  const int in_a = orient(basis, off(fa));
  const int far_b = -orient(image, off(fb));  // psi(A's interior) lies opposite B's interior
  return in_a * far_b < 0;
}

// How two cells of this polytope family can meet (see the header).
std::vector<Pairing> pairings_of(const Polytope& p) {
  std::vector<std::pair<int, int>> pairs;
  const int nf = static_cast<int>(p.facets.size());
  if (p.name == "cube") {
    for (int j = 0; j < p.dim; ++j) pairs.push_back({2 * j + 1, 2 * j});
  } else if (p.name == "simplex") {
    for (int a = 0; a < nf; ++a)
      for (int b = 0; b < nf; ++b) pairs.push_back({a, b});
  } else if (p.name == "prism") {
    const int lateral = nf - 2;
    const bool simplex_base = p.vertex_count() == 2 * p.dim;
    if (simplex_base) {
      for (int a = 0; a < lateral; ++a)
        for (int b = 0; b < lateral; ++b) pairs.push_back({a, b});
    } else {
      for (int j = 0; j < lateral / 2; ++j) pairs.push_back({2 * j + 1, 2 * j});
    }
    pairs.push_back({nf - 1, nf - 2});  // top of A on bottom of B (next time step)
  } else {
    throw InputError("", "", "facet consistency: unknown polytope family '" + p.name + "'");
  }
  std::vector<Pairing> out;
  for (auto [a, b] : pairs) {
    std::vector<int> va = p.facets[a], vb = p.facets[b];
    std::sort(va.begin(), va.end());
    std::sort(vb.begin(), vb.end());
    if (va.size() != vb.size()) continue;  // facets of different shape cannot meet
    Pairing pr{a, b, std::vector<int>(p.vertex_count(), -1)};
    for (std::size_t i = 0; i < va.size(); ++i) pr.map[va[i]] = vb[i];
    pr.reverses = gluing_reverses(p, a, b, pr.map);
    out.push_back(std::move(pr));
  }
  return out;
}

struct Context {
  const Polytope* p;
  TableType type;
  TableGeometry geom;
  std::vector<Pairing> pairings;
  std::map<std::pair<int, int>, int> edge_index;
  Context(const Polytope& poly, TableType t) : p(&poly), type(t), geom(poly, t), pairings(pairings_of(poly)) {
    for (int e = 0; e < poly.edge_count(); ++e) edge_index[{poly.edges[e][0], poly.edges[e][1]}] = e;
  }
  // Code of A mapped to B's numbering (-1 if not on the facet).
  int map_code(const Pairing& pr, int c) const {
    const int E = p->edge_count();
    if (type == TableType::interval && c >= 2 * E) {
      const int v = pr.map[c - 2 * E];
      return v < 0 ? -1 : 2 * E + v;
    }
    const int e = type == TableType::isosurface ? c : c / 2;
    const int a = pr.map[p->edges[e][0]], b = pr.map[p->edges[e][1]];
    if (a < 0 || b < 0) return -1;
    auto it = edge_index.find({std::min(a, b), std::max(a, b)});
    if (it == edge_index.end()) return -1;
    return type == TableType::isosurface ? it->second : 2 * it->second + c % 2;
  }
  bool on_facet(int f, int c) const { return (geom.facet_mask[c] >> f) & 1; }
};

using Signature = std::vector<std::pair<std::vector<IsoVertexCode>, int>>;

// The faces of `e` lying in the pairing's facet, in B's numbering, sorted; side A negates
// orientation (the two cells lie on opposite sides of the facet).
Signature signature(const Context& ctx, const Pairing& pr, bool side_a, const TableEntry& e) {
  Signature sig;
  const int f = side_a ? pr.fa : pr.fb;
  const std::size_t ns = e.simplex_count();
  for (std::size_t s = 0; s < ns; ++s)
    for (auto& face : faces_of(e, s)) {
      bool in = true;
      for (auto c : face.codes) in = in && c < ctx.geom.pos.size() && ctx.on_facet(f, c);
      if (!in) continue;
      if (side_a) {
        std::vector<IsoVertexCode> m;
        for (auto c : face.codes) m.push_back(static_cast<IsoVertexCode>(ctx.map_code(pr, c)));
        const bool odd = sort_with_parity(m);
        const int mapped = odd ? -face.sign : face.sign;
        sig.push_back({m, pr.reverses ? mapped : -mapped});
      } else {
        sig.push_back({face.codes, face.sign});
      }
    }
  std::sort(sig.begin(), sig.end());
  return sig;
}

// Labels on B's facet vertices, as a key.
std::vector<int> facet_key(const Context& ctx, const Pairing& pr, bool side_a,
                           const std::vector<int>& digits) {
  std::vector<int> key(ctx.p->vertex_count(), -1);
  for (int v = 0; v < ctx.p->vertex_count(); ++v) {
    if (pr.map[v] < 0) continue;
    if (side_a) key[pr.map[v]] = digits[v];
  }
  if (!side_a)
    for (int v : ctx.p->facets[pr.fb]) key[v] = digits[v];
  return key;
}

enum class Verdict { same, triangulation, orientation };
Verdict compare(const Signature& x, const Signature& y) {
  if (x == y) return Verdict::same;
  if (x.size() != y.size()) return Verdict::triangulation;
  for (std::size_t i = 0; i < x.size(); ++i)
    if (x[i].first != y[i].first) return Verdict::triangulation;
  return Verdict::orientation;
}

std::string sig_str(const Signature& s) {
  std::ostringstream os;
  os << "{";
  for (std::size_t i = 0; i < s.size() && i < 6; ++i) {
    os << (i ? " " : "") << (s[i].second > 0 ? "+" : "-") << "(";
    for (std::size_t j = 0; j < s[i].first.size(); ++j) os << (j ? " " : "") << int(s[i].first[j]);
    os << ")";
  }
  if (s.size() > 6) os << " ...";
  os << "}";
  return os.str();
}

}  // namespace

TableCheckReport check_facet_consistency(const Polytope& polytope, TableType type,
                                         const EntrySource& entries, std::uint64_t random_pairs,
                                         std::uint64_t seed) {
  TableCheckReport rep;
  rep.name = "facets";
  rep.worst_kind = "case";
  if (type == TableType::isosurface && polytope.dim == 1) {
    rep.counts["not_applicable"] = 1;  // isosurface points of a segment never reach its ends
    return rep;
  }
  Context ctx(polytope, type);
  rep.counts["pairings"] = ctx.pairings.size();
  rep.counts["mismatched_triangulation"] = 0;
  rep.counts["mismatched_orientation"] = 0;
  const std::uint64_t cases = case_count(polytope, type);
  auto record = [&](Verdict v, std::uint64_t code_a, std::uint64_t code_b, const Pairing& pr,
                    const Signature& sa, const Signature& sb) {
    if (v == Verdict::same) return;
    ++rep.failures;
    ++rep.counts[v == Verdict::triangulation ? "mismatched_triangulation" : "mismatched_orientation"];
    if (!rep.has_worst() || static_cast<std::int64_t>(code_a) < rep.worst_index) {
      rep.worst_index = static_cast<std::int64_t>(code_a);
      std::ostringstream os;
      os << "facet " << pr.fa << " of case " << code_a << " vs facet " << pr.fb << " of case "
         << code_b << ": " << (v == Verdict::triangulation ? "different triangulations " : "same faces, orientation not opposite ")
         << sig_str(sa) << " vs " << sig_str(sb);
      rep.worst = os.str();
    }
  };
  if (random_pairs == 0) {
    // Exhaustive: per pairing and facet labelling, the first signature seen is the reference.
    std::vector<std::shared_ptr<const TableEntry>> all(cases);
    tbb::parallel_for(std::uint64_t{0}, cases, [&](std::uint64_t c) { all[c] = entries(c); });
    std::uint64_t classes = 0;
    for (const Pairing& pr : ctx.pairings) {
      std::map<std::vector<int>, std::pair<Signature, std::uint64_t>> ref;
      for (int side = 0; side < 2; ++side)
        for (std::uint64_t c = 0; c < cases; ++c) {
          const auto digits = case_digits(polytope, type, c);
          const bool a = side == 0;
          auto key = facet_key(ctx, pr, a, digits);
          Signature s = signature(ctx, pr, a, *all[c]);
          auto [it, fresh] = ref.try_emplace(std::move(key), s, c);
          ++rep.checked;
          if (fresh) {
            ++classes;
            continue;
          }
          record(compare(it->second.first, s), it->second.second, c, pr, it->second.first, s);
        }
    }
    rep.counts["facet_classes"] = classes;
  } else {
    std::mt19937_64 rng(seed);
    const int V = polytope.vertex_count();
    const int base = type == TableType::isosurface ? 2 : 3;
    struct Job {
      std::size_t pairing;
      std::uint64_t a, b;
    };
    std::vector<Job> jobs(random_pairs);
    for (auto& j : jobs) {
      j.pairing = rng() % ctx.pairings.size();
      const Pairing& pr = ctx.pairings[j.pairing];
      j.a = rng() % cases;
      const auto da = case_digits(polytope, type, j.a);
      std::vector<int> db(V);
      for (int v = 0; v < V; ++v) db[v] = static_cast<int>(rng() % base);
      for (int v = 0; v < V; ++v)
        if (pr.map[v] >= 0) db[pr.map[v]] = da[v];
      j.b = case_code_of(db, type);
    }
    std::vector<Verdict> verdicts(jobs.size());
    std::vector<Signature> sas(jobs.size()), sbs(jobs.size());
    tbb::parallel_for(std::size_t{0}, jobs.size(), [&](std::size_t i) {
      const Pairing& pr = ctx.pairings[jobs[i].pairing];
      Signature sa = signature(ctx, pr, true, *entries(jobs[i].a));
      Signature sb = signature(ctx, pr, false, *entries(jobs[i].b));
      verdicts[i] = compare(sa, sb);
      if (verdicts[i] != Verdict::same) {
        sas[i] = std::move(sa);
        sbs[i] = std::move(sb);
      }
    });
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      ++rep.checked;
      record(verdicts[i], jobs[i].a, jobs[i].b, ctx.pairings[jobs[i].pairing], sas[i], sbs[i]);
    }
  }
  rep.passed = rep.failures == 0;
  return rep;
}

TableCheckReport check_facet_consistency(const LookupTable& declared) {
  if (!declared.complete())
    throw InputError("", "", "exhaustive facet consistency needs a complete table");
  const detail::PositiveView view(declared);
  const LookupTable& table = view.table();
  std::vector<std::shared_ptr<const TableEntry>> shared;
  shared.reserve(table.entries.size());
  for (const auto& e : table.entries) shared.push_back(std::make_shared<const TableEntry>(e));
  TableCheckReport rep = check_facet_consistency(table.polytope, table.type,
                                                 [&](std::uint64_t c) { return shared.at(c); });
  if (!view.note.empty()) rep.detail = rep.detail.empty() ? view.note : rep.detail + "; " + view.note;
  return rep;
}

}  // namespace tviv::validate
