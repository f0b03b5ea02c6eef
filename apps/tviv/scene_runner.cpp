#include "scene_runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "series_arg.hpp"
#include "tviv/core/error.hpp"
#include "tviv/core/grid.hpp"
#include "tviv/geometry/boundary.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/preview.hpp"
#include "tviv/render/auto_tau.hpp"
#include "tviv/render/reference.hpp"

namespace tviv::cli {

using namespace tviv::render;
using Clock = std::chrono::steady_clock;

namespace {

class StageTimer {
 public:
  StageTimer(std::vector<StageTime>& stages, std::string name)
      : stages_(stages), name_(std::move(name)), t0_(Clock::now()) {}
  void done(std::string detail = {}) {
    stages_.push_back({name_, std::chrono::duration<double>(Clock::now() - t0_).count(),
                       std::move(detail)});
  }

 private:
  std::vector<StageTime>& stages_;
  std::string name_;
  Clock::time_point t0_;
};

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

struct Layer {
  VolumeBoundary which;
  int priority;  // higher is drawn in front
};

}  // namespace

SceneRunResult run_scene(const Scene& scene, const SceneRunOptions& options) {
  SceneRunResult res;
  const bool compare = options.compare || scene.reference;
  const bool draw_pt = !options.reference_only;
  const bool draw_ref = options.reference_only || compare;

  // Open the series and take the scene's steps.
  StageTimer open_t(res.stages, "open");
  SeriesArgs args;
  args.data = scene.data;
  args.array = scene.array;
  args.steps = std::to_string(scene.first_step) + ":" + std::to_string(scene.last_step);
  const TimeSeries series = open_series_arg(args);
  std::vector<double> times;
  for (std::size_t k = 0; k < series.step_count(); ++k) times.push_back(series.time(k));
  open_t.done(std::to_string(series.step_count()) + " steps, " +
              std::to_string(node_count(series.grid())) + " nodes");

  GridTables tables;
  if (!scene.preview) {
    StageTimer table_t(res.stages, "table");
    tables = make_grid_tables(series.grid());
    table_t.done(tables.kind == CellKind::Tetrahedron ? "prism (tet x time)" : "4-cube (lazy)");
  }

  const ProjectionFrame frame = make_projection_frame(scene.projection_direction);
  ThickTetMesh thick;
  SimplexMesh4 simplices;
  if (scene.preview) {
    // Approximate by construction (geometry/preview.hpp): no extraction, no projection.
    if (!frame.along_t())
      throw InputError("", "effects", "preview is the projection along t: drop projection_direction");
    StageTimer preview_t(res.stages, "preview");
    thick = preview_volume(series.grid(), time_in_interval(series, scene.alpha, scene.beta));
    res.counts["tets"] = thick.tets.size();
    res.counts["approximate"] = "preview: each node's time in [alpha, beta] as dt, linear over cells";
    preview_t.done("APPROXIMATE: node time-in-interval emission volume, " +
                   std::to_string(thick.tets.size()) + " tetrahedra");
  } else {
    StageTimer extract_t(res.stages, "extract");
    ExtractStats es;
    simplices = extract_interval_volume(series, tables.view(), interval_options(scene.alpha, scene.beta), &es);
    res.counts["simplices"] = simplices.simplices.size();
    extract_t.done(std::to_string(simplices.simplices.size()) + " 4-simplices");
  }
  if (scene.volume && !scene.preview) {
    StageTimer project_t(res.stages, "project");
    ProjectStats ps;
    thick = project_simplices(simplices, projection_options(series.grid(), scene.projection_direction),
                              ProjectionKernel::filtered, &ps);
    res.counts["tets"] = thick.tets.size();
    project_t.done(std::to_string(thick.tets.size()) + " tetrahedra");
  }

  BoundaryPieces pieces;
  std::vector<TetMesh3> projected_iso(2);
  if (scene.needs_boundaries()) {
    StageTimer boundary_t(res.stages, "boundaries");
    BoundaryClassifier classifier(series.grid_ptr(), 0, series.step_count() - 1, scene.alpha,
                                  scene.beta);
    pieces = extract_boundary_pieces(simplices, classifier);
    for (VolumeBoundary b : scene.volumetric_boundaries) {
      if (b == VolumeBoundary::iso_alpha) projected_iso[0] = project_tets4(pieces.iso_alpha, frame);
      if (b == VolumeBoundary::iso_beta) projected_iso[1] = project_tets4(pieces.iso_beta, frame);
    }
    res.counts["boundary_facets"] = pieces.boundary_facets;
    boundary_t.done(std::to_string(pieces.boundary_facets) + " boundary facets");
  }

  // Framing: the grid's box (projected along the scene's direction when that is not t), or with
  // camera.frame "volume" the box of what is drawn.
  const auto gb = grid_bounds(series.grid());
  std::array<double, 3> lo = gb[0], hi = gb[1];
  if (!frame.along_t()) {
    lo.fill(1e300), hi.fill(-1e300);
    for (int i = 0; i < 16; ++i) {
      const std::array<double, 4> c = {i & 1 ? gb[1][0] : gb[0][0], i & 2 ? gb[1][1] : gb[0][1],
                                       i & 4 ? gb[1][2] : gb[0][2], i & 8 ? times.back() : times.front()};
      const auto p = frame.project(c);
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
    }
  }
  if (scene.camera.frame == Framing::volume) {
    // The box of what the scene draws (the grid's box when that is empty).
    std::array<double, 3> dlo, dhi;
    dlo.fill(1e300), dhi.fill(-1e300);
    auto add = [&](const auto& points) {
      for (const auto& p : points)
        for (int k = 0; k < 3; ++k) dlo[k] = std::min(dlo[k], p[k]), dhi[k] = std::max(dhi[k], p[k]);
    };
    if (scene.volume) add(world_points(thick));  // world coordinates, as the camera's
    const TriMesh3* drawn_surfaces[4] = {&pieces.surface_alpha_start, &pieces.surface_beta_start,
                                         &pieces.surface_alpha_end, &pieces.surface_beta_end};
    for (SurfaceBoundary b : scene.boundary_surfaces) add(world_points(*drawn_surfaces[int(b)]));
    for (VolumeBoundary b : scene.volumetric_boundaries)
      add(world_points(b == VolumeBoundary::iso_alpha   ? projected_iso[0]
                       : b == VolumeBoundary::iso_beta  ? projected_iso[1]
                       : b == VolumeBoundary::volume_start ? pieces.volume_start
                                                           : pieces.volume_end));
    if (dlo[0] <= dhi[0]) lo = dlo, hi = dhi;
  }
  const Camera camera = scene_camera(scene, lo, hi);
  const double diagonal = std::hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
  const double span = times.back() - times.front();
  // "auto": the median covered pixel of a small estimate (render/auto_tau.hpp: tetrahedron masses
  // splatted, or the CPU reference with "auto-reference") reaches opacity 0.85, or 0.5
  // when boundary surfaces are drawn with the volume (so that they show through it; see
  // auto_tau.hpp); the box rule 50 / (diagonal x span) only when nothing is covered.
  double tau = scene.tau;
  if (!(tau > 0)) {
    tau = 0;
    if (scene.volume) {
      StageTimer auto_t(res.stages, "auto_tau");
      AutoTauOptions o;
      o.rule = scene.tau_reference ? AutoTauRule::reference : AutoTauRule::splat;
      o.target_opacity = scene.boundary_surfaces.empty() ? 0.85 : 0.5;
      tau = auto_tau(thick, camera, o);
      auto_t.done(std::string("median covered pixel of a ") +
                  (scene.tau_reference ? "reference" : "mass-splat") + " estimate at opacity " +
                  std::string(scene.boundary_surfaces.empty() ? "0.85" : "0.5"));
    }
    if (!(tau > 0)) tau = 50.0 / (diagonal * (span > 0 ? span : 1.0));
  }
  res.counts["tau"] = tau;

  // Draw lists: the volume with its surfaces; the volumetric boundaries as layers.
  DrawList volume_list;
  volume_list.variant = scene.variant;
  volume_list.classification = scene.classification;
  volume_list.compositing = scene.maximum_intensity ? Compositing::maximum : Compositing::additive;
  if (scene.volume) volume_list.volumes.push_back({&thick, tau, scene_colour_map(scene, times)});
  const TriMesh3* surfaces[4] = {&pieces.surface_alpha_start, &pieces.surface_beta_start,
                                 &pieces.surface_alpha_end, &pieces.surface_beta_end};
  const double surface_depth = -std::log(1.0 - scene.surface_opacity);
  for (SurfaceBoundary b : scene.boundary_surfaces)
    volume_list.surfaces.push_back(
        {surfaces[int(b)], scene.surface_colours[int(b)], surface_depth});
  std::size_t surface_triangles = 0;
  for (const auto& s : volume_list.surfaces) surface_triangles += s.mesh->triangles.size();
  if (!volume_list.surfaces.empty()) res.counts["surface_triangles"] = surface_triangles;

  std::vector<ThickTetMesh> layer_meshes;
  std::vector<Layer> layers;
  for (VolumeBoundary b : scene.volumetric_boundaries) {
    const TetMesh3& m = b == VolumeBoundary::iso_alpha   ? projected_iso[0]
                        : b == VolumeBoundary::iso_beta  ? projected_iso[1]
                        : b == VolumeBoundary::volume_start ? pieces.volume_start
                                                            : pieces.volume_end;
    layer_meshes.push_back(unit_thickness(m));
    // Priority by time (the paper brings the later step forward): end > start > iso surfaces.
    const int priority = b == VolumeBoundary::volume_end     ? 3
                         : b == VolumeBoundary::volume_start ? 2
                         : b == VolumeBoundary::iso_beta     ? 1
                                                             : 0;
    layers.push_back({b, priority});
  }
  if (!layers.empty()) {
    nlohmann::json lc;
    for (std::size_t i = 0; i < layers.size(); ++i) lc[to_string(layers[i].which)] = layer_meshes[i].tets.size();
    res.counts["boundary_tets"] = lc;
  }
  // Layers have a constant colour: tau per unit length chosen like the volume's, over dt = 1.
  // With tau "auto" the same percentile rule as the volume's (over dt = 1), the smallest over the
  // layers so that none saturates; an explicit tau keeps the box rule.
  double layer_tau = 0;
  if (!(scene.tau > 0) && !layers.empty()) {
    StageTimer auto_t(res.stages, "auto_tau_boundaries");
    AutoTauOptions o;
    o.rule = scene.tau_reference ? AutoTauRule::reference : AutoTauRule::splat;
    o.ignore_dt = true;
    for (const ThickTetMesh& m : layer_meshes) {
      const double t = auto_tau(m, camera, o);
      if (t > 0) layer_tau = layer_tau > 0 ? std::min(layer_tau, t) : t;
    }
    auto_t.done("median covered pixel of each layer at opacity 0.85, smallest");
  }
  if (!(layer_tau > 0)) layer_tau = 4.0 / diagonal;
  res.counts["boundary_tau"] = layer_tau;
  // A layer has dt = 1, where plain PT (tau dz) is already exact; the ray variant computes the
  // same length and is the faster path with the geometry shader (bench/RESULTS.md, Rendering).
  const PtVariant layer_variant = scene.classification == PtClassification::geometry_shader
                                      ? PtVariant::ray
                                      : PtVariant::plain;
  auto layer_list = [&](std::size_t i) {
    DrawList l;
    l.variant = layer_variant;
    l.classification = scene.classification;
    l.volumes.push_back({&layer_meshes[i], layer_tau,
                         ColorMap::constant(scene.boundary_colours[int(layers[i].which)])});
    return l;
  };
  auto order_layers = [&] {
    std::vector<std::size_t> order(layers.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return layers[a].priority > layers[b].priority;
    });
    return order;
  };

