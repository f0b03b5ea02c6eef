// Boundary facets of the 4D interval volume and the pieces read off them (see boundary.hpp).
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "tviv/geometry/boundary.hpp"

namespace tviv {

namespace {
constexpr int kFaceShift = 8;  // structured-grid face bits 8..13 in vertex masks

struct TripleHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& t) const noexcept {
    std::uint64_t h = 1469598103934665603ull;
    for (std::int64_t v : t) h = (h ^ static_cast<std::uint64_t>(v)) * 1099511628211ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};
}  // namespace

struct BoundaryClassifier::Impl {
  std::shared_ptr<const Grid> grid;
  std::int64_t nodes = 0;
  std::size_t first = 0, last = 0;
  double alpha = 0, beta = 0;
  bool structured = true;
  Index3 dims{};
  // Tetrahedral grids: boundary triangles (sorted node triples), their edges and nodes.
  std::unordered_set<std::array<std::int64_t, 3>, TripleHash> triangles, edges, points;

  std::uint32_t face_bits(std::int64_t n) const {
    const std::int64_t i = n % dims[0], j = (n / dims[0]) % dims[1], k = n / (dims[0] * dims[1]);
    std::uint32_t m = 0;
    m |= (i == 0) << 0 | (i == dims[0] - 1) << 1;
    m |= (j == 0) << 2 | (j == dims[1] - 1) << 3;
    m |= (k == 0) << 4 | (k == dims[2] - 1) << 5;
    return m << kFaceShift;
  }
};

BoundaryClassifier::BoundaryClassifier(std::shared_ptr<const Grid> grid, std::size_t first_step,
                                       std::size_t last_step, double alpha, double beta)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.grid = std::move(grid);
  m.nodes = node_count(*m.grid);
  m.first = first_step;
  m.last = last_step;
  m.alpha = alpha;
  m.beta = beta;
  m.structured = !std::holds_alternative<TetrahedralGrid>(*m.grid);
  m.dims = grid_dims(*m.grid);
  if (!m.structured) {
    const auto& tg = std::get<TetrahedralGrid>(*m.grid);
    std::unordered_map<std::array<std::int64_t, 3>, int, TripleHash> count;
    for (const auto& t : tg.tets)
      for (int o = 0; o < 4; ++o) {
        std::array<std::int64_t, 3> f;
        int n = 0;
        for (int v = 0; v < 4; ++v)
          if (v != o) f[n++] = t[v];
        std::sort(f.begin(), f.end());
        ++count[f];
      }
    for (const auto& [f, c] : count)
      if (c == 1) {
        m.triangles.insert(f);
        m.edges.insert({f[0], f[1], -1});
        m.edges.insert({f[0], f[2], -1});
        m.edges.insert({f[1], f[2], -1});
        for (int v = 0; v < 3; ++v) m.points.insert({f[v], -1, -1});
      }
  }
}

BoundaryClassifier::~BoundaryClassifier() = default;
BoundaryClassifier::BoundaryClassifier(BoundaryClassifier&&) noexcept = default;
const Grid& BoundaryClassifier::grid() const { return *impl_->grid; }
std::size_t BoundaryClassifier::first_step() const { return impl_->first; }
std::size_t BoundaryClassifier::last_step() const { return impl_->last; }

std::uint32_t BoundaryClassifier::vertex_mask(const VertexKey& key) const {
  const Impl& m = *impl_;
  std::uint32_t mask = 0;
  // Only crossings lie on an isovalue boundary. A node at exactly alpha is an interval node
  // (f >= alpha is inside, table_entry.hpp); where the volume ends next to it, the boundary
  // runs through the crossing vertex on the edge to the node below alpha, which has its own
  // key (and the node's position). So a facet holding a node vertex is never on f = alpha.
  if (!key.is_node()) mask |= key.level ? kOnBeta : kOnAlpha;
  const auto n = static_cast<SpaceTimeNode>(m.nodes);
  const std::size_t ka = static_cast<std::size_t>(key.a / n), kb = static_cast<std::size_t>(key.b / n);
  if (ka == m.first && kb == m.first) mask |= kOnTimeStart;
  if (ka == m.last && kb == m.last) mask |= kOnTimeEnd;
  if (m.structured)
    mask |= m.face_bits(static_cast<std::int64_t>(key.a % n)) &
            m.face_bits(static_cast<std::int64_t>(key.b % n));
  return mask;
}

