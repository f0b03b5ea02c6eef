#include "scene_runner.hpp"

#include <cmath>
#include <functional>
#include <memory>

#include "scene_canvas.hpp"
#include "scene_framing.hpp"
#include "scene_layers.hpp"
#include "scene_tau.hpp"
#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/grid.hpp"
#include "tviv/core/progress.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/preview.hpp"
#include "tviv/render/legend.hpp"

namespace tviv::cli {

using namespace tviv::render;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void check_scene_series(const TimeSeries& series) {
  if (series.step_count() < 2)
    throw InputError(series.step_count() ? series.step(0).source : "", "--steps",
                     "rendering needs at least two time steps, the series has " +
                         std::to_string(series.step_count()));
}

// The scene's series and steps (every step unless the scene names them).
TimeSeries open_scene_series(const Scene& scene, const SeriesArgs& options, StageLog& log) {
  auto t = log.time("open");
  SeriesArgs args = options;
  args.data = scene.data;
  args.array = scene.array;
  args.steps.clear();
  if (!scene.all_steps())
    args.steps = std::to_string(scene.first_step) + ":" + std::to_string(scene.last_step);
  TimeSeries series = open_series_arg(args);
  check_scene_series(series);
  t.done(std::to_string(series.step_count()) + " steps, " +
         std::to_string(node_count(series.grid())) + " nodes");
  return series;
}

std::vector<double> step_times(const TimeSeries& series) {
  std::vector<double> times;
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  return times;
}

// A 3-manifold in 4D (time-varying isosurface) projected along the scene's direction.
TetMesh3 project_tets4(const TetMesh4& mesh, const ProjectionFrame& frame) {
  TetMesh3 out;
  out.origin = frame.project({mesh.origin[0], mesh.origin[1], mesh.origin[2], 0.0});
  out.points.reserve(mesh.points.size());
  for (const auto& p : mesh.points) {
    out.points.push_back(frame.project(p));
    out.t.push_back(p[3]);
  }
  out.f.assign(mesh.points.size(), 0.0);
  out.tets = mesh.tets;
  return out;
}

void append_triangles(TriMesh3& all, const TriMesh3& part) {
  all.origin = part.origin;
  const auto base = static_cast<std::uint32_t>(all.points.size());
  all.points.insert(all.points.end(), part.points.begin(), part.points.end());
  all.t.insert(all.t.end(), part.t.begin(), part.t.end());
  all.f.insert(all.f.end(), part.f.begin(), part.f.end());
  for (auto tri : part.triangles) all.triangles.push_back({tri[0] + base, tri[1] + base, tri[2] + base});
}

// The boundary effects: the layers drawn piece by piece as their pieces come (their tau
// estimated in the same pass), the surfaces kept (they lie on the first and last steps only)
// and drawn once at the end.
class SceneBoundaries {
 public:
  SceneBoundaries(const Scene& scene, const ProjectionFrame& frame, const std::vector<Layer>& layers,
                  LayerTau& tau, std::vector<std::unique_ptr<SceneCanvas>>& canvases, StageLog& log)
      : scene_(scene), frame_(frame), layers_(layers), tau_(tau), canvases_(canvases), log_(log),
        layer_tets_(layers.size(), 0) {}

  void add(const BoundaryPieces& pieces) {
    facets_ += pieces.boundary_facets;
    const TriMesh3* surfaces[4] = {&pieces.surface_alpha_start, &pieces.surface_beta_start,
                                   &pieces.surface_alpha_end, &pieces.surface_beta_end};
    for (SurfaceBoundary b : scene_.boundary_surfaces) append_triangles(surfaces_[int(b)], *surfaces[int(b)]);
    for (std::size_t i = 0; i < layers_.size(); ++i) {
      const VolumeBoundary b = layers_[i].which;
      const ThickTetMesh piece = unit_thickness(
          b == VolumeBoundary::iso_alpha   ? project_tets4(pieces.iso_alpha, frame_)
          : b == VolumeBoundary::iso_beta  ? project_tets4(pieces.iso_beta, frame_)
          : b == VolumeBoundary::volume_start ? pieces.volume_start
                                              : pieces.volume_end);
      layer_tets_[i] += piece.tets.size();
      if (tau_.estimating()) {
        auto t = log_.time("auto_tau_boundaries");
        tau_.add(i, piece);
        t.done("median covered pixel of each layer at opacity 0.85, smallest");
      }
      const DrawList list = layer_list(scene_, layers_[i], piece);
      for (auto& c : canvases_) c->draw_layer(layer_image(scene_, i), list);
    }
  }