  // Renders everything with one back end; returns the display image.
  auto draw = [&](bool reference, const std::string& prefix) {
    ImageF volume_display;
    const bool have_volume_list = !volume_list.volumes.empty() || !volume_list.surfaces.empty();
    std::unique_ptr<GlRenderer> gl;
    if (!reference) {
      StageTimer ctx_t(res.stages, prefix + "gl_context");
      gl = std::make_unique<GlRenderer>(camera.width, camera.height);
      res.gl = gl->info();
      ctx_t.done(res.gl.version + " / " + res.gl.renderer);
    }
    auto render_list = [&](const DrawList& l) {
      return reference ? render_reference(l, camera) : gl->render(l, camera);
    };
    if (have_volume_list) {
      StageTimer t(res.stages, prefix + (scene.volume ? "render_volume" : "render_surfaces"));
      volume_display = tone_map(render_list(volume_list));
      t.done(std::string(to_string(volume_list.compositing)) + ", " +
             (reference ? std::string("reference")
                        : std::string(to_string(volume_list.variant)) + ", " +
                              to_string(volume_list.classification)));
    }
    if (layers.empty()) return volume_display;
    ImageF layered;
    if (scene.priority_sort) {
      StageTimer t(res.stages, prefix + "render_boundaries");
      std::vector<ImageF> displays;
      for (std::size_t i : order_layers()) {
        const ImageF depth = render_list(layer_list(i));
        displays.push_back(tone_map_constant(depth, scene.boundary_colours[int(layers[i].which)].data()));
      }
      t.done(std::to_string(layers.size()) + " layers");
      StageTimer s(res.stages, prefix + "priority_sort");
      layered = composite_over(displays);
      s.done("over, front to back by priority");
    } else {
      StageTimer t(res.stages, prefix + "render_boundaries");
      DrawList all;
      all.variant = layer_variant;
      all.classification = scene.classification;
      for (std::size_t i = 0; i < layers.size(); ++i) all.volumes.push_back(layer_list(i).volumes[0]);
      layered = tone_map(render_list(all));
      t.done(std::to_string(layers.size()) + " layers, additive");
    }
    if (volume_display.width == 0) return layered;
    return composite_over({layered, volume_display});
  };

  if (draw_pt) res.display = draw(false, "");
  if (draw_ref) {
    ImageF ref = draw(true, "reference_");
    if (options.reference_only) res.display = ref;
    else res.reference_display = ref;
  }
  if (compare && draw_pt) {
    StageTimer t(res.stages, "compare");
    const ImageMetrics m = compare_images(res.display, res.reference_display, -1);
    res.difference = difference_image(res.display, res.reference_display, 10.0f);
    res.metrics = {{"max_abs", m.max_abs}, {"rmse", m.rmse}, {"psnr_db", m.psnr_db},
                   {"worst_pixel", {m.worst_x, m.worst_y}}};
    t.done("display images, all channels");
  }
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
  if (!result.metrics.empty()) j["metrics"] = result.metrics;
  if (!result.gl.version.empty())
    j["gl"] = {{"version", result.gl.version}, {"renderer", result.gl.renderer}};
  return j;
}

}  // namespace tviv::cli