std::uint32_t BoundaryClassifier::vertex_mask(const VertexKey& key, double /*value*/) const {
  return vertex_mask(key);
}

std::uint32_t BoundaryClassifier::facet_kinds(std::span<const VertexKey> keys,
                                              std::span<const double> /*values*/) const {
  return facet_kinds(keys);
}

std::uint32_t BoundaryClassifier::facet_kinds(std::span<const VertexKey> keys) const {
  const Impl& m = *impl_;
  std::uint32_t all = ~0u;
  for (const VertexKey& k : keys) all &= vertex_mask(k);
  std::uint32_t kinds = all & (kOnAlpha | kOnBeta | kOnTimeStart | kOnTimeEnd);
  if (m.structured) {
    if (all >> kFaceShift) kinds |= kOnGrid;
    return kinds;
  }
  const auto n = static_cast<SpaceTimeNode>(m.nodes);
  std::vector<std::int64_t> spatial;
  for (const VertexKey& k : keys) {
    spatial.push_back(static_cast<std::int64_t>(k.a % n));
    spatial.push_back(static_cast<std::int64_t>(k.b % n));
  }
  std::sort(spatial.begin(), spatial.end());
  spatial.erase(std::unique(spatial.begin(), spatial.end()), spatial.end());
  bool on_grid = false;
  if (spatial.size() == 3)
    on_grid = m.triangles.count({spatial[0], spatial[1], spatial[2]}) > 0;
  else if (spatial.size() == 2)
    on_grid = m.edges.count({spatial[0], spatial[1], -1}) > 0;
  else if (spatial.size() == 1)
    on_grid = m.points.count({spatial[0], -1, -1}) > 0;
  if (on_grid) kinds |= kOnGrid;
  return kinds;
}

std::vector<FacetRecord> sorted_facets(const SimplexMesh4& mesh) {
  std::vector<FacetRecord> f(mesh.simplices.size() * 5);
  for (std::size_t s = 0; s < mesh.simplices.size(); ++s) {
    const auto& v = mesh.simplices[s];
    for (int o = 0; o < 5; ++o) {
      FacetRecord& r = f[s * 5 + static_cast<std::size_t>(o)];
      int n = 0;
      for (int i = 0; i < 5; ++i)
        if (i != o) r.v[n++] = v[i];
      // Induced orientation of the facet opposite o is (-1)^o times its listed order; sorting
      // the listed order changes the sign by the permutation's parity.
      int parity = o & 1;
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b + 1 < 4 - a; ++b)
          if (r.v[b] > r.v[b + 1]) {
            std::swap(r.v[b], r.v[b + 1]);
            parity ^= 1;
          }
      r.simplex = static_cast<std::uint32_t>(s);
      r.opposite = static_cast<std::int8_t>(o);
      r.sign = parity ? -1 : 1;
    }
  }
  tbb::parallel_sort(f.begin(), f.end());
  return f;
}

