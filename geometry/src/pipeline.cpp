#include "tviv/geometry/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "tviv/core/error.hpp"
#include "tviv/geometry/polytope.hpp"

namespace tviv {

ExtractTables GridTables::view() const {
  ExtractTables t;
  (kind == CellKind::Hexahedron ? t.cube4 : t.prism) = interval.get();
  return t;
}

GridTables make_grid_tables(const Grid& grid, const TableOptions& options) {
  GridTables t;
  t.kind = cell_kind(grid);
  TableOptions o = options;
  if (t.kind != CellKind::Hexahedron) o.cache_file.clear();  // the prism table is made whole
  t.interval = make_interval_table(
      t.kind == CellKind::Hexahedron ? make_cube(4) : make_prism(make_simplex(3)), o);
  return t;
}

std::unique_ptr<IntervalTable> make_slice_table(const Grid& grid) {
  return make_interval_table(cell_kind(grid) == CellKind::Hexahedron ? make_cube(3)
                                                                     : make_simplex(3));
}

ExtractOptions interval_options(double alpha, double beta, std::size_t first_step,
                                std::size_t last_step) {
  ExtractOptions o;
  o.alpha = alpha;
  o.beta = beta;
  o.first_step = first_step;
  o.last_step = last_step;
  return o;
}

SimplexMesh4 extract_series(const TimeSeries& series, double alpha, double beta,
                            ExtractStats* stats) {
  const GridTables tables = make_grid_tables(series.grid());
  return extract_interval_volume(series, tables.view(), interval_options(alpha, beta), stats);
}

const char* to_string(ProjectionKernel kernel) {
  switch (kernel) {
    case ProjectionKernel::filtered: return "filtered";
    case ProjectionKernel::exact: return "exact";
    case ProjectionKernel::naive: return "naive";
  }
  return "?";
}

ProjectionKernel parse_projection_kernel(std::string_view name) {
  if (name == "filtered") return ProjectionKernel::filtered;
  if (name == "exact") return ProjectionKernel::exact;
  if (name == "naive") return ProjectionKernel::naive;
  throw InputError("", "--kernel", "unknown classifier kernel '" + std::string(name) +
                                       "' (expected filtered, exact or naive)");
}

ProjectOptions projection_options(const Grid& grid, const std::array<double, 4>& direction) {
  ProjectOptions o;
  o.direction = direction;
  o.spatial_node_count = static_cast<std::uint64_t>(node_count(grid));
  return o;
}

ThickTetMesh project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                               ProjectionKernel kernel, ProjectStats* stats) {
  switch (kernel) {
    case ProjectionKernel::exact:
      return project_simplices<ExactConstructionsKernel>(mesh, options, stats);
    case ProjectionKernel::naive: return project_simplices<NaiveDoubleKernel>(mesh, options, stats);
    case ProjectionKernel::filtered: break;
  }
  return project_simplices<FilteredExactKernel>(mesh, options, stats);
}

std::vector<SimplexProjection> classify_simplices(const SimplexMesh4& mesh,
                                                  const ProjectOptions& options,
                                                  ProjectionKernel kernel, ProjectStats* stats) {
  switch (kernel) {
    case ProjectionKernel::exact:
      return classify_simplices<ExactConstructionsKernel>(mesh, options, stats);
    case ProjectionKernel::naive: return classify_simplices<NaiveDoubleKernel>(mesh, options, stats);
    case ProjectionKernel::filtered: break;
  }
  return classify_simplices<FilteredExactKernel>(mesh, options, stats);
}

void project_simplices(const SimplexMesh4& mesh, const ProjectOptions& options,
                       ProjectionKernel kernel, ThickTetMesh& out, ProjectionScratch& scratch,
                       ProjectStats* stats) {
  switch (kernel) {
    case ProjectionKernel::exact:
      return project_simplices<ExactConstructionsKernel>(mesh, options, out, scratch, stats);
    case ProjectionKernel::naive:
      return project_simplices<NaiveDoubleKernel>(mesh, options, out, scratch, stats);
    case ProjectionKernel::filtered: break;
  }
  project_simplices<FilteredExactKernel>(mesh, options, out, scratch, stats);
}

