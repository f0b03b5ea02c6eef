// Notebook 1: the paper's Table 3 reproduced. For each data set: 4D interval volume
// construction and decomposition time, 4-simplices, tetrahedra with volume, render time,
// tetrahedra per 4-simplex and the class histogram, beside the paper's own rows.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "exposure.hpp"
#include "notebook.hpp"
#include "tviv/core/derived_series.hpp"
#include "tviv/core/io.hpp"
#include "tviv/core/synthetic.hpp"
#include "tviv/geometry/pipeline.hpp"
#include "tviv/render/camera.hpp"
#include "tviv/render/gl_renderer.hpp"
#include "tviv/render/image.hpp"

using namespace tviv;
using namespace tviv::notebook;

namespace {

struct DataSet {
  std::string name, command;
  TimeSeries series;
  double alpha, beta;
};

// Whether a tetrahedron has volume, decided by CGAL's exact orientation predicate (a double
// determinant compared with zero would call some flat tetrahedra solid and vice versa).
bool has_volume(const ThickTetMesh& m, const std::array<std::uint32_t, 4>& t) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  auto p = [&](int i) {
    const auto& q = m.points[t[i]];
    return K::Point_3(q[0], q[1], q[2]);
  };
  return CGAL::orientation(p(0), p(1), p(2), p(3)) != CGAL::COPLANAR;
}

const std::string kTviv = std::string(TVIV_BINARY_DIR) + "/apps/tviv";