  void finish(nlohmann::json& counts, StageLog& log) {
    if (!scene_.needs_boundaries()) return;
    counts["boundary_facets"] = facets_;
    log.detail("boundaries", std::to_string(facets_) + " boundary facets, pair by pair");
    const double depth = -std::log(1.0 - scene_.surface_opacity);
    std::vector<SurfaceItem> items;
    std::size_t triangles = 0;
    for (SurfaceBoundary b : scene_.boundary_surfaces) {
      items.push_back({&surfaces_[int(b)], scene_.surface_colours[int(b)], depth});
      triangles += surfaces_[int(b)].triangles.size();
    }
    if (!items.empty()) counts["surface_triangles"] = triangles;
    for (auto& c : canvases_) c->draw_surfaces(items);
    if (!layers_.empty()) {
      nlohmann::json lc;
      for (std::size_t i = 0; i < layers_.size(); ++i) lc[to_string(layers_[i].which)] = layer_tets_[i];
      counts["boundary_tets"] = lc;
    }
  }

 private:
  const Scene& scene_;
  const ProjectionFrame& frame_;
  const std::vector<Layer>& layers_;
  LayerTau& tau_;
  std::vector<std::unique_ptr<SceneCanvas>>& canvases_;
  StageLog& log_;
  std::uint64_t facets_ = 0;
  TriMesh3 surfaces_[4];
  std::vector<std::size_t> layer_tets_;
};

// The stream: per step pair, extract; project and draw (when the scene draws the volume); its
// boundary pieces (when an effect needs them); then drop it. Stage times summed over the pairs.
void stream_scene(const Scene& scene, const TimeSeries& series, bool show_progress,
                  const PieceSource& source, const std::function<void()>& on_pair,
                  const std::function<void(const ThickTetMesh&)>& draw_volume,
                  SceneBoundaries& boundaries, StageLog& log, nlohmann::json& counts) {
  auto t = log.time("table");
  const GridTables tables = make_grid_tables(series.grid());
  t.done(tables.kind == CellKind::Tetrahedron ? "prism (tet x time)" : "4-cube (lazy)");
  const ExtractOptions eo = interval_options(scene.alpha, scene.beta);
  ExtractStats es;
  std::uint64_t simplices = 0, tets = 0;
  double sink_seconds = 0, project_seconds = 0;
  Progress progress("render", series.step_count() - 1, show_progress);
  // The boundary effects take each pair's boundary pieces as it comes (pipeline.hpp).
  std::unique_ptr<PairBoundaryExtractor> boundary_pieces;
  if (scene.needs_boundaries())
    boundary_pieces = std::make_unique<PairBoundaryExtractor>(
        series.grid_ptr(), 0, series.step_count() - 1, scene.alpha, scene.beta);
  auto take_pair = [&](const PairVolume& pair) {
    simplices += pair.mesh.simplices.size();
    if (!boundary_pieces) return;
    auto b = log.time("boundaries");
    const PairBoundary& pb = boundary_pieces->add(pair);
    b.done();
    boundaries.add(pb.pieces);
  };
  if (scene.volume) {
    // The canvases and the tau estimate read points, t, dt, f and tets: the tetrahedra's
    // provenance (tet_class, tet_source) is not made.
    ProjectOptions po = projection_options(series.grid(), scene.projection_direction);
    po.tet_provenance = false;
    stream_projection(
        series, tables, eo, po, ProjectionKernel::filtered,
        [&](const ProjectedPair& p) {
          const auto t0 = Clock::now();
          project_seconds += p.stats.classify_seconds + p.stats.emit_seconds;
          tets += p.tets.tets.size();
          draw_volume(p.tets);
          take_pair(*p.volume);
          progress.advance();
          if (on_pair) on_pair();
          sink_seconds += since(t0);
        },
        &es, nullptr, source);
  } else {
    stream_pair_volumes(
        series, tables, eo,
        [&](const PairVolume& pair) {
          const auto t0 = Clock::now();
          take_pair(pair);
          progress.advance();
          if (on_pair) on_pair();
          sink_seconds += since(t0);
        },
        &es, source);
  }
  log.add("extract", es.total_seconds - sink_seconds - project_seconds);
  log.detail("extract", std::to_string(simplices) + " 4-simplices, " +
                            std::to_string(series.step_count() - 1) + " step pairs");
  counts["simplices"] = simplices;
  counts["pairs"] = series.step_count() - 1;
  if (scene.volume) {
    log.add("project", project_seconds);
    log.detail("project", std::to_string(tets) + " tetrahedra");
    counts["tets"] = tets;
  }
}

}  // namespace