namespace {

struct Compactor {
  std::unordered_map<std::uint32_t, std::uint32_t> map;
  std::vector<std::uint32_t> order;
  std::uint32_t operator()(std::uint32_t v) {
    auto [it, inserted] = map.try_emplace(v, static_cast<std::uint32_t>(order.size()));
    if (inserted) order.push_back(v);
    return it->second;
  }
};

// A vertex of the mesh or of the extra vertices after it (BoundaryVertices).
struct VertexSource {
  const BoundaryVertices& v;
  std::size_t base;
  explicit VertexSource(const BoundaryVertices& vertices)
      : v(vertices), base(vertices.mesh.points.size()) {}
  const SimplexMesh4& owner(std::uint32_t i) const { return i < base ? v.mesh : *v.extra; }
  std::size_t local(std::uint32_t i) const { return i < base ? i : i - base; }
  const std::array<double, 4>& point(std::uint32_t i) const { return owner(i).points[local(i)]; }
  const VertexKey& key(std::uint32_t i) const { return owner(i).keys[local(i)]; }
  double value(std::uint32_t i) const { return owner(i).values[local(i)]; }
};

template <class Mesh>
void fill_points3(const VertexSource& src, const Compactor& c, Mesh& out) {
  for (std::uint32_t v : c.order) {
    const auto& p = src.point(v);
    out.points.push_back({p[0], p[1], p[2]});
    out.t.push_back(p[3]);
    out.f.push_back(src.value(v));
  }
}

// Surface boundaries at one time: the faces used by one tetrahedron of that time's interval
// volume, on alpha or on beta. `tets4` are the tetrahedra in 4D vertex indices.
void surfaces_of(const VertexSource& src, const BoundaryClassifier& cls,
                 const std::vector<std::array<std::uint32_t, 4>>& tets4, TriMesh3& alpha_out,
                 TriMesh3& beta_out, std::vector<std::uint32_t>* alpha_sources,
                 std::vector<std::uint32_t>* beta_sources) {
  struct Face {
    std::array<std::uint32_t, 3> sorted;
    std::uint32_t tet;
    std::int8_t opposite;
    bool operator<(const Face& o) const {
      return sorted != o.sorted ? sorted < o.sorted : tet < o.tet;
    }
  };
  std::vector<Face> faces;
  faces.reserve(tets4.size() * 4);
  for (std::size_t t = 0; t < tets4.size(); ++t)
    for (int o = 0; o < 4; ++o) {
      Face f{};
      int n = 0;
      for (int i = 0; i < 4; ++i)
        if (i != o) f.sorted[n++] = tets4[t][i];
      std::sort(f.sorted.begin(), f.sorted.end());
      f.tet = static_cast<std::uint32_t>(t);
      f.opposite = static_cast<std::int8_t>(o);
      faces.push_back(f);
    }
  tbb::parallel_sort(faces.begin(), faces.end());
  std::vector<std::pair<std::uint32_t, std::int8_t>> once;  // (tet, opposite), in tet order
  for (std::size_t i = 0; i < faces.size();) {
    std::size_t j = i + 1;
    while (j < faces.size() && faces[j].sorted == faces[i].sorted) ++j;
    if (j - i == 1) once.emplace_back(faces[i].tet, faces[i].opposite);
    i = j;
  }
  std::sort(once.begin(), once.end());
  Compactor ca, cb;
  for (const auto& [t, o] : once) {
    std::array<std::uint32_t, 3> tri;
    int n = 0;
    for (int i = 0; i < 4; ++i)
      if (i != o) tri[n++] = tets4[t][i];
    if (o & 1) std::swap(tri[1], tri[2]);  // induced (outward) orientation
    std::uint32_t all = ~0u;
    for (std::uint32_t v : tri) all &= cls.vertex_mask(src.key(v));
    if (all & kOnAlpha) alpha_out.triangles.push_back({ca(tri[0]), ca(tri[1]), ca(tri[2])});
    if (all & kOnBeta) beta_out.triangles.push_back({cb(tri[0]), cb(tri[1]), cb(tri[2])});
  }
  fill_points3(src, ca, alpha_out);
  fill_points3(src, cb, beta_out);
  if (alpha_sources) *alpha_sources = ca.order;
  if (beta_sources) *beta_sources = cb.order;
}

}  // namespace