// Whole runs through the command a user types: `tviv render` of every step (streamed pair by
// pair), its stage report (--json) and the process's peak memory.
void whole_runs(Report& report, const Options& options) {
  struct Run {
    std::string name, data, interval;
  };
  std::vector<Run> runs;
  const int dims = options.quick ? 24 : 64, steps = options.quick ? 6 : 99;
  const fs::path series_dir = report.dir() / "whole_run_series";
  fs::create_directories(series_dir);
  const std::string synth = "'" + kTviv + "' synth marschner-lobb --dims " + std::to_string(dims) +
                            " " + std::to_string(dims) + " " + std::to_string(dims) + " --steps " +
                            std::to_string(steps) + " -o '" + (series_dir / "ml.pvd").string() +
                            "' --quiet";
  if (run_measured(synth).exit_code != 0) {
    report.skipped("whole runs (`tviv synth` failed: " + synth + ")");
    return;
  }
  runs.push_back({"Marschner-Lobb, " + std::to_string(steps) + " steps of " + std::to_string(dims) +
                      "^3 (`tviv synth marschner-lobb`)",
                  (series_dir / "ml.pvd").string(), "0.4 0.6"});
  if (report.has_data("viscous-fingers/data.csv"))
    runs.push_back({"Viscous fingers, all 8 steps", report.data("viscous-fingers/data.csv").string(),
                    "20 40"});
  const int size = options.quick ? 256 : 1024;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::pair<std::string, std::string>> images;  // file, caption
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string png = "whole_run_" + std::to_string(i) + ".png";
    const std::string args = "render --data '" + runs[i].data + "' --interval " + runs[i].interval +
                             " --effects volume --size " + std::to_string(size) + " " +
                             std::to_string(size);
    const fs::path json_file = report.dir() / (png + ".json");
    const CommandRun r = run_measured("'" + kTviv + "' " + args + " -o '" +
                                      (report.dir() / png).string() + "' --json --quiet > '" +
                                      json_file.string() + "'");
    if (r.exit_code != 0) {
      rows.push_back({runs[i].name, "failed (exit " + std::to_string(r.exit_code) + ")", "", "", "",
                      "", "", ""});
      continue;
    }
    std::ifstream in(json_file);
    const nlohmann::json j = nlohmann::json::parse(in);
    std::map<std::string, double> stage;
    for (const auto& s : j.at("stages")) stage[s.at("name").get<std::string>()] += s.at("seconds").get<double>();
    const double render_s = stage["render_volume"];
    const double tets = j.at("counts").value("tets", 0.0);
    rows.push_back({runs[i].name, fmt(r.seconds, 1) + " s", fmt(stage["extract"], 1) + " s",
                    fmt(stage["project"], 1) + " s", fmt(render_s, 1) + " s",
                    fmt_int((long long)tets), render_s > 0 ? fmt(tets / render_s / 1e6, 2) : "-",
                    fmt(r.peak_rss_mb, 0) + " MB"});
    images.push_back({png, runs[i].name + " (`tviv " + args + " -o " + png + "`)"});
  }
  fs::remove_all(series_dir);
  report.heading("Whole runs: every step, streamed (`tviv render`, " + std::to_string(size) + "^2)");
  report.text("Each step pair is extracted, projected, drawn and dropped; the pairs' depth images "
              "are summed in pair order. Stage times from the command's `--json` report (a stage "
              "that interleaves with others is the sum of its parts), peak memory of the process "
              "from wait4. Issue 14's target for 99 steps of 64^3 at 1024^2: under 120 s and 1 GB.");
  report.table({"run", "wall", "extract", "project", "render", "tetrahedra", "M tets/s", "peak RSS"},
               rows);
  for (const auto& [file, caption] : images) report.image(file, caption);
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  Report report(options, "01_table3", "The paper's Table 3, reproduced");
  report.text("Construction and decomposition time = table entries generated on first use + "
              "4-simplex extraction + projection, classification and decomposition into "
              "tetrahedra (wall clock, both cores, cold table cache), as in the paper. Render time "
              "= one 512 x 512 frame of the exact per-fragment PT variant with additive "
              "compositing on OSMesa llvmpipe (CPU), after one warm-up frame; *ray* is the same frame "
              "with the default ray variant (also exact; one covering triangle per tetrahedron). "
              "*With volume* counts "
              "tetrahedra that are not flat (CGAL's exact orientation predicate).");

  std::vector<DataSet> sets;
  sets.push_back({"Test function (ramp, 2 x 20 x 10 x 10)", "--data synthetic:ramp",
                  make_synthetic_series("ramp"), 8, 12});
  const bool vf = report.has_data("viscous-fingers/data.csv");
  const std::string dd = options.data_dir.string();
  if (vf) {
    const TimeSeries fingers = open_series({report.data("viscous-fingers/data.csv").string()});
    sets.push_back({"Viscous fingers steps 1-2 (2 x 64^3)",
                    "--data " + dd + "/viscous-fingers/data.csv --steps 1:2",
                    fingers.slice(0, 1), 20, 40});
    if (!options.quick) {
      sets.push_back({"Viscous fingers steps 1-3 (3 x 64^3)",
                      "--data " + dd + "/viscous-fingers/data.csv --steps 1:3",
                      fingers.slice(0, 2), 20, 40});
      sets.push_back({"Viscous fingers 1-2 on a TetGen sphere (tetrahedral)",
                      "--data " + dd + "/viscous-fingers/data.csv --steps 1:2 --resample-tetgen "
                      "sphere --resample-max-volume 0.0005",
                      sample_on_tetgen_mesh(fingers.slice(0, 1), "sphere", 0.0005), 20, 40});
    }
  } else {
    report.skipped("viscous fingers (real data absent)");
  }
  if (report.has_data("plot3d-combustor/combq.bin") && !options.quick) {
    const std::string spec = report.data("plot3d-combustor/combxyz.bin").string() + "+" +
                             report.data("plot3d-combustor/combq.bin").string();
    SeriesOptions so;
    so.array = "density";
    sets.push_back({"Combustor (curvilinear 2 x 57 x 33 x 25), density x (1 + 0.05 t) (a known "
                    "time transformation: the data is steady)",
                    "--data '" + dd + "/plot3d-combustor/combxyz.bin+" + dd +
                        "/plot3d-combustor/combq.bin' --array density --scale-steps 2 --scale 0.05",
                    scaled_in_time(open_series({spec}, so), 2, 0.05), 0.4, 0.5});
  } else if (!options.quick) {
    report.skipped("the combustor (real data absent)");
  }
  if (options.quick) report.text("*--quick: the large data sets are left out.*");

  std::unique_ptr<render::GlRenderer> renderer;
  try {
    renderer = std::make_unique<render::GlRenderer>(512, 512);
  } catch (const std::exception& e) {
    report.skipped(std::string("rendering (no OpenGL context: ") + e.what() + ")");
  }
  if (renderer)
    report.text("Renderer: " + renderer->info().renderer + ", OpenGL " + renderer->info().version);

  std::vector<std::vector<std::string>> rows, hist_rows;
  std::vector<std::string> commands;  // the tviv command that makes each row's tetrahedra / image
  for (const DataSet& d : sets) {
    const auto start = std::chrono::steady_clock::now();
    ExtractStats es;
    const SimplexMesh4 simplices = extract_series(d.series, d.alpha, d.beta, &es);
    ProjectStats ps;
    const ThickTetMesh tets = project_simplices(simplices, projection_options(d.series.grid()),
                                                ProjectionKernel::filtered, &ps);
    const double construct_s = seconds_since(start);
    std::uint64_t with_volume = 0;
    for (const auto& t : tets.tets) with_volume += has_volume(tets, t);

    std::string render_ms = "-", ray_ms = "-", tau_text = "-";
    if (renderer) {
      render::DrawList list;
      std::vector<double> times;
      for (std::size_t k = 0; k < d.series.step_count(); ++k) times.push_back(d.series.time(k));
      const double span = times.back() - times.front();
      list.volumes.push_back({&tets, 1.0 / (span > 0 ? span : 1.0), render::ColorMap::paper(times)});
      // Framed on the tetrahedra (not the grid: the viscous-fingers volume at steps 1-2 is a
      // thin layer in one corner of its box), tau set by the exposure rule of exposure.hpp.
      std::array<double, 3> lo, hi;
      render::bounds(list, lo, hi);
      const render::Camera cam = render::fit_camera(lo, hi, {0.35, -0.55, -1.0},
                                                    render::Projection::orthographic, 512, 512);
      list.volumes[0].tau = exposure_tau(*renderer, list, cam);  // also the warm-up frame
      tau_text = fmt_sci(list.volumes[0].tau, 3);
      const double s = time_best([&] { renderer->render(list, cam); }, 2);
      render_ms = fmt(1000 * s, 0);
      render::DrawList ray = list;
      ray.variant = render::PtVariant::ray;
      renderer->render(ray, cam);  // warm-up of its shaders
      ray_ms = fmt(1000 * time_best([&] { renderer->render(ray, cam); }, 2), 0);
      const std::string png = "table3_" + std::to_string(rows.size()) + ".png";
      render::write_png(report.dir() / png, render::tone_map(renderer->render(list, cam)));
      // `tviv render` takes the series options of every command, the derived series
      // (--scale-steps, --resample-tetgen) included.
      const std::string png_name = "table3_" + std::to_string(rows.size());
      commands.push_back("tviv render " + d.command + " --interval " + fmt(d.alpha, 2) + " " +
                         fmt(d.beta, 2) + " --effects volume --size 512 512 --tau " +
                         fmt_sci(list.volumes[0].tau, 3) + " -o " + png_name + ".png");
    } else {
      commands.push_back("tviv project " + d.command + " --alpha " + fmt(d.alpha, 2) + " --beta " +
                         fmt(d.beta, 2) + " -o out.vtu");
    }
    rows.push_back({d.name, fmt(construct_s, 3) + " s", fmt_int(simplices.simplices.size()),
                    fmt_int(with_volume) + " of " + fmt_int(tets.tets.size()), render_ms + " ms",
                    ray_ms == "-" ? ray_ms : ray_ms + " ms",
                    fmt(ps.tets_per_simplex(), 2), tau_text});
    std::vector<std::string> h{d.name};
    for (int c = 0; c < kProjectionClassCount; ++c) h.push_back(fmt_int(ps.class_count[c]));
    hist_rows.push_back(h);
  }

  report.heading("This run (" + cpu_model() + ", " + std::to_string(std::thread::hardware_concurrency()) +
                 " hardware threads, " + (renderer ? renderer->info().renderer : std::string("no renderer")) + ")");
  report.table({"data set", "construction + decomposition", "4-simplices",
                "tetrahedra with volume", "render 512^2", "ray 512^2", "tets per 4-simplex",
                "tau (images)"},
               rows);
  report.heading("The paper's Table 3 (Pentium IV 3.4 GHz, Quadro FX 3000, 2005)");
  report.table({"data set", "construction + decomposition", "4-simplices", "tetrahedra (with volume)",
                "render", "tets per 4-simplex"},
               {{"Test function (2x20x10x10)", "75 ms", "9,720", "27,054", "30 ms", "2.78"},
                {"Vortex (2x128^3)", "12.2 s", "319,304", "882,044", "970 ms", "2.76"},
                {"Tapered cylinder (curvilinear 2x64x64x32)", "18.5 s", "349,624", "941,098",
                 "1,030 ms", "2.69"},
                {"Vortex (3x128^3)", "22.5 s", "654,846", "1,807,460", "1,980 ms", "2.76"}});
  report.text("The paper's vortex and tapered cylinder data are not available here; viscous "
              "fingers (64^3, real) and the combustor (curvilinear, real) stand in for them. The "
              "test function's exact formula is not given in the paper; ours is f = x + 4t "
              "(`tviv synth --list`), so its counts need not match.");
  report.heading("Class histogram (4-simplices per projection class)");
  std::vector<std::string> header{"data set"};
  for (int c = 0; c < kProjectionClassCount; ++c)
    header.push_back(std::string("class ") +
                     std::string(projection_class_name(static_cast<ProjectionClass>(c))));
  report.table(header, hist_rows);
  report.heading("Images");
  report.text("Colours as in the paper: green at the first step to red at the last (three steps: "
              "blue, green, red); regions present throughout mix to yellow (white for three). "
              "Each image is framed on its tetrahedra, with tau chosen so that 95 % of the covered "
              "pixels have optical depth at most 2.5 (notebooks_cpp/exposure.hpp; the value is in "
              "the table above and in the command). A `tviv render` command draws the same "
              "picture (framed on the interval volume's box from the node values), the derived series (the scaled "
              "combustor, the TetGen resampling) included.");
  for (std::size_t i = 0; i < sets.size() && renderer; ++i)
    report.image("table3_" + std::to_string(i) + ".png",
                 sets[i].name + " (`" + commands[i] + "`)");
  if (renderer) whole_runs(report, options);
  report.write();
  return 0;
}
