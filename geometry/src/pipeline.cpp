#include "tviv/geometry/pipeline.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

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

const PairVolume& PairAssembler::add(const ExtractedPiece& piece) {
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

void stream_pair_volumes(const TimeSeries& series, const GridTables& tables,
                         const ExtractOptions& options, const PairVolumeSink& sink,
                         ExtractStats* stats) {
  check_extract_options(series, options);
  const std::size_t last = std::min(options.last_step, series.step_count() - 1);
  const std::size_t pair_count = last - options.first_step;
  PairAssembler assembler(pair_count);
  extract_interval_volume_streaming(
      series, tables.view(), options,
      [&](const ExtractedPiece& piece) { sink(assembler.add(piece)); }, stats);
}

void stream_projection(const TimeSeries& series, const GridTables& tables,
                       const ExtractOptions& extract, const ProjectOptions& project,
                       ProjectionKernel kernel, const ProjectedPairSink& sink,
                       ExtractStats* extract_stats, ProjectStats* total) {
  stream_pair_volumes(
      series, tables, extract,
      [&](const PairVolume& pair) {
        ProjectedPair out;
        out.volume = &pair;
        out.tets = project_simplices(pair.mesh, project, kernel, &out.stats);
        if (total) accumulate(*total, out.stats);
        sink(out);
      },
      extract_stats);
}

}  // namespace tviv