namespace {

// Everything after opening the series.
void run_opened_scene(const Scene& scene, const TimeSeries& series,
                      const SceneRunOptions& options, SceneRunResult& res, StageLog& log) {
  const bool compare = options.compare || scene.reference;
  const bool draw_pt = !options.reference_only;
  const bool draw_ref = options.reference_only || compare;
  res.warnings = series.warnings();
  check_scene_colours(scene, series.step_count());
  const ColorMap colours = scene_colour_map(scene, step_times(series));
  const ProjectionFrame frame = make_projection_frame(scene.projection_direction);

  ThickTetMesh preview;
  if (scene.preview) {
    // Approximate by construction (geometry/preview.hpp): no extraction, no projection.
    if (!frame.along_t())
      throw InputError("", "effects", "preview is the projection along t: drop projection_direction");
    auto t = log.time("preview");
    preview = preview_volume(series.grid(), time_in_interval(series, scene.alpha, scene.beta));
    res.counts["tets"] = preview.tets.size();
    res.counts["approximate"] = "preview: each node's time in [alpha, beta] as dt, linear over cells";
    t.done("APPROXIMATE: node time-in-interval emission volume, " +
           std::to_string(preview.tets.size()) + " tetrahedra");
  }

  const SceneFraming framing = frame_scene(scene, series, frame, scene.preview ? &preview : nullptr, log);
  const Camera& camera = framing.camera;
  const std::vector<Layer> layers = scene_layers(scene);
  std::vector<std::unique_ptr<SceneCanvas>> canvases;
  if (draw_pt)
    canvases.push_back(std::make_unique<SceneCanvas>(scene, camera, false,
                                                     layer_image_count(scene, layers), log, &res.gl));
  if (draw_ref)
    canvases.push_back(std::make_unique<SceneCanvas>(scene, camera, true,
                                                     layer_image_count(scene, layers), log, nullptr));
  if (options.share_canvas)
    for (std::size_t i = 0; i < canvases.size(); ++i) options.share_canvas(i, *canvases[i]);
  VolumeTau tau(scene, camera, framing.diagonal, framing.span);
  LayerTau layer_tau(scene, camera, framing.diagonal, layers.size());
  SceneBoundaries boundaries(scene, frame, layers, layer_tau, canvases, log);

  // One piece of the volume: into the tau estimate and onto every canvas, at the draw tau.
  auto draw_volume = [&](const ThickTetMesh& piece) {
    if (tau.estimating()) {
      auto t = log.time("auto_tau");
      tau.add(piece);
      t.done(tau.detail());
    }
    for (auto& c : canvases) c->draw_volume(piece, colours, tau.draw_tau());
  };

  if (scene.preview) draw_volume(preview);
  else stream_scene(scene, series, options.progress, options.source, options.on_pair, draw_volume,
                    boundaries, log, res.counts);
  if (options.after_stream) options.after_stream(canvases, res.counts);
  boundaries.finish(res.counts, log);

  if (tau.from_image() && !canvases.empty()) {
    // The image rule: the frame just drawn at tau 1 is the estimate (PT's when drawn, so that a
    // compared reference image gets the same tau).
    auto t = log.time("auto_tau");
    const ImageF drawn = canvases.front()->volume_depth();
    res.counts["tau"] = tau.finish(&drawn);
    t.done(tau.detail());
  } else {
    res.counts["tau"] = tau.finish();
  }
  res.counts["boundary_tau"] = layer_tau.finish();
  std::vector<ImageF> displays;
  for (auto& c : canvases) displays.push_back(c->finish(layers, tau.scale(), layer_tau.tau()));
  if (draw_pt) res.display = std::move(displays.front());
  if (draw_ref) {
    if (options.reference_only) res.display = std::move(displays.back());
    else res.reference_display = std::move(displays.back());
  }
  if (compare && draw_pt) {
    auto t = log.time("compare");
    const ImageMetrics m = compare_images(res.display, res.reference_display, -1);
    res.difference = difference_image(res.display, res.reference_display, 10.0f);
    res.metrics = {{"max_abs", m.max_abs}, {"rmse", m.rmse}, {"psnr_db", m.psnr_db},
                   {"worst_pixel", {m.worst_x, m.worst_y}}};
    t.done("display images, all channels");
  }
  // After the comparison: the legend is the same on both images and no part of the render.
  if (scene.legend) {
    draw_time_legend(res.display, colours);
    if (res.reference_display.width > 0) draw_time_legend(res.reference_display, colours);
  }
}

}  // namespace

SceneRunResult run_scene(const Scene& scene, const SceneRunOptions& options) {
  SceneRunResult res;
  StageLog log(res.stages);
  const TimeSeries series = open_scene_series(scene, options.series, log);
  run_opened_scene(scene, series, options, res, log);
  return res;
}

SceneRunResult run_scene(const Scene& scene, const TimeSeries& series,
                         const SceneRunOptions& options) {
  SceneRunResult res;
  StageLog log(res.stages);
  check_scene_series(series);
  run_opened_scene(scene, series, options, res, log);
  return res;
}

nlohmann::json scene_report(const Scene& scene, const SceneRunResult& result) {
  nlohmann::json j;
  j["scene"] = scene_to_json(scene);
  j["stages"] = nlohmann::json::array();
  double total = 0;
  for (const auto& s : result.stages) {
    j["stages"].push_back({{"name", s.name}, {"seconds", s.seconds}, {"detail", s.detail}});
    total += s.seconds;
  }
  j["total_seconds"] = total;
  j["counts"] = result.counts;
  j["warnings"] = result.warnings;
  if (!result.metrics.empty()) j["metrics"] = result.metrics;
  if (!result.gl.version.empty())
    j["gl"] = {{"version", result.gl.version}, {"renderer", result.gl.renderer}};
  return j;
}

}  // namespace tviv::cli