void append_projected(ThickTetMesh& all, const ThickTetMesh& part, std::uint32_t source_offset) {
  all.origin = part.origin;
  const auto base = static_cast<std::uint32_t>(all.points.size());
  all.points.insert(all.points.end(), part.points.begin(), part.points.end());
  all.t.insert(all.t.end(), part.t.begin(), part.t.end());
  all.dt.insert(all.dt.end(), part.dt.begin(), part.dt.end());
  all.f.insert(all.f.end(), part.f.begin(), part.f.end());
  for (const auto& t : part.tets)
    all.tets.push_back({t[0] + base, t[1] + base, t[2] + base, t[3] + base});
  all.tet_class.insert(all.tet_class.end(), part.tet_class.begin(), part.tet_class.end());
  for (const auto s : part.tet_source) all.tet_source.push_back(s + source_offset);
}

void accumulate(ProjectStats& a, const ProjectStats& b) {
  a.simplices += b.simplices;
  a.tets += b.tets;
  for (int k = 0; k < kProjectionClassCount; ++k) a.class_count[k] += b.class_count[k];
  a.shortcut_decided += b.shortcut_decided;
  a.shortcut_rejected += b.shortcut_rejected;
  a.orientation_calls += b.orientation_calls;
  a.predicates += b.predicates;
  a.classify_seconds += b.classify_seconds;
  a.emit_seconds += b.emit_seconds;
}

void PairAssembler::resume(const StreamStart& start) {
  pairs_ = start.pairs_before;
  prev_points_.clear();
  prev_keys_.clear();
  prev_values_.clear();
  prev_first_ = start.global.empty() ? 0 : start.global.front();
  if (start.global.empty()) return;
  // The earlier pair's points as a range of global indices; the ones not given are never named
  // (a pair names only the earlier pair's points on their shared step, which `start` holds).
  const std::size_t span = start.global.back() - prev_first_ + 1;
  prev_points_.assign(span, {});
  prev_keys_.assign(span, {});
  prev_values_.assign(span, 0.0);
  for (std::size_t i = 0; i < start.global.size(); ++i) {
    const std::size_t at = start.global[i] - prev_first_;
    prev_points_[at] = start.points.at(i);
    if (start.keys.size() == start.global.size()) prev_keys_[at] = start.keys[i];
    if (start.values.size() == start.global.size()) prev_values_[at] = start.values[i];
  }
  if (start.keys.size() != start.global.size()) prev_keys_.clear();
  if (start.values.size() != start.global.size()) prev_values_.clear();
}