BoundaryPieces boundary_pieces_of_faces(const BoundaryVertices& vertices,
                                        std::span<const BoundaryFace> faces,
                                        const BoundaryClassifier& classifier,
                                        BoundaryPointSources* sources) {
  const VertexSource src(vertices);
  const MeshOrigin origin = vertices.mesh.origin;
  BoundaryPieces out;
  for (auto* piece : {&out.iso_alpha, &out.iso_beta}) piece->origin = origin;
  for (auto* piece : {&out.volume_start, &out.volume_end}) piece->origin = origin;
  for (auto* piece : {&out.surface_alpha_start, &out.surface_beta_start, &out.surface_alpha_end,
                      &out.surface_beta_end})
    piece->origin = origin;
  out.boundary_facets = faces.size();
  Compactor c_alpha, c_beta, c_start, c_end;
  std::vector<std::array<std::uint32_t, 4>> start4, end4;
  for (const BoundaryFace& bf : faces) {
    const auto& face = bf.v;
    const int o = bf.opposite;
    std::array<VertexKey, 4> keys;
    for (int i = 0; i < 4; ++i) keys[i] = src.key(face[i]);
    const std::uint32_t kinds = classifier.facet_kinds(keys);
    if (kinds & kOnGrid) ++out.grid_facets;
    if (!kinds) ++out.unclassified_facets;
    auto induced = face;  // boundary orientation: (-1)^o times the listed order
    if (o & 1) std::swap(induced[2], induced[3]);
    auto add4 = [&](Compactor& c, TetMesh4& piece) {
      piece.tets.push_back({c(induced[0]), c(induced[1]), c(induced[2]), c(induced[3])});
    };
    if (kinds & kOnAlpha) add4(c_alpha, out.iso_alpha);
    if (kinds & kOnBeta) add4(c_beta, out.iso_beta);
    // In 3D the facet at t1 (the simplex above it) is positive when o is even; at t2 (the
    // simplex below) when o is odd.
    if (kinds & kOnTimeStart) {
      auto t = face;
      if (o & 1) std::swap(t[2], t[3]);
      start4.push_back(t);
      out.volume_start.tets.push_back({c_start(t[0]), c_start(t[1]), c_start(t[2]), c_start(t[3])});
    }
    if (kinds & kOnTimeEnd) {
      auto t = face;
      if (!(o & 1)) std::swap(t[2], t[3]);
      end4.push_back(t);
      out.volume_end.tets.push_back({c_end(t[0]), c_end(t[1]), c_end(t[2]), c_end(t[3])});
    }
  }
  auto fill4 = [&](const Compactor& c, TetMesh4& piece) {
    for (std::uint32_t v : c.order) {
      piece.points.push_back(src.point(v));
      piece.f.push_back(src.value(v));
    }
  };
  fill4(c_alpha, out.iso_alpha);
  fill4(c_beta, out.iso_beta);
  fill_points3(src, c_start, out.volume_start);
  fill_points3(src, c_end, out.volume_end);
  surfaces_of(src, classifier, start4, out.surface_alpha_start, out.surface_beta_start,
              sources ? &sources->surface_alpha_start : nullptr,
              sources ? &sources->surface_beta_start : nullptr);
  surfaces_of(src, classifier, end4, out.surface_alpha_end, out.surface_beta_end,
              sources ? &sources->surface_alpha_end : nullptr,
              sources ? &sources->surface_beta_end : nullptr);
  if (sources) {
    sources->iso_alpha = std::move(c_alpha.order);
    sources->iso_beta = std::move(c_beta.order);
    sources->volume_start = std::move(c_start.order);
    sources->volume_end = std::move(c_end.order);
  }
  return out;
}

BoundaryPieces extract_boundary_pieces(const SimplexMesh4& mesh,
                                       const BoundaryClassifier& classifier,
                                       BoundaryPointSources* sources) {
  const auto facets = sorted_facets(mesh);
  std::vector<std::pair<std::uint32_t, std::int8_t>> once;  // (simplex, opposite)
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].v == facets[i].v) ++j;
    if (j - i == 1) once.emplace_back(facets[i].simplex, facets[i].opposite);
    i = j;
  }
  std::sort(once.begin(), once.end());  // simplex order: deterministic and local
  std::vector<BoundaryFace> faces;
  faces.reserve(once.size());
  for (const auto& [s, o] : once) faces.push_back(boundary_face(mesh.simplices[s], o));
  return boundary_pieces_of_faces(BoundaryVertices{mesh}, faces, classifier, sources);
}

}  // namespace tviv
