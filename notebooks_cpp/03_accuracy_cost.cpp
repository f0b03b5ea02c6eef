// Notebook 3: what accuracy costs in time. Side by side in one run: the projection classifiers,
// the table kernels, the renderer's variants against the reference integrator, and Table 1
// against Table 2; one plot of error against time per family.
#include <cmath>
#include <memory>
#include <random>

#include "notebook.hpp"
#include "pipeline.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/extract.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/geometry/polytope.hpp"
#include "tviv/geometry/preview.hpp"
#include "tviv/geometry/project.hpp"
#include "tviv/geometry/table_generation.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"
#include "tviv/render/reference.hpp"
#include "tviv/validate/table_checks.hpp"
#include "tviv/validate/thickness.hpp"

using namespace tviv;
using namespace tviv::notebook;

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "03_accuracy_cost", "What accuracy costs in time");
  std::vector<Report::Point> render_points;  // (time, error) per renderer variant

  // ---- 1. Projection classifiers --------------------------------------------------------------
  report.heading("Projection classifiers");
  TimeSeries series;
  std::string data_name;
  if (report.has_data("viscous-fingers/data.csv") && !options.quick) {
    series = open_series({report.data("viscous-fingers/data.csv").string()}).slice(0, 1);
    data_name = "viscous fingers steps 1-2, [20, 40]";
  } else {
    if (!options.quick) report.skipped("viscous fingers (real data absent): the synthetic blobs instead");
    SyntheticOptions so;
    so.dims = {24, 24, 24};
    series = make_synthetic_series("blobs", so).slice(0, 1);
    data_name = "blobs 24^3 steps 1-2, [20, 40] (synthetic)";
  }
  const SimplexMesh4 full_mesh = extract(series, 20, 40);
  // Exact constructions cost 0.5-1 ms per simplex here: on the full viscous-fingers mesh that is
  // minutes, so every classifier runs on the same deterministic subsample (every k-th simplex),
  // and the fast ones are timed on the whole mesh as well.
  const std::size_t target = options.quick ? 4000 : 40000;
  const std::size_t k = std::max<std::size_t>(1, (full_mesh.simplices.size() + target - 1) / target);
  SimplexMesh4 mesh;
  mesh.origin = full_mesh.origin;
  mesh.points = full_mesh.points;
  mesh.keys = full_mesh.keys;
  mesh.values = full_mesh.values;
  for (std::size_t i = 0; i < full_mesh.simplices.size(); i += k) {
    mesh.simplices.push_back(full_mesh.simplices[i]);
    mesh.simplex_cell.push_back(full_mesh.simplex_cell[i]);
  }
  ProjectOptions base = projection_options(series.grid());
  base.parallel = false;
  ProjectOptions no_shortcut = base;
  no_shortcut.structural_shortcut = false;
  std::vector<SimplexProjection> exact, filtered, shortcut, naive;
  const double t_exact = time_best([&] { exact = classify_simplices<ExactConstructionsKernel>(mesh, no_shortcut); }, 1);
  const std::vector<double> t_fast = time_best_interleaved(
      {[&] { filtered = classify_simplices<FilteredExactKernel>(mesh, no_shortcut); },
       [&] { shortcut = classify_simplices<FilteredExactKernel>(mesh, base); },
       [&] { naive = classify_simplices<NaiveDoubleKernel>(mesh, no_shortcut); }});
  const double t_filtered = t_fast[0], t_shortcut = t_fast[1], t_naive = t_fast[2];
  std::string whole_mesh_text;
  {
    const double nf = double(std::max<std::size_t>(1, full_mesh.simplices.size()));
    std::vector<SimplexProjection> scratch;
    const std::vector<double> f = time_best_interleaved(
        {[&] { scratch = classify_simplices<NaiveDoubleKernel>(full_mesh, no_shortcut); },
         [&] { scratch = classify_simplices<FilteredExactKernel>(full_mesh, no_shortcut); },
         [&] { scratch = classify_simplices<FilteredExactKernel>(full_mesh, base); }});
    const double f_naive = f[0], f_filtered = f[1], f_shortcut = f[2];
    whole_mesh_text = ("On the whole mesh (" + fmt_int(full_mesh.simplices.size()) + " simplices, one "
                "thread): naive " + fmt(1e9 * f_naive / nf, 1) + " ns, filtered exact " +
                fmt(1e9 * f_filtered / nf, 1) + " ns, filtered exact + shortcut " +
                fmt(1e9 * f_shortcut / nf, 1) + " ns per 4-simplex.");
  }
  report.text("Data: " + data_name + ", " + fmt_int(full_mesh.simplices.size()) +
              " 4-simplices, projected along t. **Subsample: every k-th simplex with k = " +
              std::to_string(k) + ", " + fmt_int(mesh.simplices.size()) +
              " simplices** (simplices 0, k, 2k, ... in extraction order), because exact "
              "constructions took " + fmt(1e6 * t_exact / double(std::max<std::size_t>(1, mesh.simplices.size())), 0) +
              " us per simplex in this run (the whole mesh would take about " +
              fmt(t_exact * double(k), 0) + " s). Disagreements are counted "
              "against exact constructions (CGAL Epeck) on the subsample; time is the best of 3 "
              "single-threaded runs, the fast classifiers timed round-robin so that the shared "
              "machine's load hits them alike (1 run for exact constructions).");
  report.text(whole_mesh_text);
  const double n = double(std::max<std::size_t>(1, mesh.simplices.size()));
  auto max_dt_error = [&](const std::vector<SimplexProjection>& p) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) e = std::max(e, std::abs(p[i].dt - exact[i].dt));
    return e;
  };
  report.table({"classifier", "ns per 4-simplex", "ratio to naive", "class differences vs exact",
                "max |dt - dt exact|"},
               {{"naive double", fmt(1e9 * t_naive / n, 1), "1.00",
                 fmt_int(count_classification_differences(naive, exact)), fmt_sci(max_dt_error(naive))},
                {"filtered exact (Epick)", fmt(1e9 * t_filtered / n, 1), fmt(t_filtered / t_naive, 2),
                 fmt_int(count_classification_differences(filtered, exact)), fmt_sci(max_dt_error(filtered))},
                {"filtered exact + structural shortcut", fmt(1e9 * t_shortcut / n, 1),
                 fmt(t_shortcut / t_naive, 2), fmt_int(count_classification_differences(shortcut, exact)),
                 fmt_sci(max_dt_error(shortcut))},
                {"exact constructions (Epeck)", fmt(1e9 * t_exact / n, 1), fmt(t_exact / t_naive, 2), "0 (reference)", "0"}});
  // Plot rows: x = ns per simplex, y = class differences.
  report.scatter("classifiers", "Classifiers: class differences from exact against time",
                 "ns per 4-simplex (log)", "class differences vs exact constructions",
                 {{"naive double", 1e9 * t_naive / n, double(count_classification_differences(naive, exact))},
                  {"filtered + shortcut", 1e9 * t_shortcut / n, double(count_classification_differences(shortcut, exact))},
                  {"filtered exact", 1e9 * t_filtered / n, double(count_classification_differences(filtered, exact))},
                  {"exact constructions", 1e9 * t_exact / n, 0.0}},
                 true);

  // ---- 2. Table kernels ---------------------------------------------------------------------
  report.heading("Table kernels (4-cube interval entries)");
  const int entries = options.quick ? 60 : 400;
  report.text(std::to_string(entries) + " random 4-cube interval cases, generated one by one with "
              "each kernel (one thread), then checked by the per-entry validators (pseudo-manifold, "
              "orientation, boundary, volume) and compared with the filtered exact table.");
  const Polytope cube4 = make_cube(4);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<std::uint64_t> pick(0, case_count(cube4, TableType::interval) - 1);
  std::vector<std::uint64_t> codes(entries);
  for (auto& c : codes) c = pick(rng);
  std::vector<std::vector<std::string>> kernel_rows;
  std::vector<Report::Point> kernel_points;  // (ms per entry, entries failing any check)
  LookupTable reference_table;
  for (TableKernel k : {TableKernel::filtered_exact, TableKernel::exact, TableKernel::naive_double}) {
    EntryGenerator gen(cube4, TableType::interval, k);
    LookupTable t;
    t.type = TableType::interval;
    t.polytope = cube4;
    t.generator = to_string(k);
    t.case_codes = codes;
    const auto t0 = std::chrono::steady_clock::now();
    for (std::uint64_t c : codes) t.entries.push_back(gen.generate(c));
    const double s = seconds_since(t0);
    std::sort(t.case_codes.begin(), t.case_codes.end());
    t.entries.clear();
    for (std::uint64_t c : t.case_codes) t.entries.push_back(gen.generate(c));
    const validate::TableCheckReport e = validate::check_entries(t);
    const validate::TableCheckReport v = validate::check_volumes(t);
    std::string cmp = "(reference)";
    std::uint64_t differ = 0;
    if (k == TableKernel::filtered_exact) reference_table = t;
    else {
      const validate::TableCheckReport c = validate::compare_tables(reference_table, t);
      cmp = c.summary();
      differ = c.failures;
    }
    kernel_points.push_back({to_string(k), 1000 * s / entries, double(std::max({e.failures, v.failures, differ}))});
    kernel_rows.push_back({to_string(k), fmt(entries / s, 0), e.passed ? "pass" : "FAIL: " + e.summary(),
                           v.passed ? "pass" : "FAIL: " + v.summary(), cmp});
  }
  report.table({"kernel", "entries/s", "entry checks", "volume check", "compared with filtered exact"},
               kernel_rows);
  report.scatter("table_kernels", "Table kernels: entries failing a check against time",
                 "ms per entry", "entries failing (max over the checks)", kernel_points);

  // ---- 3. Renderer variants -----------------------------------------------------------------
  report.heading("Renderer variants against the reference integrator");
  std::unique_ptr<render::GlRenderer> gl;
  try {
    gl = std::make_unique<render::GlRenderer>(256, 256);
  } catch (const std::exception& e) {
    report.skipped(std::string("renderer (no OpenGL: ") + e.what() + ")");
  }
  if (gl) {
    const TimeSeries ramp = make_synthetic_series("ramp");
    const SimplexMesh4 rm = extract(ramp, 8, 12);
    const ThickTetMesh tets =
        project_simplices(rm, projection_options(ramp.grid()), ProjectionKernel::filtered);
    const auto b = grid_bounds(ramp.grid());
    std::vector<std::vector<std::string>> rows;
    for (render::Projection proj : {render::Projection::orthographic, render::Projection::perspective}) {
      const render::Camera cam = render::fit_camera(b[0], b[1], {0.35, -0.55, -1.0}, proj, 256, 256);
      render::DrawList list;
      list.volumes.push_back({&tets, 0.05, render::ColorMap::paper({0.0, 1.0})});
      list.variant = render::PtVariant::exact;
      render::ImageF ref;
      const double ref_s = time_best([&] { ref = render::render_reference(list, cam); }, 1);
      const render::ImageF ref_display = render::tone_map(ref);
      const std::vector<render::PtVariant> variants = {render::PtVariant::exact, render::PtVariant::ray,
                                                       render::PtVariant::cheap, render::PtVariant::plain};
      std::vector<render::ImageF> images(variants.size());
      std::vector<std::function<void()>> draws;
      for (std::size_t i = 0; i < variants.size(); ++i) {
        draws.push_back([&, i] {
          render::DrawList l = list;
          l.variant = variants[i];
          images[i] = gl->render(l, cam);
        });
        draws.back()();  // warm-up
      }
      const std::vector<double> times = time_best_interleaved(draws, 2);
      for (std::size_t i = 0; i < variants.size(); ++i) {
        const double s = times[i];
        const render::ImageMetrics m = render::compare_images(render::tone_map(images[i]), ref_display);
        rows.push_back({proj == render::Projection::orthographic ? "orthographic" : "perspective",
                        render::to_string(variants[i]), fmt(1000 * s, 1), fmt_sci(m.max_abs),
                        fmt_sci(m.rmse), std::isfinite(m.psnr_db) ? fmt(m.psnr_db, 1) : "inf"});
        render_points.push_back({std::string(proj == render::Projection::orthographic ? "ortho " : "persp ") +
                                     render::to_string(variants[i]), 1000 * s, m.rmse});
      }
      rows.push_back({proj == render::Projection::orthographic ? "orthographic" : "perspective",
                      "CPU reference", fmt(1000 * ref_s, 1), "0", "0", "inf"});
    }
    report.text("The ramp's " + fmt_int(tets.tets.size()) + " tetrahedra at 256 x 256, additive; "
                "errors are in display values (1 - exp(-depth)) against the reference. `plain` is "
                "PT without dt: it renders a different (wrong) model, so its error is the size of "
                "the mistake.");
    report.table({"camera", "variant", "ms per frame", "max abs error", "RMSE", "PSNR dB"}, rows);
    report.scatter("render_error_vs_time", "Renderer variants: RMSE against frame time",
                   "ms per frame", "RMSE vs the CPU reference (log)", render_points, false, true);
  }

  // ---- 4. Table 1 against Table 2 -----------------------------------------------------------
  report.heading("Table 1 against Table 2 (the constant plate)");
  const TimeSeries plate = make_synthetic_series("constant-plate");
  const SimplexMesh4 pm = extract(plate, 0.5, 1.5);
  const auto cells = fully_inside_cells(plate, 0.5, 1.5);
  std::vector<std::vector<std::string>> t_rows;
  std::vector<Report::Point> t_points;  // (ms, max relative thickness error)
  for (Decomposition d : {Decomposition::table2, Decomposition::table1}) {
    ProjectOptions po = projection_options(plate.grid());
    po.decomposition = d;
    ThickTetMesh tets;
    const double s = time_best([&] { tets = project_simplices(pm, po); });
    const ThicknessReport r = check_constant_thickness(pm, tets, cells);
    t_rows.push_back({d == Decomposition::table2 ? "Table 2 (dt)" : "Table 1 (no dt)",
                      fmt_int(tets.tets.size()), fmt(1000 * s, 2), r.passed ? "pass" : "FAIL",
                      fmt_sci(r.max_relative_error), r.worst.empty() ? "-" : r.worst});
    t_points.push_back({d == Decomposition::table2 ? "Table 2 (dt)" : "Table 1 (no dt)", 1000 * s,
                        std::max(r.max_relative_error, 1e-17)});
  }
  report.table({"decomposition", "tetrahedra", "ms", "constant thickness", "max relative error",
                "worst cell"},
               t_rows);
  report.scatter("table1_vs_table2", "Table 1 against Table 2: thickness error against time",
                 "ms to project the plate", "max relative thickness error (log; 0 drawn at 1e-17)",
                 t_points, false, true);
  // ---- 5. The whole-run preview against the exact render ----------------------------------
  report.heading("The whole-run preview against the exact render");
  if (gl) {
    // Moving blobs (the field whose interval volume changes most between steps: the preview's
    // worst case among the synthetic fields) and Marschner-Lobb, over growing step counts.
    const int size = 256;
    gl->resize(size, size);
    std::vector<std::vector<std::string>> rows;
    std::vector<Report::Point> points;
    struct Case {
      std::string field;
      double alpha, beta;
    };
    const std::vector<Case> cases = {{"blobs", 20, 40}, {"marschner-lobb", 0.4, 0.6}};
    const std::vector<int> step_counts = options.quick ? std::vector<int>{2, 4}
                                                       : std::vector<int>{2, 4, 8, 16};
    for (const Case& c : cases)
      for (int steps : step_counts) {
        SyntheticOptions so;
        so.dims = options.quick ? Index3{16, 16, 16} : Index3{40, 40, 40};
        so.steps = steps;
        const TimeSeries s = make_synthetic_series(c.field, so);
        std::vector<double> times;
        for (std::size_t k = 0; k < s.step_count(); ++k) times.push_back(s.time(k));
        const auto b = grid_bounds(s.grid());
        const render::Camera cam =
            render::fit_camera(b[0], b[1], {0.35, -0.55, -1.0}, render::Projection::orthographic, size, size);
        const double tau = 4.0 / (std::hypot(b[1][0] - b[0][0], b[1][1] - b[0][1], b[1][2] - b[0][2]) *
                                  (times.back() - times.front()));
        ThickTetMesh exact_tets, preview_tets;
        const auto t_exact = std::chrono::steady_clock::now();
        exact_tets = project_simplices(extract(s, c.alpha, c.beta), projection_options(s.grid()),
                                       ProjectionKernel::filtered);
        render::DrawList exact;
        exact.variant = render::PtVariant::ray;
        exact.volumes.push_back({&exact_tets, tau, render::ColorMap::paper(times)});
        const render::ImageF exact_image = render::tone_map(gl->render(exact, cam));
        const double exact_s = seconds_since(t_exact);
        const auto t_preview = std::chrono::steady_clock::now();
        preview_tets = preview_volume(s.grid(), time_in_interval(s, c.alpha, c.beta));
        render::DrawList preview = exact;
        preview.volumes[0].mesh = &preview_tets;
        const render::ImageF preview_image = render::tone_map(gl->render(preview, cam));
        const double preview_s = seconds_since(t_preview);
        const render::ImageMetrics m = render::compare_images(preview_image, exact_image);
        const std::string name = c.field + ", " + std::to_string(steps) + " steps";
        rows.push_back({name, fmt(1000 * exact_s, 0), fmt(1000 * preview_s, 0), fmt_sci(m.max_abs),
                        fmt_sci(m.rmse), std::isfinite(m.psnr_db) ? fmt(m.psnr_db, 1) : "inf"});
        points.push_back({c.field, exact_s / preview_s, m.rmse});
        if (steps == step_counts.back()) {
          render::write_png(report.dir() / ("preview_" + c.field + "_exact.png"), exact_image);
          render::write_png(report.dir() / ("preview_" + c.field + "_preview.png"), preview_image);
        }
      }
    report.text(std::string("Grids of ") + (options.quick ? "16^3" : "40^3") + " nodes, " +
                std::to_string(size) + "^2, additive, the paper's colours, the same tau and camera. "
                "Exact = extraction + projection + the ray variant; preview = one scan per step "
                "(time in [alpha, beta] per node) + one frame of the emission volume "
                "(geometry/preview.hpp). Errors in display values (1 - exp(-depth)) against the "
                "exact image. The preview is exact where a node's stay is linear over each "
                "tetrahedron; it misses features smaller than a cell and the exact colour of stays "
                "that split in time.");
    report.table({"series", "exact ms", "preview ms", "max abs error", "RMSE", "PSNR dB"}, rows);
    report.scatter("preview_error_vs_speedup", "The preview: RMSE against its speed-up over the exact render",
                   "exact time / preview time", "RMSE vs the exact image (log)", points, false, true);
    for (const Case& c : cases) {
      report.image("preview_" + c.field + "_exact.png", c.field + ", exact, " + std::to_string(step_counts.back()) + " steps");
      report.image("preview_" + c.field + "_preview.png", c.field + ", preview");
    }
  }
  report.write();
  return 0;
}