const PairVolume& PairAssembler::add(const ExtractedPiece& piece) {
  if (piece.start) resume(*piece.start);
  const SimplexMesh4& in = piece.mesh;
  SimplexMesh4& out = pair_.mesh;
  out.points.clear();
  out.keys.clear();
  out.values.clear();
  out.simplices.clear();
  out.simplex_cell = in.simplex_cell;
  out.origin = in.origin;
  pair_.global_point.clear();
  const bool with_keys = in.keys.size() == in.points.size() && prev_keys_.size() == prev_points_.size();
  const bool with_values = in.values.size() == in.points.size() && prev_values_.size() == prev_points_.size();

  // Previous-pair points this pair uses, numbered first, in increasing global index.
  local_of_prev_.assign(prev_points_.size(), 0);
  for (const auto& s : in.simplices)
    for (std::uint32_t g : s) {
      if (g >= piece.first_point) continue;
      if (g < prev_first_ || g - prev_first_ >= prev_points_.size())
        throw std::logic_error("stream_pair_volumes: a simplex of the pair at step " +
                               std::to_string(piece.step) + " names point " + std::to_string(g) +
                               ", older than the previous pair");
      local_of_prev_[g - prev_first_] = 1;
    }
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < prev_points_.size(); ++i) {
    if (!local_of_prev_[i]) continue;
    local_of_prev_[i] = ++next;  // local index + 1
    out.points.push_back(prev_points_[i]);
    if (with_keys) out.keys.push_back(prev_keys_[i]);
    if (with_values) out.values.push_back(prev_values_[i]);
    pair_.global_point.push_back(prev_first_ + i);
  }
  const std::uint32_t new_base = next;
  out.points.insert(out.points.end(), in.points.begin(), in.points.end());
  if (with_keys) out.keys.insert(out.keys.end(), in.keys.begin(), in.keys.end());
  if (with_values) out.values.insert(out.values.end(), in.values.begin(), in.values.end());
  for (std::size_t i = 0; i < in.points.size(); ++i) pair_.global_point.push_back(piece.first_point + i);
  if (!with_keys) out.keys.clear();
  if (!with_values) out.values.clear();

  out.simplices.reserve(in.simplices.size());
  for (const auto& s : in.simplices) {
    std::array<std::uint32_t, 5> l{};
    for (int v = 0; v < 5; ++v)
      l[v] = s[v] >= piece.first_point
                 ? new_base + static_cast<std::uint32_t>(s[v] - piece.first_point)
                 : local_of_prev_[s[v] - prev_first_] - 1;
    out.simplices.push_back(l);
  }

  pair_.step = piece.step;
  pair_.pair_index = pairs_++;
  pair_.values0 = piece.values0;
  pair_.values1 = piece.values1;
  pair_.piece = &piece;

  prev_first_ = piece.first_point;
  prev_points_ = in.points;
  prev_keys_ = in.keys;
  prev_values_ = in.values;
  return pair_;
}

void extract_pieces(const PieceSource& source, const TimeSeries& series, const ExtractTables& tables,
                    const ExtractOptions& options, const ExtractSink& sink, ExtractStats* stats) {
  if (source) source(series, tables, options, sink, stats);
  else extract_interval_volume_streaming(series, tables, options, sink, stats);
}

void stream_pair_volumes(const TimeSeries& series, const GridTables& tables,
                         const ExtractOptions& options, const PairVolumeSink& sink,
                         ExtractStats* stats, const PieceSource& source) {
  check_extract_options(series, options);
  const std::size_t last = std::min(options.last_step, series.step_count() - 1);
  const std::size_t pair_count = last - options.first_step;
  PairAssembler assembler(pair_count);
  extract_pieces(
      source, series, tables.view(), options,
      [&](const ExtractedPiece& piece) { sink(assembler.add(piece)); }, stats);
}

void stream_projection(const TimeSeries& series, const GridTables& tables,
                       const ExtractOptions& extract, const ProjectOptions& project,
                       ProjectionKernel kernel, const ProjectedPairSink& sink,
                       ExtractStats* extract_stats, ProjectStats* total,
                       const PieceSource& source) {
  ProjectedPair out;  // reused pair after pair (see the header)
  ProjectionScratch scratch;
  stream_pair_volumes(
      series, tables, extract,
      [&](const PairVolume& pair) {
        out.volume = &pair;
        project_simplices(pair.mesh, project, kernel, out.tets, scratch, &out.stats);
        if (total) accumulate(*total, out.stats);
        sink(out);
        out.volume = nullptr;
      },
      extract_stats, source);
}

// --- Boundary pieces of a stream ---

namespace {
// A 3-face of a pair on the step it shares with the next pair, held until that pair arrives.
struct CarriedFace {
  std::array<std::uint64_t, 4> global;  // sorted global point indices
  std::uint32_t count = 0;              // simplices of the pair using it
  std::uint32_t simplex = 0;            // the one using it, when count == 1 (pair-local)
  BoundaryFace face{};                  // its face in carried-vertex indices, when count == 1
};
}  // namespace

struct PairBoundaryExtractor::Impl {
  BoundaryClassifier classifier;
  SpaceTimeNode nodes;
  std::size_t first, last;
  std::size_t carried_step = std::numeric_limits<std::size_t>::max();  // the step they lie on
  std::vector<CarriedFace> carried;       // sorted by global
  SimplexMesh4 carried_vertices;          // points, keys, values of the count == 1 faces
  std::vector<std::uint64_t> carried_global;
  PairBoundary out;
  Impl(std::shared_ptr<const Grid> grid, std::size_t first_step, std::size_t last_step,
       double alpha, double beta)
      : classifier(grid, first_step, last_step, alpha, beta),
        nodes(static_cast<SpaceTimeNode>(node_count(*grid))),
        first(first_step),
        last(last_step) {}
};

PairBoundaryExtractor::PairBoundaryExtractor(std::shared_ptr<const Grid> grid,
                                             std::size_t first_step, std::size_t last_step,
                                             double alpha, double beta)
    : impl_(std::make_unique<Impl>(std::move(grid), first_step, last_step, alpha, beta)) {}
PairBoundaryExtractor::~PairBoundaryExtractor() = default;
const BoundaryClassifier& PairBoundaryExtractor::classifier() const { return impl_->classifier; }

const PairBoundary& PairBoundaryExtractor::add(const PairVolume& pair) {
  Impl& m = *impl_;
  const SimplexMesh4& mesh = pair.mesh;
  if (mesh.keys.size() != mesh.points.size())
    throw std::logic_error("PairBoundaryExtractor: the pair at step " + std::to_string(pair.step) +
                           " has no vertex keys");
  const std::size_t k = pair.step;
  const bool lower_shared = k > m.first && m.carried_step == k;
  const bool upper_shared = k + 1 < m.last;
  auto on_step = [&](const FacetRecord& f, std::size_t step) {
    for (std::uint32_t v : f.v) {
      const VertexKey& key = mesh.keys[v];
      if (key.a / m.nodes != step || key.b / m.nodes != step) return false;
    }
    return true;
  };
  auto global_of = [&](const FacetRecord& f) {
    std::array<std::uint64_t, 4> g;
    for (int i = 0; i < 4; ++i) g[i] = pair.global_point[f.v[i]];
    std::sort(g.begin(), g.end());
    return g;
  };

  // Made and freed per pair: a buffer kept across pairs would be live during the next pair's
  // extraction and raise the peak (measured: +27 MB at 48^3).
  const std::vector<FacetRecord> facets = sorted_facets(mesh);
  std::vector<std::pair<std::uint32_t, std::int8_t>> once;  // (simplex, opposite) of this pair
  std::vector<char> matched(m.carried.size(), 0);
  std::vector<CarriedFace> next;
  SimplexMesh4 next_vertices;
  std::vector<std::uint64_t> next_global;
  std::unordered_map<std::uint32_t, std::uint32_t> next_index;  // pair-local -> carried vertex
  for (std::size_t i = 0; i < facets.size();) {
    std::size_t j = i + 1;
    while (j < facets.size() && facets[j].same_face(facets[i])) ++j;
    const FacetRecord& f = facets[i];
    const auto count = static_cast<std::uint32_t>(j - i);
    if (lower_shared && on_step(f, k)) {
      // Counted with the previous pair's uses of the same face, as the whole volume does.
      const auto g = global_of(f);
      const auto it = std::lower_bound(
          m.carried.begin(), m.carried.end(), g,
          [](const CarriedFace& c, const std::array<std::uint64_t, 4>& x) { return c.global < x; });
      std::uint32_t before = 0;
      if (it != m.carried.end() && it->global == g) {
        before = it->count;
        matched[static_cast<std::size_t>(it - m.carried.begin())] = 1;
      }
      if (count + before == 1) once.emplace_back(f.simplex, f.opposite);
    } else if (upper_shared && on_step(f, k + 1)) {
      CarriedFace c;
      c.global = global_of(f);
      c.count = count;
      if (count == 1) {
        c.simplex = f.simplex;
        c.face = boundary_face(mesh.simplices[f.simplex], f.opposite);
        for (std::uint32_t& v : c.face.v) {
          auto [at, inserted] =
              next_index.try_emplace(v, static_cast<std::uint32_t>(next_vertices.points.size()));
          if (inserted) {
            next_vertices.points.push_back(mesh.points[v]);
            next_vertices.keys.push_back(mesh.keys[v]);
            next_vertices.values.push_back(mesh.values.empty() ? 0.0 : mesh.values[v]);
            next_global.push_back(pair.global_point[v]);
          }
          v = at->second;
        }
      }
      next.push_back(c);
    } else if (count == 1) {
      once.emplace_back(f.simplex, f.opposite);
    }
    i = j;
  }
  std::sort(once.begin(), once.end());  // simplex order, as extract_boundary_pieces

  // The previous pair's faces on t_k used once there and not at all here come first (their
  // simplices come first in the whole volume), in that pair's simplex order.
  std::vector<const CarriedFace*> held;
  for (std::size_t c = 0; c < m.carried.size(); ++c)
    if (!matched[c] && m.carried[c].count == 1) held.push_back(&m.carried[c]);
  std::sort(held.begin(), held.end(), [](const CarriedFace* a, const CarriedFace* b) {
    return a->simplex != b->simplex ? a->simplex < b->simplex : a->face.opposite < b->face.opposite;
  });
  const auto base = static_cast<std::uint32_t>(mesh.points.size());
  std::vector<BoundaryFace> faces;
  faces.reserve(held.size() + once.size());
  for (const CarriedFace* c : held) {
    BoundaryFace f = c->face;
    for (std::uint32_t& v : f.v) v += base;
    faces.push_back(f);
  }
  for (const auto& [s, o] : once) faces.push_back(boundary_face(mesh.simplices[s], o));

  BoundaryPointSources sources;
  PairBoundary& out = m.out;
  out.volume = &pair;
  out.pieces = boundary_pieces_of_faces(BoundaryVertices{mesh, &m.carried_vertices}, faces,
                                        m.classifier, &sources);
  auto to_global = [&](const std::vector<std::uint32_t>& from, std::vector<std::uint64_t>& to) {
    to.clear();
    to.reserve(from.size());
    for (std::uint32_t v : from) to.push_back(v < base ? pair.global_point[v] : m.carried_global[v - base]);
  };
  BoundaryGlobalPoints& g = out.global_point;
  to_global(sources.iso_alpha, g.iso_alpha);
  to_global(sources.iso_beta, g.iso_beta);
  to_global(sources.volume_start, g.volume_start);
  to_global(sources.volume_end, g.volume_end);
  to_global(sources.surface_alpha_start, g.surface_alpha_start);
  to_global(sources.surface_beta_start, g.surface_beta_start);
  to_global(sources.surface_alpha_end, g.surface_alpha_end);
  to_global(sources.surface_beta_end, g.surface_beta_end);

  std::sort(next.begin(), next.end(),
            [](const CarriedFace& a, const CarriedFace& b) { return a.global < b.global; });
  m.carried = std::move(next);
  m.carried_vertices = std::move(next_vertices);
  m.carried_global = std::move(next_global);
  m.carried_step = k + 1;
  return out;
}

void stream_boundary_pieces(const TimeSeries& series, const GridTables& tables,
                            const ExtractOptions& options, const PairBoundarySink& sink,
                            ExtractStats* stats) {
  check_extract_options(series, options);
  const std::size_t last = std::min(options.last_step, series.step_count() - 1);
  PairBoundaryExtractor boundaries(series.grid_ptr(), options.first_step, last, options.alpha,
                                   options.beta);
  stream_pair_volumes(
      series, tables, options, [&](const PairVolume& pair) { sink(boundaries.add(pair)); }, stats);
}

std::size_t slice_pair_step(const TimeSeries& series, const ExtractOptions& options, double c) {
  check_extract_options(series, options);
  const std::size_t first = options.first_step;
  const std::size_t last = std::min(options.last_step, series.step_count() - 1);
  const double t1 = series.time(first), t2 = series.time(last);
  if (!(c >= t1 && c <= t2)) {  // NaN too
    std::ostringstream os;
    os.precision(10);
    os << "time " << c << " outside the volume's time range [" << t1 << ", " << t2 << "]";
    throw InputError("", "--slice", os.str());
  }
  std::size_t k = first;
  while (k + 1 < last && series.time(k + 1) <= c) ++k;
  return k;
}

}  // namespace tviv
